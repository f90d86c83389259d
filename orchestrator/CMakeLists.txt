# The campaign orchestrator: spec, stage graph, measures, farm (threads or MPI), and `campaign`.
add_library(gouge_orchestrator STATIC
    campaign/spec.cpp
    plan/plan.cpp
    plan/shear_cells.cpp
    plan/pick_times.cpp
    plan/remaining.cpp
    plan/preflight.cpp
    measure/measures.cpp
    measure/statistics.cpp
    measure/weakening.cpp
    measure/thresholds.cpp
    measure/compare.cpp
    measure/slips.cpp
    measure/regime_class.cpp
    measure/readings.cpp
    measure/energy_readings.cpp
    measure/power_law.cpp
    measure/reading_tables.cpp
    measure/energy_exponents.cpp
    measure/fill_readings.cpp
    farm/executor.cpp
    farm/local_farm.cpp
    farm/mpi_farm.cpp
    farm/jobs.cpp
    farm/study.cpp
    farm/run_stages.cpp
    farm/regime_stage.cpp
    farm/vibration_times.cpp
    farm/fork_points.cpp
    farm/perturbed_stage.cpp
    farm/scheduler.cpp
    farm/tally.cpp
    farm/verify.cpp
)
target_include_directories(gouge_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(gouge_orchestrator PUBLIC gouge_solver gouge_db MPI::MPI_CXX
    PRIVATE gouge_warnings)

add_executable(campaign app/campaign.cpp app/report_command.cpp app/readings_command.cpp)
target_link_libraries(campaign PRIVATE gouge_orchestrator CLI11::CLI11 gouge_warnings)
set_target_properties(campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
