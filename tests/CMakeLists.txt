find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ENVBAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/stability/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp)
add_executable(envbake_tests ${ENVBAKE_TEST_SOURCES})
# The tests read and write files with OpenImageIO as an independent check of envbake's own readers and writers.
# zlib: an inflater independent of the PNG writer's libdeflate (tests/image_codecs_test.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(envbake_tests PRIVATE envbake_tools OpenImageIO::OpenImageIO ZLIB::ZLIB GTest::gtest_main)
add_dependencies(envbake_tests envbake_oiio)
target_compile_definitions(envbake_tests PRIVATE
  ENVBAKE_EXE="$<TARGET_FILE:envbake>"
  ENVBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(envbake_tests envbake)
# A test that skips (a full-size map that is not there) shows as "Skipped", with its reason in the log.
gtest_discover_tests(envbake_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
