# granpen: resistive force on a cone pushed into a dry or wet granular layer.
# One library target per source folder (granpen::core, granpen::closedform, ...), the `granpen`
# and `granpen-fem` executables in app/, GoogleTest suites under tests/ (mirroring the source folders), benchmarks
# under bench/, the Python module in python/. Dependencies are Debian packages (see
# scripts/packages.txt).
cmake_minimum_required(VERSION 3.25)
project(granpen VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Cone penetration into dry and wet granular layers: closed form, slip lines, DEM")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(GRANPEN_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(GRANPEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANPEN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRANPEN_BUILD_BENCH "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GranpenHelpers)

find_package(GSL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# PETSc (fem/ only) through Debian's petsc-dev pkg-config file, which leaves out its MPI
# (OpenMPI): mpi.h and libmpi come from FindMPI.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
find_package(MPI REQUIRED COMPONENTS C)

configure_file(core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)

# Source folders in dependency order: core <- closedform; core <- mesh <- {slipline, fem};
# core <- mesh <- dem (its VTK files); {closedform, slipline, dem} <- compare <- app. fem (PETSc, MPI) is linked only by
# granpen-fem, tests/fem and the benchmarks.
foreach(folder core closedform mesh slipline fem dem compare app)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
include(GranpenInstall)  # libraries, headers and granpenConfig.cmake for find_package(granpen)

if(GRANPEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# The Python module `granpen` (python/): built when pybind11 and Debian's Python are found.
option(GRANPEN_BUILD_PYTHON "Build the Python module granpen (pybind11, python/)" ON)
if(GRANPEN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(GRANPEN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()

# libFuzzer targets of the parsers (clang only; fuzz/CMakeLists.txt says how to build and run).
option(GRANPEN_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(GRANPEN_FUZZ)
  add_subdirectory(fuzz)
endif()
