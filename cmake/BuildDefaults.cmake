# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
# Settings shared by the full build and the plugin-only build (plugin/), after project():
# out-of-source only, C++17, Release by default, the install layout, and MPI without its C++
# bindings (LAMMPS builds that way, and a plugin must match the host it is loaded into).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported: use 'cmake -S <source> -B build'")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
set(MPI_CXX_SKIP_MPICXX ON)
