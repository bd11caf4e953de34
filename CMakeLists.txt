cmake_minimum_required(VERSION 3.25)
project(subfdc VERSION 0.1.0 LANGUAGES C CXX)

# subfdc: T^2 fault detection and classification for a simulated submarine.
# Libraries: sim (vehicle, autopilot, maneuver), detect (PCA / T^2), render (offscreen plots);
# api maps JSON to them, server hosts it over HTTP (with the browser page of web/), cli runs the
# same work offline; cluster spreads cli's campaigns over an MPI job; flags is the option toolkit
# of both tools.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SUBFDC_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SUBFDC_BUILD_TESTS "Build the unit tests" ON)
option(SUBFDC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SUBFDC_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang, own build dir)" OFF)

add_library(subfdc_warnings INTERFACE)
target_compile_options(subfdc_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SUBFDC_WERROR}>:-Werror>)

include(GNUInstallDirs)

if(SUBFDC_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SUBFDC_FUZZ needs clang: CXX=clang++-14 cmake -DSUBFDC_FUZZ=ON ...")
endif()

# Every dependency is a Debian 12 package installed by scripts/install-deps.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED)
find_package(Spectra 1.0 REQUIRED CONFIG)
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# Optional: with MPI (Debian's openmpi-bin and libopenmpi-dev) the campaigns also run over the
# processes of an MPI job (build/bin/subfdc-mpi, cluster/); without it that binary is absent.
set(MPI_CXX_SKIP_MPICXX ON)  # The C API only; MPI's C++ bindings are deprecated.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(STATUS "MPI not found: subfdc-mpi is not built")
endif()

add_subdirectory(rng)
add_subdirectory(validation)
add_subdirectory(sim)
add_subdirectory(detect)
add_subdirectory(render)
add_subdirectory(experiment)
add_subdirectory(api)
add_subdirectory(web)
add_subdirectory(flags)
add_subdirectory(server)
add_subdirectory(cli)
add_subdirectory(cluster)

if(SUBFDC_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SUBFDC_FUZZ AND NOT SUBFDC_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(SUBFDC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
