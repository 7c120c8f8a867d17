# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# The sawtooth LAMMPS styles. Two ways in:
#  - plugin-only build, this directory on its own, against any LAMMPS (29 Sep 2021 or later) with
#    the PLUGIN package: cmake -S plugin -B build-plugin -DLAMMPS_BUILD_DIR=<its build directory>
#    (or -DLAMMPS_SOURCE_DIR=<its source> -DLAMMPS_SIZES=<its sizes>); needs nlohmann-json (header
#    only), no GTest, Python or Eigen;
#  - the full build (top-level CMakeLists.txt): the lmp_sawtooth launcher on the system liblammps,
#    its plugin, and one plugin per LAMMPS host in SAWTOOTH_LAMMPS_HOSTS, for the tests.

# The contact law's loop has AVX-512, AVX2 and baseline versions (contact_batch.cpp): without
# fused multiply-add all do the same IEEE operations and give the same forces bit for bit, and
# single() and fix base/contact's distances those of the batches. Set here, before either build
# below creates its targets, for every build of the styles.
set_source_files_properties(contact_batch.cpp pair_gran_lj.cpp fix_base_contact.cpp fix_wall_cell.cpp
                            PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/Version.cmake)
  project(sawtoothplugin VERSION ${SAWTOOTH_VERSION} LANGUAGES CXX)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/BuildDefaults.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/LammpsPlugin.cmake)

  set(LAMMPS_BUILD_DIR "" CACHE PATH
      "CMake build directory of your LAMMPS (its CMakeCache.txt gives source, sizes and MPI)")
  set(LAMMPS_SOURCE_DIR "" CACHE PATH "Source tree (with src/) your LAMMPS was built from")
  set(LAMMPS_SIZES "" CACHE STRING
      "Integer sizes of your LAMMPS (smallbig, bigbig, smallsmall); default: from LAMMPS_BUILD_DIR, else smallbig")
  set(LAMMPS_MPI "" CACHE STRING "ON if your LAMMPS uses MPI, OFF for its serial STUBS; default: from LAMMPS_BUILD_DIR, else ON")
  set(source "${LAMMPS_SOURCE_DIR}")
  set(sizes "${LAMMPS_SIZES}")
  set(mpi "${LAMMPS_MPI}")
  if(LAMMPS_BUILD_DIR)
    sawtooth_lammps_build_settings("${LAMMPS_BUILD_DIR}" built)
    foreach(pair "source;SOURCE_DIR;built_SOURCE_DIR" "sizes;SIZES;built_SIZES" "mpi;MPI;built_MPI")
      list(GET pair 0 var)
      list(GET pair 1 option)
      list(GET pair 2 found)
      if(NOT "${${var}}" STREQUAL "" AND NOT "${${var}}" STREQUAL "${${found}}")
        message(FATAL_ERROR "LAMMPS_${option}=${${var}}, but your LAMMPS in ${LAMMPS_BUILD_DIR} "
                            "was built with ${${found}}: give only LAMMPS_BUILD_DIR")
      endif()
      set(${var} "${${found}}")
    endforeach()
  endif()
  if(NOT source)
    message(FATAL_ERROR "Say which LAMMPS to build for: -DLAMMPS_BUILD_DIR=<its CMake build "
                        "directory>, or -DLAMMPS_SOURCE_DIR=<its source tree> (plus LAMMPS_SIZES "
                        "and LAMMPS_MPI if it was not built with the defaults smallbig and MPI)")
  endif()
  if(NOT sizes)
    set(sizes smallbig)
    message(STATUS "LAMMPS_SIZES not given: assuming LAMMPS's default smallbig (the plugin "
                   "checks at load time and stops if your LAMMPS differs)")
  endif()
  if(mpi STREQUAL "")
    set(mpi ON)
  endif()
  sawtooth_lammps_interface(lammps_target SOURCE_DIR "${source}" SIZES ${sizes} MPI ${mpi})
  sawtooth_add_styles(sawtooth_styles lammps_target)
  sawtooth_add_plugin(sawtoothplugin OBJECTS sawtooth_styles LAMMPS lammps_target
                      OUTPUT_DIR ${CMAKE_BINARY_DIR})
  install(TARGETS sawtoothplugin sawtoothplugin_styles LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sawtooth)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../inputs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sawtooth/inputs)
  return()
endif()

# Full build: the styles against the system LAMMPS (lammps_system, cmake/LammpsSource.cmake).
sawtooth_add_styles(sawtooth_styles lammps_system)
sawtooth_add_plugin(sawtoothplugin OBJECTS sawtooth_styles LAMMPS lammps_system
                    OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugin)
install(TARGETS sawtoothplugin sawtoothplugin_styles LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sawtooth)

# sawtooth_launcher(<program> <objects>): the system LAMMPS with those styles built in.
function(sawtooth_launcher program objects)
  add_executable(${program} launcher/lmp_sawtooth.cpp $<TARGET_OBJECTS:${objects}>)
  target_include_directories(${program} BEFORE PRIVATE "${LAMMPS_SOURCE_DIR}/src")
  target_link_libraries(${program} PRIVATE lammps_system LAMMPS::lammps ${CMAKE_DL_LIBS})
  set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  sawtooth_provenance(${program})
endfunction()
sawtooth_launcher(lmp_sawtooth sawtooth_styles)
install(TARGETS lmp_sawtooth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The same launcher with the dispatch off (baseline x86-64 only), for the test that the AVX-512
# and AVX2 versions run the same trajectory bit for bit (tests/plugin/test_dispatch.py); not
# installed.
sawtooth_add_styles(sawtooth_styles_undispatched lammps_system)
target_compile_definitions(sawtooth_styles_undispatched PRIVATE SAWTOOTH_NO_DISPATCH)
sawtooth_launcher(lmp_sawtooth_undispatched sawtooth_styles_undispatched)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/inputs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sawtooth/inputs)

# PLUGIN hosts for the tests: one plugin per host, compiled against that host's own headers and
# sizes (a plugin built for one LAMMPS version must not be loaded into another), each with a
# wrapper bin/lmp_plugin_host_<year> that runs the host on its own liblammps (same soname as the
# system library, which has no PLUGIN package). The first host (tools/setup.sh: the system
# LAMMPS version) also answers to the old name bin/lmp_plugin_host, the partner of the plugin
# built for the system LAMMPS, plugin/sawtoothplugin.so.
set(SAWTOOTH_LAMMPS_HOSTS "" CACHE STRING
    "LAMMPS CMake build directories of PLUGIN-enabled hosts to test the plugin in (a ;-list)")
set(host_json "")
set(host_tags "")
foreach(host_build ${SAWTOOTH_LAMMPS_HOSTS})
  sawtooth_lammps_build_settings("${host_build}" host)
  sawtooth_lammps_source_version("${host_SOURCE_DIR}" host_date host_number)
  math(EXPR tag "${host_number} / 10000")
  if(tag IN_LIST host_tags)
    message(FATAL_ERROR "SAWTOOTH_LAMMPS_HOSTS holds two LAMMPS of ${tag}: give one per year")
  endif()
  list(APPEND host_tags ${tag})
  get_filename_component(host_real "${host_SOURCE_DIR}" REALPATH)
  get_filename_component(system_real "${LAMMPS_SOURCE_DIR}" REALPATH)
  if(host_real STREQUAL system_real AND host_SIZES STREQUAL LAMMPS_SYSTEM_SIZES AND host_MPI)
    set(objects sawtooth_styles)
    set(interface lammps_system)
  else()
    sawtooth_lammps_interface(lammps_${tag} SOURCE_DIR "${host_SOURCE_DIR}" SIZES ${host_SIZES} MPI ${host_MPI})
    sawtooth_add_styles(sawtooth_styles_${tag} lammps_${tag})
    set(objects sawtooth_styles_${tag})
    set(interface lammps_${tag})
  endif()
  sawtooth_add_plugin(sawtoothplugin_${tag} OBJECTS ${objects} LAMMPS ${interface}
                      OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugin/${tag})
  set(wrapper ${CMAKE_BINARY_DIR}/bin/lmp_plugin_host_${tag})
  set(names lmp_plugin_host_${tag})
  if(NOT host_json)
    list(APPEND names lmp_plugin_host)
  endif()
  foreach(name ${names})
    file(WRITE ${CMAKE_BINARY_DIR}/bin/${name}
         "#!/bin/sh\n# LAMMPS ${host_date} with the PLUGIN package, on its own library (generated by CMake)\n"
         "LD_LIBRARY_PATH=\"${host_LIBDIR}\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}\" "
         "exec \"${host_LMP}\" \"\$@\"\n")
    file(CHMOD ${CMAKE_BINARY_DIR}/bin/${name} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
         GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  endforeach()
  if(host_json)
    string(APPEND host_json ",")
  endif()
  string(APPEND host_json "\n    \"${tag}\": {\"lmp\": \"${wrapper}\", \"plugin\": "
         "\"$<TARGET_FILE:sawtoothplugin_${tag}>\", \"lammps_version\": \"${host_date}\", "
         "\"build\": \"${host_build}\"}")
endforeach()
set(SAWTOOTH_HOSTS_JSON "{${host_json}\n  }" PARENT_SCOPE)
set(SAWTOOTH_HOST_TAGS "${host_tags}" PARENT_SCOPE)
