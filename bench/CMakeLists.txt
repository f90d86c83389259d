# Benchmarks: built with -DGOUGE_BUILD_BENCH=ON (scripts/build --bench), never part of ctest.
add_executable(bench_throughput throughput.cpp)
target_link_libraries(bench_throughput PRIVATE gouge_solver gouge_warnings)
add_executable(bench_energy_drift energy_drift.cpp)
add_executable(bench_pair_kernel pair_kernel.cpp)
target_link_libraries(bench_pair_kernel PRIVATE gouge_solver gouge_warnings)
target_link_libraries(bench_energy_drift PRIVATE gouge_solver gouge_warnings)
set_target_properties(bench_throughput bench_energy_drift bench_pair_kernel PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
