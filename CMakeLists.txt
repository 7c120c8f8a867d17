# sawtooth: LAMMPS styles for vibrated granular ratchets (Levanon & Rapaport 2001), their tests,
# an independent reference kernel and benchmarks. Out-of-source builds only.
cmake_minimum_required(VERSION 3.16)
project(sawtooth VERSION 0.1 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported: use 'cmake -B build -S .'")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(LAMMPS REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)

set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's numpy, scipy, pytest")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, scipy, pytest, matplotlib"
                RESULT_VARIABLE python_modules_missing OUTPUT_QUIET ERROR_QUIET)
if(python_modules_missing)
  message(FATAL_ERROR "${Python3_EXECUTABLE} lacks numpy, scipy, pytest or matplotlib: "
                      "apt-get install python3-numpy python3-scipy python3-pytest python3-matplotlib")
endif()

include(cmake/LammpsSource.cmake)

# PLUGIN-enabled LAMMPS built from the same source, used to test plugin mode for real.
set(SAWTOOTH_PLUGIN_HOST "" CACHE PATH "Install prefix of a PLUGIN-enabled LAMMPS of the same version")

enable_testing()
add_subdirectory(plugin)
option(SAWTOOTH_REFERENCE "Build the independent reference kernel (reference/)" ON)
if(SAWTOOTH_REFERENCE)
  add_subdirectory(reference)
endif()
add_subdirectory(tests)
