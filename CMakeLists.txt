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
option(GS_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
# MPI for granular-sweep's dynamic distribution of runs over ranks (Open MPI from Debian).
find_package(MPI QUIET COMPONENTS CXX)
option(GS_WITH_MPI "Build granular-sweep's MPI mode (default ON when MPI is found)" ${MPI_CXX_FOUND})
if(GS_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(STATUS "MPI not found: granular-sweep is built without its MPI mode")
  set(GS_WITH_MPI OFF)
endif()

# Sanitizers for the test suite (scripts/sanitize): e.g. -DGS_SANITIZE=address,undefined
set(GS_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
if(GS_SANITIZE)
  add_compile_options(-fsanitize=${GS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GS_SANITIZE})
endif()

# Determinism: no fused multiply-add contraction and no fast-math anywhere in the physics,
# so the same source gives the same bits whatever the optimiser decides (see docs/DETERMINISM.md).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(cereal REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)  # the checkpoint writer thread (app/runner.cpp)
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

# The Python package granular_solids (python/, docs/PYTHON.md): pybind11 bindings of the
# libraries below, which are then compiled as position-independent code to be linked into the
# extension module. Debian's interpreter is preferred over a python3 earlier on PATH.
option(GS_WITH_PYTHON "Build the Python package granular_solids (default ON when Python and pybind11 are found)" ON)
if(GS_WITH_PYTHON AND GS_SANITIZE)
  message(STATUS "Python package granular_solids not built under GS_SANITIZE: an instrumented extension "
                 "module needs an instrumented interpreter")
  set(GS_WITH_PYTHON OFF)
endif()
if(GS_WITH_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "Python package granular_solids not built: it needs Python 3 with its headers and pybind11 "
                   "(Debian: apt-get install python3-dev pybind11-dev, or scripts/setup)")
    set(GS_WITH_PYTHON OFF)
  else()
    message(STATUS "Python package granular_solids: built for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
    # -fPIC alone lets a library's global functions be interposed at run time, which stops the
    # compiler inlining them within their own file; nothing interposes here, so the code stays
    # what the executables' -fPIE gives (scripts/ab: docs/PYTHON.md).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

configure_file(sim/version.hpp.in ${CMAKE_BINARY_DIR}/generated/gs/version.hpp @ONLY)

add_subdirectory(checkpoints)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(analyzer)
add_subdirectory(sweep)
if(GS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# After enable_testing(): the package's tests are ctest entries too.
if(GS_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(GS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(GS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
