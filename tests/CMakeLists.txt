# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Test registration: one ctest entry per pytest file (so 'ctest -j2' runs them side by side),
# run through /usr/bin/python3 with the paths of this build, labelled by its room (tests/<room>/),
# so that 'ctest -L plugin' runs one room. Tests parametrized over the PLUGIN hosts (hosts.MODES,
# hosts.PLUGIN_MODES, or every engine: tests/support/runs.py ENGINES) mark every host
# but the first with 'lammps<year>': such a file gets one more entry per further host, labelled
# lammps<year> too (ctest -L lammps2025), and the hosts run side by side. Long physics runs are
# marked 'long' in pytest and left out; -DSAWTOOTH_LONG_TESTS=ON adds them as one entry labelled
# long (ctest -L long), still outside the default run of a build configured without it.
set(plugin_host_wrapper "")
if(SAWTOOTH_HOST_TAGS)
  set(plugin_host_wrapper "${CMAKE_BINARY_DIR}/bin/lmp_plugin_host")
endif()
if(TARGET sawtooth-ref)
  set(reference_exe "$<TARGET_FILE:sawtooth-ref>")
endif()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/sawtooth_paths.json CONTENT "{
  \"launcher\": \"$<TARGET_FILE:lmp_sawtooth>\",
  \"launcher_undispatched\": \"$<TARGET_FILE:lmp_sawtooth_undispatched>\",
  \"plugin\": \"$<TARGET_FILE:sawtoothplugin>\",
  \"plugin_host\": \"${plugin_host_wrapper}\",
  \"hosts\": ${SAWTOOTH_HOSTS_JSON},
  \"reference\": \"${reference_exe}\",
  \"mpirun\": \"${MPIEXEC_EXECUTABLE}\",
  \"lammps_source\": \"${LAMMPS_SOURCE_DIR}\",
  \"source_dir\": \"${CMAKE_SOURCE_DIR}\",
  \"version\": \"${PROJECT_VERSION}\"
}
")

set(further_hosts ${SAWTOOTH_HOST_TAGS})
if(further_hosts)
  list(REMOVE_AT further_hosts 0)
endif()
set(default_selection "not long")
foreach(tag ${further_hosts})
  string(APPEND default_selection " and not lammps${tag}")
endforeach()

function(add_pytest name file selection labels)
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest ${file} -ra --durations=5 -q -m "${selection}"
                   -p no:cacheprovider
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "SAWTOOTH_BUILD=${CMAKE_BINARY_DIR}"
                       TIMEOUT 900 LABELS "${labels}")
endfunction()

file(GLOB_RECURSE pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${pytest_files})
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${test_file})
  string(REGEX REPLACE "^tests/|\\.py$" "" name ${rel})
  string(REGEX REPLACE "/.*" "" room ${name})
  string(REPLACE "/" "." name ${name})
  add_pytest(pytest.${name} ${test_file} "${default_selection}" ${room})
  file(READ ${test_file} text)
  if(text MATCHES "hosts\\.(PLUGIN_MODES|MODES)|runs\\.ENGINES")
    foreach(tag ${further_hosts})
      add_pytest(pytest.${name}.lammps${tag} ${test_file} "lammps${tag} and not long"
                 "${room};lammps${tag}")
    endforeach()
  endif()
endforeach()

option(SAWTOOTH_LONG_TESTS "Register the long physics runs (pytest marker long) as ctest -L long" OFF)
if(SAWTOOTH_LONG_TESTS)
  add_pytest(pytest.long ${CMAKE_CURRENT_SOURCE_DIR} "long" long)
  set_tests_properties(pytest.long PROPERTIES TIMEOUT 36000)
endif()

# Formatting and lint of the whole tree (clang-format, black, pyflakes: docs/formatting.md)
add_test(NAME format COMMAND ${CMAKE_SOURCE_DIR}/tools/check-format)
set_tests_properties(format PROPERTIES TIMEOUT 300 LABELS format)
