# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# sawtooth: LAMMPS styles for vibrated granular ratchets (Levanon & Rapaport 2001), their tests,
# an independent reference kernel and benchmarks. Out-of-source builds only.
cmake_minimum_required(VERSION 3.16)
include(cmake/Version.cmake)
project(sawtooth VERSION ${SAWTOOTH_VERSION} LANGUAGES CXX)

include(cmake/BuildDefaults.cmake)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed layout (relocatable): bin/ lmp_sawtooth and sawtooth-ref, lib/sawtooth/ the plugin,
# share/sawtooth/ decks and harness. They link only system libraries (liblammps, libmpi) and
# nothing of ours, so no RUNPATH is needed and the prefix can be moved.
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

enable_testing()
add_subdirectory(plugin)
option(SAWTOOTH_REFERENCE "Build the independent reference kernel (reference/)" ON)
if(SAWTOOTH_REFERENCE)
  add_subdirectory(reference)
endif()
add_subdirectory(tests)

# The harness and a paths file relative to the prefix, so that an installed harness finds the
# installed engines wherever the prefix is moved (analysis/engines.py).
install(DIRECTORY analysis DESTINATION ${CMAKE_INSTALL_DATADIR}/sawtooth
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
if(SAWTOOTH_REFERENCE)
  set(installed_reference "${CMAKE_INSTALL_BINDIR}/sawtooth-ref")
endif()
file(RELATIVE_PATH prefix_from_data /${CMAKE_INSTALL_DATADIR}/sawtooth /)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/installed_paths.json CONTENT "{
  \"relative_to\": \"prefix\",
  \"prefix\": \"${prefix_from_data}\",
  \"launcher\": \"${CMAKE_INSTALL_BINDIR}/lmp_sawtooth\",
  \"plugin\": \"${CMAKE_INSTALL_LIBDIR}/sawtooth/sawtoothplugin.so\",
  \"reference\": \"${installed_reference}\",
  \"mpirun\": \"${MPIEXEC_EXECUTABLE}\",
  \"version\": \"${PROJECT_VERSION}\"
}
")
install(FILES ${CMAKE_BINARY_DIR}/installed_paths.json DESTINATION ${CMAKE_INSTALL_DATADIR}/sawtooth
        RENAME sawtooth_paths.json)
