find_package(benchmark REQUIRED)
add_executable(envbake_bench resample_bench.cpp)
target_link_libraries(envbake_bench PRIVATE envbake_lib benchmark::benchmark)
