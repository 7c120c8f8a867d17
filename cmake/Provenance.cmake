# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# sawtooth_provenance(<target>): lets <target> #include "sawtooth_provenance.h" (SAWTOOTH_VERSION,
# SAWTOOTH_GIT_COMMIT, SAWTOOTH_GIT_DIRTY). The header is refreshed on every build, so that a
# binary never reports a stale commit; it is rewritten only when the commit or dirty flag changes.
set(SAWTOOTH_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})

function(sawtooth_provenance target)
  set(dir ${PROJECT_BINARY_DIR}/provenance)
  if(NOT TARGET sawtooth_provenance_refresh)
    get_filename_component(source_dir ${SAWTOOTH_CMAKE_DIR} DIRECTORY)
    add_custom_target(sawtooth_provenance_refresh
      COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${source_dir} -DVERSION=${PROJECT_VERSION}
              -DOUTPUT=${dir}/sawtooth_provenance.h -P ${SAWTOOTH_CMAKE_DIR}/WriteProvenance.cmake
      BYPRODUCTS ${dir}/sawtooth_provenance.h VERBATIM)
  endif()
  target_include_directories(${target} PRIVATE ${dir})
  add_dependencies(${target} sawtooth_provenance_refresh)
endfunction()
