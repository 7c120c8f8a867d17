# Test registration: one ctest entry per pytest file (so 'ctest -j2' runs them side by side),
# run through /usr/bin/python3 with the paths of this build. Long physics runs are marked 'long'
# in pytest and left out here (see README: how to run them).
if(SAWTOOTH_PLUGIN_HOST)
  set(plugin_host_wrapper "${CMAKE_BINARY_DIR}/bin/lmp_plugin_host")
endif()
if(TARGET sawtooth-ref)
  set(reference_exe "$<TARGET_FILE:sawtooth-ref>")
endif()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/sawtooth_paths.json CONTENT "{
  \"launcher\": \"$<TARGET_FILE:lmp_sawtooth>\",
  \"plugin\": \"$<TARGET_FILE:sawtoothplugin>\",
  \"plugin_host\": \"${plugin_host_wrapper}\",
  \"reference\": \"${reference_exe}\",
  \"mpirun\": \"${MPIEXEC_EXECUTABLE}\",
  \"lammps_source\": \"${LAMMPS_SOURCE_DIR}\"
}
")

file(GLOB_RECURSE pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${pytest_files})
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${test_file})
  string(REGEX REPLACE "^tests/|\\.py$" "" name ${rel})
  string(REPLACE "/" "." name ${name})
  add_test(NAME pytest.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest ${test_file} -ra --durations=5 -q -m "not long"
                   -p no:cacheprovider
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pytest.${name} PROPERTIES ENVIRONMENT "SAWTOOTH_BUILD=${CMAKE_BINARY_DIR}"
                       TIMEOUT 900)
endforeach()
