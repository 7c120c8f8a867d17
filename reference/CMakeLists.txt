# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Independent reference kernel of the sawtooth model: library, command-line driver and unit tests.
# Shares no code with plugin/ on purpose: agreement between the two is evidence, not tautology.

# JSON through Debian's nlohmann-json3-dev (header only)
find_package(nlohmann_json 3.2 REQUIRED)
# --version and the provenance keys of summary.json
include(${CMAKE_SOURCE_DIR}/cmake/Provenance.cmake)

# sawtooth_ref_kernel(<library> <program>): the kernel library and its command-line driver.
function(sawtooth_ref_kernel library program)
  add_library(${library} STATIC
    src/files.cpp
    src/params.cpp
    src/sawtooth_base.cpp
    src/scene.cpp
    src/cell_list.cpp
    src/integrator.cpp
    src/diagnostics.cpp
    src/strata.cpp
    src/series.cpp
    src/measurement.cpp
    src/flow_field.cpp
    src/data_file.cpp
    src/cell3d.cpp
    src/integrator3d.cpp
    src/output.cpp
    src/run.cpp)
  target_include_directories(${library} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${library} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
  # -fno-math-errno: nothing reads errno, and without it std::sqrt blocks vectorising the contact
  # loop. -ffp-contract=off: no fused multiply-add, so that the AVX2 and AVX-512 versions of the
  # hot loops (dispatch.h), or a build with -march=native, give the same trajectory bit for bit.
  # -fno-trapping-math: nothing traps on floating-point exceptions, and without it GCC keeps every
  # conditional (minimum image, the rebuild and box tests) a branch instead of a vectorised
  # select; it changes no result (operations and their order stay as written).
  target_compile_options(${library} PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno
                         -fno-trapping-math -ffp-contract=off)
  add_executable(${program} app/main.cpp)
  target_link_libraries(${program} PRIVATE ${library})
  set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  sawtooth_provenance(${program})
  sawtooth_provenance(${library})
endfunction()

sawtooth_ref_kernel(sawtooth_ref sawtooth-ref)
install(TARGETS sawtooth-ref RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The same kernel with the dispatch off (baseline x86-64 only), for the test below; not installed.
sawtooth_ref_kernel(sawtooth_ref_undispatched sawtooth-ref-undispatched)
target_compile_definitions(sawtooth_ref_undispatched PUBLIC SAWTOOTH_REF_NO_DISPATCH)

# The floor of a step on this processor (bench/kernel_floor.py); not installed. Fused
# multiply-adds allowed: the floor need not be bit for bit the kernel's.
add_executable(sawtooth-ref-floor bench/kernel_floor.cpp)
target_link_libraries(sawtooth-ref-floor PRIVATE sawtooth_ref)
target_compile_options(sawtooth-ref-floor PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno
                       -fno-trapping-math -ffp-contract=fast)
set_target_properties(sawtooth-ref-floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(reference_unit_tests
  tests/test_files.cpp
  tests/test_contact.cpp
  tests/test_contact3d.cpp
  tests/test_cell3d.cpp
  tests/test_sawtooth_base.cpp
  tests/test_strata.cpp
  tests/test_integrator.cpp
  tests/test_diagnostics.cpp
  tests/test_measurement.cpp
  tests/test_params.cpp
  tests/test_scene.cpp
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
# The versions the dispatch picks (AVX-512 or AVX2 where the processor has them) must do the
# baseline's IEEE operations: the settling of a fresh grid, where any difference grows, must end
# in the same state bit for bit (on a processor without AVX2 both run the baseline).
set(REFERENCE_DISPATCH_DIR ${CMAKE_CURRENT_BINARY_DIR}/dispatch)
add_test(NAME reference_dispatch_same_trajectory
         COMMAND sh -c "for exe in \"$0\" \"$1\"; do d=\"$2/$(basename \"$exe\")\"; \"$exe\" --h 4 --s 20 --cycles 30 --equilibrate 0 --blocks 1 --out \"$d\" --write_data \"$d/final.data\" > /dev/null || exit 1; done; cmp \"$2/sawtooth-ref/final.data\" \"$2/sawtooth-ref-undispatched/final.data\" && cmp \"$2/sawtooth-ref/strata.dat\" \"$2/sawtooth-ref-undispatched/strata.dat\""
                 $<TARGET_FILE:sawtooth-ref> $<TARGET_FILE:sawtooth-ref-undispatched>
                 ${REFERENCE_DISPATCH_DIR})
set_tests_properties(reference_dispatch_same_trajectory PROPERTIES TIMEOUT 120 LABELS reference)
set_tests_properties(reference_cli_smoke PROPERTIES FIXTURES_SETUP reference_smoke TIMEOUT 120
                     LABELS reference)
set_tests_properties(reference_strata_readable_by_lammps_python PROPERTIES
                     FIXTURES_REQUIRED reference_smoke TIMEOUT 60 LABELS reference)
set_tests_properties(reference_cli_rejects_bad_value PROPERTIES TIMEOUT 10 LABELS reference)
