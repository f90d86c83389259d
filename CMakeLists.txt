cmake_minimum_required(VERSION 3.22)
project(gouge VERSION 0.9.0 LANGUAGES C CXX)

# Release by default; the sanitizer build is -DGOUGE_SANITIZE=ON (ASan + UBSan).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GOUGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GOUGE_WERROR "Treat warnings as errors" ON)
option(GOUGE_BUILD_BENCH "Build the benchmarks in bench/" OFF)
# The target instruction set: -march=GOUGE_ARCH. "native" (this machine's vector units) by
# default; "x86-64-v3" (AVX2, no AVX-512) for a binary that valgrind can run (bench/instruction_count)
# or that moves between machines; empty for the compiler's default.
set(GOUGE_ARCH "native" CACHE STRING "-march= value: native, x86-64-v3, ..., or empty for none")
if(DEFINED GOUGE_NATIVE AND NOT GOUGE_NATIVE)  # the former switch: OFF meant no -march at all
    message(DEPRECATION "GOUGE_NATIVE=OFF is now spelled -DGOUGE_ARCH= (empty)")
    set(GOUGE_ARCH "" CACHE STRING "-march= value" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every dependency comes from Debian; a missing one names its package.
macro(gouge_require pkg debian)
    find_package(${pkg} ${ARGN} QUIET)
    if(NOT ${pkg}_FOUND)
        message(FATAL_ERROR "gouge needs ${pkg}: install the Debian package '${debian}' "
                            "(or run scripts/setup as root)")
    endif()
endmacro()

gouge_require(Eigen3 libeigen3-dev NO_MODULE)
gouge_require(HDF5 libhdf5-dev COMPONENTS C)
gouge_require(MPI libopenmpi-dev COMPONENTS CXX)
gouge_require(nlohmann_json nlohmann-json3-dev)
gouge_require(SQLite3 libsqlite3-dev)
gouge_require(GTest libgtest-dev)
gouge_require(CLI11 libcli11-dev)
gouge_require(OpenMP g++)

add_library(gouge_warnings INTERFACE)
target_compile_options(gouge_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(GOUGE_WERROR)
    target_compile_options(gouge_warnings INTERFACE -Werror)
endif()

option(GOUGE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz)" OFF)
if(GOUGE_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "GOUGE_FUZZ needs clang (libFuzzer): CXX=clang++ CC=clang")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

if(GOUGE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# Reproducibility: no fused multiply-add contraction differences between builds.
add_compile_options(-ffp-contract=off)
# sqrt without errno and no floating-point traps, so that the pair loop's square roots and selects
# vectorise. Neither changes a computed value (no reassociation, no fast-math).
add_compile_options(-fno-math-errno -fno-trapping-math)
# The SIMD pair loop is much wider with AVX2 / AVX-512. Vector and scalar lanes compute the same
# IEEE operations, so results are the same bits at any width; only speed changes.
if(GOUGE_ARCH)
    add_compile_options(-march=${GOUGE_ARCH})
endif()

execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GOUGE_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GOUGE_GIT_HASH)
    set(GOUGE_GIT_HASH "unknown")
endif()

enable_testing()
add_subdirectory(solver)
add_subdirectory(db)
add_subdirectory(orchestrator)
add_subdirectory(tests)
if(GOUGE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
include(cmake/install.cmake)
