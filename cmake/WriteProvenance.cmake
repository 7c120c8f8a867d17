# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Run at build time (cmake -P): writes OUTPUT, a header with the project version, the git commit
# and whether the work tree had uncommitted changes, rewritten only when one of them changed.
# safe.directory: a user building from a checkout owned by someone else still gets the commit.
# Inputs: SOURCE_DIR, VERSION, OUTPUT. Outside a git checkout (a release tarball) the commit is
# "unknown".
find_package(Git QUIET)
set(commit unknown)
set(dirty false)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} -c safe.directory=${SOURCE_DIR} rev-parse HEAD
                  OUTPUT_VARIABLE head RESULT_VARIABLE no_git OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT no_git)
    set(commit ${head})
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} -c safe.directory=${SOURCE_DIR} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(changes)
      set(dirty true)
    endif()
  endif()
endif()
set(text "// Generated at build time by cmake/WriteProvenance.cmake: do not edit.
#pragma once
#define SAWTOOTH_VERSION \"${VERSION}\"
#define SAWTOOTH_GIT_COMMIT \"${commit}\"
#define SAWTOOTH_GIT_DIRTY ${dirty}
")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
