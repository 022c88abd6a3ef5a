find_package(benchmark REQUIRED)
add_executable(envbake_bench resample_bench.cpp encode_exr_bench.cpp)
target_link_libraries(envbake_bench PRIVATE envbake_tools benchmark::benchmark)

# Per-level luminance relRMSE of envbake's and cmgen's specular levels against the CPU reference (bench/vs-cmgen).
add_executable(envbake_level_error level_error.cpp)
target_link_libraries(envbake_level_error PRIVATE envbake_tools)
add_dependencies(envbake_level_error envbake_oiio)

# Error and cost of every way of baking each specular level, against the brute-force reference (the plan's rule).
add_executable(envbake_specular_sweep specular_sweep.cpp)
target_link_libraries(envbake_specular_sweep PRIVATE envbake_tools)

# BC6H: the device encoder's error per specular level, and the decoder's dump for bench/bc6h-vs-bcdec.
add_executable(envbake_bc6h_quality bc6h_quality.cpp)
target_link_libraries(envbake_bc6h_quality PRIVATE envbake_tools)

# The soft-box studio map (host/tools/studio_map.h) as a file, for bench/vs-cmgen and the sweeps.
add_executable(envbake_make_studio make_studio_map.cpp)
target_link_libraries(envbake_make_studio PRIVATE envbake_tools)
