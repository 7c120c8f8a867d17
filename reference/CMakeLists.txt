# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Independent reference kernel of the sawtooth model: library, command-line driver and unit tests.
# Shares no code with plugin/ on purpose: agreement between the two is evidence, not tautology.

add_library(sawtooth_ref STATIC
  src/params.cpp
  src/sawtooth_base.cpp
  src/scene.cpp
  src/cell_list.cpp
  src/integrator.cpp
  src/strata.cpp
  src/data_file.cpp
  src/output.cpp
  src/run.cpp)
target_include_directories(sawtooth_ref PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# JSON through Debian's nlohmann-json3-dev (header only)
find_package(nlohmann_json 3.2 REQUIRED)
target_link_libraries(sawtooth_ref PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# -fno-math-errno: nothing reads errno, and without it std::sqrt blocks vectorising the contact loop.
# -ffp-contract=off: no fused multiply-add, so that the AVX2 versions of the hot loops
# (dispatch.h), or a build with -march=native, give the same trajectory bit for bit.
# -fno-trapping-math: nothing traps on floating-point exceptions, and without it GCC keeps every
# conditional (minimum image, the rebuild and box tests) a branch instead of a vectorised select;
# it changes no result (operations and their order stay as written).
target_compile_options(sawtooth_ref PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno
                       -fno-trapping-math -ffp-contract=off)

add_executable(sawtooth-ref app/main.cpp)
target_link_libraries(sawtooth-ref PRIVATE sawtooth_ref)
set_target_properties(sawtooth-ref PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS sawtooth-ref RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# --version and the provenance keys of summary.json
include(${CMAKE_SOURCE_DIR}/cmake/Provenance.cmake)
sawtooth_provenance(sawtooth-ref)
sawtooth_provenance(sawtooth_ref)

add_executable(reference_unit_tests
  tests/test_contact.cpp
  tests/test_sawtooth_base.cpp
  tests/test_strata.cpp
  tests/test_integrator.cpp
  tests/test_params.cpp
  tests/test_data_file.cpp)
target_link_libraries(reference_unit_tests PRIVATE sawtooth_ref GTest::gtest_main)
target_compile_options(reference_unit_tests PRIVATE -Wall -Wextra)

include(GoogleTest)
gtest_discover_tests(reference_unit_tests TEST_PREFIX "reference." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 LABELS reference)

# End-to-end: a tiny measured run must finish, and its strata.dat must parse with LAMMPS' own reader.
set(REFERENCE_SMOKE_DIR ${CMAKE_CURRENT_BINARY_DIR}/smoke)
add_test(NAME reference_cli_smoke
         COMMAND sawtooth-ref --h 1 --s 10 --cycles 3 --equilibrate 1 --blocks 2
                 --out ${REFERENCE_SMOKE_DIR})
add_test(NAME reference_strata_readable_by_lammps_python
         COMMAND ${Python3_EXECUTABLE} -c
                 "import json,sys; from lammps.formats import AvgChunkFile; d=sys.argv[1]; a=AvgChunkFile(d+'/strata.dat'); s=json.load(open(d+'/summary.json')); assert len(a.timesteps)==2 and s['blocks_done']==2, (a.timesteps, s['blocks_done'])"
                 ${REFERENCE_SMOKE_DIR})
add_test(NAME reference_cli_version
         COMMAND sh -c "\"$0\" --version | grep -q '^sawtooth-ref ${PROJECT_VERSION} (commit '" $<TARGET_FILE:sawtooth-ref>)
set_tests_properties(reference_cli_version PROPERTIES TIMEOUT 10 LABELS reference)
add_test(NAME reference_cli_rejects_bad_value
         COMMAND sh -c "\"$0\" --gentle 1.5; test $? -eq 2" $<TARGET_FILE:sawtooth-ref>)
set_tests_properties(reference_cli_smoke PROPERTIES FIXTURES_SETUP reference_smoke TIMEOUT 120
                     LABELS reference)
set_tests_properties(reference_strata_readable_by_lammps_python PROPERTIES
                     FIXTURES_REQUIRED reference_smoke TIMEOUT 60 LABELS reference)
set_tests_properties(reference_cli_rejects_bad_value PROPERTIES TIMEOUT 10 LABELS reference)
