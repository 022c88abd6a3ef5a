# The fuzz targets (docs/reliability.md): one per reader of untrusted bytes, tests/fuzz/<target>_fuzz.cpp.
# - ENVBAKE_FUZZ (scripts/fuzz TARGET SECONDS): each linked with libFuzzer, the core built with
#   -fsanitize=fuzzer-no-link,address,undefined (clang only).
# - Otherwise: each linked with replay_main.cpp as <target>_replay, and a test that replays the committed seeds and
#   regression inputs through it (under the sanitizers in scripts/test --sanitize).
set(ENVBAKE_FUZZ_TARGETS map_loader job_file manifest cdf_bin ktx2 dds babylon_env)
if(ENVBAKE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ENVBAKE_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
foreach(target ${ENVBAKE_FUZZ_TARGETS})
  if(ENVBAKE_FUZZ)
    set(exe ${target}_fuzz)
    add_executable(${exe} ${target}_fuzz.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe ${target}_replay)
    add_executable(${exe} ${target}_fuzz.cpp replay_main.cpp)
    add_test(NAME FuzzRegressions.${target}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  target_link_libraries(${exe} PRIVATE envbake_core)
  add_dependencies(${exe} envbake_oiio)
endforeach()
