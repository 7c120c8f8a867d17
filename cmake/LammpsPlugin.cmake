# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# How the sawtooth styles are compiled against one LAMMPS: its source headers, its integer sizes,
# MPI or its serial stubs. Used by the plugin-only build (plugin/ as the top directory) and by the
# full build (one plugin per configured LAMMPS host), so that both compile the styles the same way.
include_guard(GLOBAL)
set(SAWTOOTH_PLUGIN_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../plugin)
get_filename_component(SAWTOOTH_PLUGIN_SOURCE_DIR ${SAWTOOTH_PLUGIN_SOURCE_DIR} ABSOLUTE)
include(${CMAKE_CURRENT_LIST_DIR}/Provenance.cmake)

set(SAWTOOTH_LAMMPS_SIZES_VALUES smallbig bigbig smallsmall)

# sawtooth_lammps_source_version(<dir> <date-var> <number-var>): the version of a LAMMPS source
# tree from src/version.h, as printed ("4 Feb 2025") and as YYYYMMDD (20250204).
function(sawtooth_lammps_source_version dir date_var number_var)
  if(NOT EXISTS "${dir}/src/version.h" OR NOT EXISTS "${dir}/src/lammpsplugin.h"
     OR NOT EXISTS "${dir}/src/fmt/format.h")
    message(FATAL_ERROR "'${dir}' is not a LAMMPS source tree: src/version.h, src/lammpsplugin.h or "
                        "src/fmt/format.h is missing. Give the top directory of the LAMMPS source "
                        "(29 Sep 2021 or later) that your LAMMPS was built from.")
  endif()
  file(STRINGS "${dir}/src/version.h" line REGEX "define LAMMPS_VERSION ")
  if(NOT line MATCHES "\"([0-9]+) ([A-Za-z]+) ([0-9]+)\"")
    message(FATAL_ERROR "${dir}/src/version.h: cannot read LAMMPS_VERSION from '${line}'")
  endif()
  set(day ${CMAKE_MATCH_1})
  set(year ${CMAKE_MATCH_3})
  set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND months "${CMAKE_MATCH_2}" month)
  math(EXPR month "${month} + 1")
  math(EXPR number "${year} * 10000 + ${month} * 100 + ${day}")
  if(number LESS 20210929)
    message(FATAL_ERROR "${dir} is LAMMPS ${CMAKE_MATCH_1} ${CMAKE_MATCH_2} ${year}: the sawtooth "
                        "plugin needs 29 Sep 2021 or later (the plugin interface it uses)")
  endif()
  set(${date_var} "${CMAKE_MATCH_1} ${CMAKE_MATCH_2} ${year}" PARENT_SCOPE)
  set(${number_var} ${number} PARENT_SCOPE)
endfunction()

# sawtooth_lammps_build_settings(<build-dir> <prefix>): what a LAMMPS CMake build directory was
# configured with, from its CMakeCache.txt: <prefix>_SOURCE_DIR, <prefix>_SIZES, <prefix>_MPI
# (ON/OFF), <prefix>_LMP and <prefix>_LIBDIR (the lmp executable and the directory of its
# liblammps: installed if it was installed, else in the build).
function(sawtooth_lammps_build_settings build_dir prefix)
  set(cache "${build_dir}/CMakeCache.txt")
  if(NOT EXISTS "${cache}")
    message(FATAL_ERROR "'${build_dir}' is not a LAMMPS CMake build directory (no CMakeCache.txt)")
  endif()
  foreach(key CMAKE_HOME_DIRECTORY LAMMPS_SIZES BUILD_MPI CMAKE_INSTALL_PREFIX CMAKE_INSTALL_LIBDIR PKG_PLUGIN)
    file(STRINGS "${cache}" line REGEX "^${key}:[A-Z]+=")
    string(REGEX REPLACE "^${key}:[A-Z]+=" "" value "${line}")
    set(${key} "${value}")
  endforeach()
  if(NOT PKG_PLUGIN)
    message(FATAL_ERROR "The LAMMPS in ${build_dir} was built without the PLUGIN package: "
                        "reconfigure it with -DPKG_PLUGIN=on (and -DBUILD_SHARED_LIBS=on), or use "
                        "the lmp_sawtooth launcher")
  endif()
  get_filename_component(source "${CMAKE_HOME_DIRECTORY}" DIRECTORY)
  set(${prefix}_SOURCE_DIR "${source}" PARENT_SCOPE)
  set(${prefix}_SIZES "${LAMMPS_SIZES}" PARENT_SCOPE)
  if(BUILD_MPI)
    set(${prefix}_MPI ON PARENT_SCOPE)
  else()
    set(${prefix}_MPI OFF PARENT_SCOPE)
  endif()
  if(EXISTS "${CMAKE_INSTALL_PREFIX}/bin/lmp")
    set(${prefix}_LMP "${CMAKE_INSTALL_PREFIX}/bin/lmp" PARENT_SCOPE)
    set(${prefix}_LIBDIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}" PARENT_SCOPE)
  else()
    set(${prefix}_LMP "${build_dir}/lmp" PARENT_SCOPE)
    set(${prefix}_LIBDIR "${build_dir}" PARENT_SCOPE)
  endif()
endfunction()

# sawtooth_lammps_interface(<target> SOURCE_DIR <dir> SIZES <sizes> MPI <ON|OFF>): an interface
# target carrying everything needed to compile against that LAMMPS, and LAMMPS_VERSION_NUMBER
# (YYYYMMDD, as lammps_version() returns it) for the plugin's load-time check.
function(sawtooth_lammps_interface target)
  cmake_parse_arguments(arg "" "SOURCE_DIR;SIZES;MPI" "" ${ARGN})
  if(NOT arg_SIZES IN_LIST SAWTOOTH_LAMMPS_SIZES_VALUES)
    message(FATAL_ERROR "LAMMPS integer sizes '${arg_SIZES}' are not one of "
                        "${SAWTOOTH_LAMMPS_SIZES_VALUES} (LAMMPS_SIZES of your LAMMPS build)")
  endif()
  sawtooth_lammps_source_version("${arg_SOURCE_DIR}" date number)
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE "${arg_SOURCE_DIR}/src")
  string(TOUPPER ${arg_SIZES} sizes)
  # LAMMPS compiles itself without the deprecated MPI C++ bindings; a plugin that pulls them in
  # needs symbols (MPI::Datatype::Free) a LAMMPS 2025 process does not have.
  target_compile_definitions(${target} INTERFACE LAMMPS_${sizes} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX
                             LAMMPS_VERSION_NUMBER=${number})
  if(arg_MPI)
    set(MPI_CXX_SKIP_MPICXX ON)
    find_package(MPI REQUIRED COMPONENTS CXX)
    target_link_libraries(${target} INTERFACE MPI::MPI_CXX)
  else()
    # serial LAMMPS: its MPI stubs live in liblammps; only their header is needed here
    target_include_directories(${target} INTERFACE "${arg_SOURCE_DIR}/src/STUBS")
  endif()
  set_target_properties(${target} PROPERTIES INTERFACE_SAWTOOTH_LAMMPS_VERSION "${date}")
  message(STATUS "sawtooth styles for LAMMPS ${date} (${arg_SOURCE_DIR}), sizes ${arg_SIZES}, "
                 "MPI ${arg_MPI}")
endfunction()

# sawtooth_add_styles(<objects> <lammps-interface>): the sawtooth styles compiled once against
# one LAMMPS, as an object library that plugins and the launcher link.
function(sawtooth_add_styles target lammps)
  set(dir ${SAWTOOTH_PLUGIN_SOURCE_DIR})
  add_library(${target} OBJECT ${dir}/pair_gran_lj.cpp ${dir}/contact_batch.cpp ${dir}/pair_list.cpp ${dir}/fix_flow_strata.cpp ${dir}/fix_flow_field.cpp ${dir}/fix_nve_disc.cpp ${dir}/fix_vibrate.cpp ${dir}/fix_base_contact.cpp ${dir}/fix_wall_cell.cpp
              ${dir}/check_variable.cpp ${dir}/citation.cpp ${dir}/default_log.cpp ${dir}/style_args.cpp ${dir}/styles.cpp)
  # fix flow/strata writes its summary with nlohmann-json (header only; ordered_json: 3.9 on)
  find_package(nlohmann_json 3.9 CONFIG QUIET)
  if(NOT nlohmann_json_FOUND)
    message(FATAL_ERROR "nlohmann-json 3.9 or later was not found: fix flow/strata writes its "
                        "summary with it. Install it (Debian/Ubuntu: nlohmann-json3-dev), or give "
                        "-Dnlohmann_json_DIR=<the directory of its nlohmann_jsonConfig.cmake>")
  endif()
  target_link_libraries(${target} PUBLIC ${lammps} PRIVATE nlohmann_json::nlohmann_json)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # no errno from sqrt: lets it inline in the contact law's loop (3 % faster); nothing reads errno
  target_compile_options(${target} PRIVATE -Wall -Wextra -fno-math-errno)
  sawtooth_provenance(${target})
endfunction()

# sawtooth_add_plugin(<target> OBJECTS <objects> LAMMPS <interface> OUTPUT_DIR <dir>): the plugin,
# two files side by side: sawtoothplugin.so, a loader that uses only LAMMPS's C interface, so that
# it opens in any LAMMPS and can refuse one of another version (plugin/sawtoothplugin.cpp), and
# sawtoothstyles.so, the styles from those objects (target <target>_styles), which it opens once
# the version is right. Both are resolved against the host process at load time, so they link no
# liblammps. LAMMPS_PLUGIN_PATH autoloads only files ending in plugin.so: the loader.
function(sawtooth_add_plugin target)
  cmake_parse_arguments(arg "" "OBJECTS;LAMMPS;OUTPUT_DIR" "" ${ARGN})
  add_library(${target}_styles MODULE $<TARGET_OBJECTS:${arg_OBJECTS}>)
  target_link_libraries(${target}_styles PRIVATE ${arg_LAMMPS})
  set_target_properties(${target}_styles PROPERTIES PREFIX "" OUTPUT_NAME sawtoothstyles
                        SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${arg_OUTPUT_DIR})
  add_library(${target} MODULE ${SAWTOOTH_PLUGIN_SOURCE_DIR}/sawtoothplugin.cpp)
  target_link_libraries(${target} PRIVATE ${arg_LAMMPS} ${CMAKE_DL_LIBS})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME sawtoothplugin SUFFIX ".so"
                        LIBRARY_OUTPUT_DIRECTORY ${arg_OUTPUT_DIR})
  add_dependencies(${target} ${target}_styles)
endfunction()
