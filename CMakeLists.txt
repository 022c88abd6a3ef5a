cmake_minimum_required(VERSION 3.25)
project(envbake VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# scripts/test --sanitize: every target built with AddressSanitizer and UndefinedBehaviorSanitizer (docs/reliability.md).
# scripts/fuzz: the fuzz targets in tests/fuzz/ (clang's libFuzzer), the core built with the same sanitizers.
option(ENVBAKE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(ENVBAKE_FUZZ "Build the libFuzzer targets (tests/fuzz/, clang only)" OFF)
if(ENVBAKE_SANITIZE OR ENVBAKE_FUZZ)
  set(ENVBAKE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_compile_options(${ENVBAKE_SANITIZER_FLAGS})
  add_link_options(${ENVBAKE_SANITIZER_FLAGS})
endif()
if(ENVBAKE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenCL REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 even when OpenCV's headers are not installed.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
endif()
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
# Debian's libdeflate-dev: the PNG writer's deflate (host/io/png_encoder.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# Debian's libstb-dev (stb_image / stb_image_write, for Radiance .hdr): headers as <stb/stb_image.h>, libstb.so.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glm CONFIG REQUIRED)  # Debian's libglm-dev: /usr/share/cmake/glm, target glm::glm
find_package(zstd CONFIG REQUIRED)  # Debian's libzstd-dev: KTX2 supercompression scheme 2
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)

# Kernel sources are embedded in the library, so envbake runs from any working directory.
file(GLOB ENVBAKE_KERNELS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl)
set(EMBEDDED_KERNELS_CPP ${CMAKE_BINARY_DIR}/generated/kernel_sources_embedded.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_KERNELS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_KERNELS_CPP} -DDIR=${CMAKE_SOURCE_DIR}/kernels -DPATTERN=*.cl
          -DHEADER=gpu/kernel_sources.h -DFUNCTION=embeddedKernelSources -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${ENVBAKE_KERNELS} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding OpenCL kernels")

# The git commit, refreshed at every build (envbake --version prints it).
set(BUILD_INFO_CPP ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(envbake_build_info
  COMMAND ${CMAKE_COMMAND} -DOUT=${BUILD_INFO_CPP} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${BUILD_INFO_CPP}
  COMMENT "Recording the git commit")

# The core library: the pipeline and everything it needs (host/core, gpu, stages, io, batch, products) and the CPU
# reference. The tools (host/tools: verify, chart, the cmgen comparison, test-map downsizing) are a library of their
# own that links the core; the core never calls them. The command line (host/cli) links both.
set(ENVBAKE_CORE_FOLDERS core gpu stages io batch products reference)
list(TRANSFORM ENVBAKE_CORE_FOLDERS PREPEND ${CMAKE_SOURCE_DIR}/host/ OUTPUT_VARIABLE _core_dirs)
list(TRANSFORM _core_dirs APPEND /*.cpp OUTPUT_VARIABLE _core_globs)
file(GLOB ENVBAKE_CORE_SOURCES CONFIGURE_DEPENDS ${_core_globs})
add_library(envbake_core STATIC ${ENVBAKE_CORE_SOURCES} ${EMBEDDED_KERNELS_CPP} ${BUILD_INFO_CPP})
add_dependencies(envbake_core envbake_build_info)
target_include_directories(envbake_core PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_compile_definitions(envbake_core PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS
  ENVBAKE_VERSION="${PROJECT_VERSION}")
target_include_directories(envbake_core PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(envbake_core PUBLIC OpenCL::OpenCL OpenEXR::OpenEXR PNG::PNG PkgConfig::LIBDEFLATE ${STB_LIBRARY} ${CMAKE_DL_LIBS}
  yaml-cpp nlohmann_json::nlohmann_json glm::glm zstd::libzstd_shared OpenSSL::Crypto Threads::Threads)

# OpenImageIO reads the input formats envbake's own readers do not (TIFF, JPEG, ...). It lives in a module that
# the core loads only when such a file comes (host/io/oiio_reader.h): linked into the executable, its 250 shared
# libraries would cost every run half a second before main. The module sits beside envbake in the build tree and
# in <libdir>/envbake when installed.
include(GNUInstallDirs)
add_library(envbake_oiio MODULE ${CMAKE_SOURCE_DIR}/host/oiio_module/oiio_image_reader.cpp)
target_include_directories(envbake_oiio PRIVATE ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(envbake_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(envbake_oiio PROPERTIES PREFIX "lib" OUTPUT_NAME envbake_oiio
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
file(RELATIVE_PATH _oiio_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/envbake)
target_compile_definitions(envbake_core PRIVATE ENVBAKE_OIIO_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  ENVBAKE_OIIO_MODULE_FROM_BIN="${_oiio_from_bin}")

file(GLOB ENVBAKE_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/tools/*.cpp)
add_library(envbake_tools STATIC ${ENVBAKE_TOOLS_SOURCES})
target_link_libraries(envbake_tools PUBLIC envbake_core)

# The viewer (envbake view, host/view): an HTTP server on 127.0.0.1 (Debian's cpp-httplib) and its page
# (host/view/web/*, embedded like the kernels), drawn with the system's three.js (libjs-three) found at run time.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB ENVBAKE_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/view/web/*)
set(EMBEDDED_WEB_CPP ${CMAKE_BINARY_DIR}/generated/web_assets_embedded.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_WEB_CPP} -DDIR=${CMAKE_SOURCE_DIR}/host/view/web -DPATTERN=*
          -DHEADER=view/web_assets.h -DFUNCTION=embeddedWebAssets -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${ENVBAKE_WEB_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the viewer's page")
file(GLOB ENVBAKE_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/view/*.cpp)
add_library(envbake_view STATIC ${ENVBAKE_VIEW_SOURCES} ${EMBEDDED_WEB_CPP})
target_link_libraries(envbake_view PUBLIC envbake_core PkgConfig::HTTPLIB)

add_executable(envbake host/cli/main.cpp)
target_link_libraries(envbake PRIVATE envbake_tools envbake_view CLI11::CLI11)
add_dependencies(envbake envbake_oiio)

include(cmake/install.cmake)

option(ENVBAKE_TESTS "Build the tests" ON)
if(ENVBAKE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
option(ENVBAKE_BENCH "Build the benchmarks" ON)
if(ENVBAKE_BENCH)
  add_subdirectory(bench)
endif()
if(ENVBAKE_FUZZ OR ENVBAKE_TESTS)
  add_subdirectory(tests/fuzz)
endif()
