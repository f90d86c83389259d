include(GoogleTest)

# Fuzz targets (tests/fuzz): every reader of outside input. Replayed on their saved inputs by the
# test build; libFuzzer executables only in the fuzzing build (GOUGE_FUZZ=ON, scripts/fuzz).
file(GLOB fuzz_target_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/targets/*.cpp)
add_library(gouge_fuzz_targets STATIC ${fuzz_target_sources})
target_include_directories(gouge_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_link_libraries(gouge_fuzz_targets PUBLIC gouge_orchestrator PRIVATE gouge_warnings)
target_compile_definitions(gouge_fuzz_targets PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(GOUGE_FUZZ)
    foreach(target scene_json drive_patch campaign_json particle_file run_file sql_query)
        add_executable(fuzz_${target} fuzz/libfuzzer_main.cpp)
        target_compile_definitions(fuzz_${target} PRIVATE GOUGE_FUZZ_TARGET=${target})
        target_link_libraries(fuzz_${target} PRIVATE gouge_fuzz_targets)
        target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
        set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                        ${CMAKE_BINARY_DIR}/bin)
    endforeach()
    return()  # the fuzzing build builds nothing else of tests/
endif()
add_executable(test_fuzz_corpora fuzz/test_corpora.cpp)
target_link_libraries(test_fuzz_corpora PRIVATE gouge_fuzz_targets GTest::gtest_main
                                                gouge_warnings)
target_compile_definitions(test_fuzz_corpora PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_corpora PROPERTIES LABELS fuzz DISCOVERY_TIMEOUT 60)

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

# The tier of a run spread over ranks (tests/mpi): one executable with its own main(), run under
# mpirun at 1, 2 and 3 ranks (oversubscribed on a small machine). Without mpirun these tests fail,
# naming the package; they never skip.
file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
add_executable(test_mpi ${mpi_sources})
target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_mpi PRIVATE gouge_solver GTest::gtest gouge_warnings)
target_compile_definitions(test_mpi PRIVATE GOUGE_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_compile_definitions(test_mpi PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Ranks x OpenMP threads per rank; threads that wait passively, as ranks share the cores. Under
# the sanitizers LeakSanitizer is off for these: Open MPI's plugins keep allocations until exit
# from libraries it has unloaded by then, which no suppression can name (memory errors and
# undefined behaviour are still caught).
foreach(layout 1x1 2x1 3x1 2x2)
    string(REPLACE "x" ";" parts ${layout})
    list(GET parts 0 ranks)
    list(GET parts 1 threads)
    set(name mpi_ranks_${ranks}_threads_${threads})
    if(MPIEXEC_EXECUTABLE)
        add_test(NAME ${name}
                 COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                         ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:test_mpi>)
    else()
        add_test(NAME ${name} COMMAND sh -c
                 "echo 'mpirun not found: install the Debian package openmpi-bin' >&2; exit 1")
    endif()
    set_tests_properties(${name} PROPERTIES LABELS mpi TIMEOUT 600
                         ENVIRONMENT "OMP_NUM_THREADS=${threads};OMP_WAIT_POLICY=passive;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endforeach()

# The report scripts (Python, Debian's matplotlib/h5py/numpy) against a synthetic campaign.
find_program(GOUGE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(GOUGE_PYTHON)
    add_test(NAME reports COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_reports.py)
    set_tests_properties(reports PROPERTIES LABELS reports TIMEOUT 300)
    add_test(NAME regime COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_regime.py)
    set_tests_properties(regime PROPERTIES LABELS reports TIMEOUT 60)
    add_test(NAME regime_map COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_regime_map.py)
    set_tests_properties(regime_map PROPERTIES LABELS reports TIMEOUT 120)
    add_test(NAME fidelity COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_fidelity.py)
    set_tests_properties(fidelity PROPERTIES LABELS reports TIMEOUT 120)
    add_test(NAME paper_study
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_paper_study.py)
    set_tests_properties(paper_study PROPERTIES LABELS reports TIMEOUT 300)
    add_test(NAME regime_choices
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_choices.py
                     $<TARGET_FILE:dem>)
    set_tests_properties(regime_choices PROPERTIES LABELS reports TIMEOUT 600)
    add_test(NAME stability_sweep
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/tests/reports/test_stability.py
                     $<TARGET_FILE:dem>)
    set_tests_properties(stability_sweep PROPERTIES LABELS reports TIMEOUT 300)
    # The report scripts ask this build's `campaign` for the tables it computes.
    set_tests_properties(reports paper_study fidelity PROPERTIES
                         ENVIRONMENT GOUGE_CAMPAIGN=$<TARGET_FILE:campaign>)
endif()
# cmake --install to a fresh prefix: the installed smoke campaign, report and package. The campaign
# folder it leaves is what the package and browser tests read. Not in the sanitizer build: its
# debug information and instrumentation name the source files by design.
if(GOUGE_PYTHON AND NOT GOUGE_SANITIZE)
    set(install_work ${CMAKE_BINARY_DIR}/test-install)
    add_test(NAME install COMMAND ${CMAKE_SOURCE_DIR}/tests/install/test_install.sh
                                  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${install_work})
    set_tests_properties(install PROPERTIES LABELS "install;reports" TIMEOUT 600
                                            FIXTURES_SETUP installed_smoke)
    add_test(NAME python_package COMMAND ${GOUGE_PYTHON}
             ${CMAKE_SOURCE_DIR}/tests/reports/test_package.py ${install_work}/smoke)
    add_test(NAME report_browser COMMAND ${GOUGE_PYTHON}
             ${CMAKE_SOURCE_DIR}/tests/reports/test_browser.py ${install_work}/smoke/report)
    set_tests_properties(python_package report_browser PROPERTIES LABELS "install;reports"
                         TIMEOUT 300 FIXTURES_REQUIRED installed_smoke
                         ENVIRONMENT GOUGE_CAMPAIGN=$<TARGET_FILE:campaign>)
endif()

# The CI's source checks, each made to fail on its own fixture (label ci).
if(GOUGE_PYTHON)
    add_test(NAME ci_function_length
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/.ci/function-length --self-test)
    add_test(NAME ci_include_check
             COMMAND ${GOUGE_PYTHON} ${CMAKE_SOURCE_DIR}/.ci/include-check --self-test)
    set_tests_properties(ci_function_length ci_include_check PROPERTIES LABELS ci TIMEOUT 60)
endif()

# The C++ slip and threshold rules on given series, for the parity test against reports/ (label
# reports).
add_executable(slip_probe support/slip_probe.cpp)
target_link_libraries(slip_probe PRIVATE gouge_orchestrator gouge_warnings)
if(GOUGE_PYTHON)
    add_test(NAME slip_parity COMMAND ${GOUGE_PYTHON}
             ${CMAKE_SOURCE_DIR}/tests/reports/test_slip_parity.py $<TARGET_FILE:slip_probe>)
    set_tests_properties(slip_parity PROPERTIES LABELS reports TIMEOUT 120)
endif()
