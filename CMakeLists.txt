cmake_minimum_required(VERSION 3.25)
project(granular-solids VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GS_WITH_OPENMP   "Thread the engine with OpenMP (results are bit-identical for any thread count)" ON)
option(GS_WITH_SUNDIALS "Build the SUNDIALS validation integrators (ARKODE, CVODE)" ON)
option(GS_BUILD_TESTS   "Build the GoogleTest suite" ON)
option(GS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# Determinism: no fused multiply-add contraction and no fast-math anywhere in the physics,
# so the same source gives the same bits whatever the optimiser decides (see docs/DETERMINISM.md).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(cereal REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Debian installs both a serial and an MPI HDF5; the checkpoint contract uses the serial one.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

if(GS_WITH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
if(GS_WITH_SUNDIALS)
  find_package(SUNDIALS CONFIG QUIET)
  if(NOT SUNDIALS_FOUND)
    message(STATUS "SUNDIALS not found: the validation integrators are not built")
    set(GS_WITH_SUNDIALS OFF)
  endif()
endif()

configure_file(sim/version.hpp.in ${CMAKE_BINARY_DIR}/generated/gs/version.hpp @ONLY)

add_subdirectory(checkpoints)
add_subdirectory(sim)
add_subdirectory(analyzer)
if(GS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
