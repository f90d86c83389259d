# Benchmarks: built with -DGOUGE_BUILD_BENCH=ON (scripts/build --bench), never part of ctest.
# gouge_bench_packing: the consolidated paper packings that bench_throughput times and
# bench_instruction_count counts.
add_library(gouge_bench_packing STATIC packing.cpp)
target_link_libraries(gouge_bench_packing PUBLIC gouge_solver PRIVATE gouge_warnings)
add_executable(bench_throughput throughput.cpp)
target_link_libraries(bench_throughput PRIVATE gouge_bench_packing gouge_warnings)
add_executable(bench_instruction_count instruction_count.cpp)
target_link_libraries(bench_instruction_count PRIVATE gouge_bench_packing gouge_warnings)
add_executable(bench_energy_drift energy_drift.cpp)
add_executable(bench_pair_kernel pair_kernel.cpp)
target_link_libraries(bench_pair_kernel PRIVATE gouge_solver gouge_warnings)
target_link_libraries(bench_energy_drift PRIVATE gouge_solver gouge_warnings)
set_target_properties(bench_throughput bench_instruction_count bench_energy_drift bench_pair_kernel
    PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_ranks ranks.cpp)
target_link_libraries(bench_ranks PRIVATE gouge_bench_packing gouge_warnings)
set_target_properties(bench_ranks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
