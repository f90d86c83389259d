include(GoogleTest)

# One executable per tier; ctest labels by tier (unit, physics, restart, orchestrator, cli).
# I/O fault injection (LD_PRELOAD), for the tests of a failing disk without root. Built without
# the sanitizers: it is preloaded into processes that may or may not carry them.
add_library(gouge_fault_inject SHARED support/fault_inject.c)
target_link_libraries(gouge_fault_inject PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(gouge_fault_inject PROPERTIES COMPILE_OPTIONS "-O2" LINK_OPTIONS "")

function(gouge_test_tier tier)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*.cpp)
    if(NOT sources)
        return()
    endif()
    add_executable(test_${tier} ${sources})
    target_include_directories(test_${tier} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${tier} PRIVATE gouge_solver GTest::gtest_main gouge_warnings ${ARGN})
    target_compile_definitions(test_${tier} PRIVATE
        GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GOUGE_BINARY_DIR="${CMAKE_BINARY_DIR}"
        GOUGE_FAULT_LIB="$<TARGET_FILE:gouge_fault_inject>")
    add_dependencies(test_${tier} gouge_fault_inject)
    gtest_discover_tests(test_${tier} PROPERTIES LABELS ${tier} DISCOVERY_TIMEOUT 60)
endfunction()

gouge_test_tier(unit)
gouge_test_tier(physics)
gouge_test_tier(restart)
gouge_test_tier(cli)
gouge_test_tier(orchestrator gouge_orchestrator)

# The report scripts (Python, Debian's matplotlib/h5py/numpy) against a synthetic campaign.
find_program(GOUGE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(GOUGE_PYTHON)
    add_test(NAME reports COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_reports.py)
    set_tests_properties(reports PROPERTIES LABELS reports TIMEOUT 300)
    add_test(NAME regime COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_regime.py)
    set_tests_properties(regime PROPERTIES LABELS reports TIMEOUT 60)
    add_test(NAME paper_study
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_paper_study.py)
    set_tests_properties(paper_study PROPERTIES LABELS reports TIMEOUT 300)
endif()
