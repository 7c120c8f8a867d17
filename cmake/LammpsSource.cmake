# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Full build: locates the LAMMPS source tree whose headers match the installed system liblammps
# exactly (Debian ships an incomplete header set: no fmt/, exceptions.h, command.h,
# lammpsplugin.h ...) and defines lammps_system, the interface the launcher compiles against.
include(${CMAKE_CURRENT_LIST_DIR}/LammpsPlugin.cmake)
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (with src/) matching the installed liblammps")
if(NOT LAMMPS_SOURCE_DIR)
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR is not set: run tools/setup.sh, or pass "
                      "-DLAMMPS_SOURCE_DIR=<your LAMMPS source of version ${LAMMPS_VERSION}>")
endif()
sawtooth_lammps_source_version("${LAMMPS_SOURCE_DIR}" source_date LAMMPS_SOURCE_VERSION)
if(NOT LAMMPS_SOURCE_VERSION STREQUAL LAMMPS_VERSION)
  message(FATAL_ERROR "LAMMPS version mismatch: the library is ${LAMMPS_VERSION} but "
                      "${LAMMPS_SOURCE_DIR}/src/version.h says ${LAMMPS_SOURCE_VERSION}. "
                      "Styles built against other headers would crash the library.")
endif()

# Every header the library ships must be byte-identical in the source tree.
get_target_property(lammps_include_dirs LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir ${lammps_include_dirs})
  file(GLOB shipped_headers "${dir}/*.h")
  foreach(header ${shipped_headers})
    get_filename_component(name ${header} NAME)
    if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/${name}")
      message(FATAL_ERROR "LAMMPS header mismatch: ${name} is installed but not in ${LAMMPS_SOURCE_DIR}/src")
    endif()
    file(SHA256 ${header} shipped_hash)
    file(SHA256 "${LAMMPS_SOURCE_DIR}/src/${name}" source_hash)
    if(NOT shipped_hash STREQUAL source_hash)
      message(FATAL_ERROR "LAMMPS header mismatch: ${header} differs from ${LAMMPS_SOURCE_DIR}/src/${name}")
    endif()
  endforeach()
endforeach()
message(STATUS "LAMMPS ${LAMMPS_VERSION}: library and headers from ${LAMMPS_SOURCE_DIR} match")

# The library's integer sizes, from the LAMMPS_<SIZES> definition its CMake package exports.
get_target_property(lammps_definitions LAMMPS::lammps INTERFACE_COMPILE_DEFINITIONS)
string(REGEX MATCH "LAMMPS_(SMALLBIG|BIGBIG|SMALLSMALL)" _ "${lammps_definitions}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "LAMMPS::lammps exports no LAMMPS_SMALLBIG/BIGBIG/SMALLSMALL definition "
                      "(got '${lammps_definitions}'): cannot tell its integer sizes")
endif()
string(TOLOWER ${CMAKE_MATCH_1} LAMMPS_SYSTEM_SIZES)
sawtooth_lammps_interface(lammps_system SOURCE_DIR "${LAMMPS_SOURCE_DIR}" SIZES ${LAMMPS_SYSTEM_SIZES} MPI ON)
