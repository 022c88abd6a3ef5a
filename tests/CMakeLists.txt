find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ENVBAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/stability/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp)
add_executable(envbake_tests ${ENVBAKE_TEST_SOURCES})
# The tests read and write files with OpenImageIO as an independent check of envbake's own readers and writers.
# zlib: an inflater independent of the PNG writer's libdeflate (tests/image_codecs_test.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(envbake_tests PRIVATE envbake_tools envbake_view OpenImageIO::OpenImageIO ZLIB::ZLIB GTest::gtest_main)
add_dependencies(envbake_tests envbake_oiio)
target_compile_definitions(envbake_tests PRIVATE
  ENVBAKE_EXE="$<TARGET_FILE:envbake>"
  ENVBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(envbake_tests envbake)
if(ENVBAKE_SANITIZE)
  # AddressSanitizer reserves terabytes of address space, so a test under ulimit -v cannot run there.
  target_compile_definitions(envbake_tests PRIVATE ENVBAKE_SANITIZED=1)
endif()
# A test that skips (a full-size map that is not there) shows as "Skipped", with its reason in the log.
# Under the sanitizers (scripts/test --sanitize) the host code runs 2-3 times slower.
if(ENVBAKE_SANITIZE)
  set(_test_timeout 1200)
else()
  set(_test_timeout 600)
endif()
gtest_discover_tests(envbake_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${_test_timeout} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# The real-renderer test (tests/browser, label browser): the baked files in WebGL2 in headless Chromium through
# envbake view's page and three.js. It skips, saying why, where Chromium (scripts/deps --browser) or the page's
# libraries are missing.
file(GLOB ENVBAKE_BROWSER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*.cpp)
add_executable(envbake_browser_tests ${ENVBAKE_BROWSER_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp)
target_include_directories(envbake_browser_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(envbake_browser_tests PRIVATE envbake_tools envbake_view GTest::gtest_main)
target_compile_definitions(envbake_browser_tests PRIVATE
  ENVBAKE_EXE="$<TARGET_FILE:envbake>"
  ENVBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(envbake_browser_tests envbake)
gtest_discover_tests(envbake_browser_tests DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT ${_test_timeout} LABELS browser SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
