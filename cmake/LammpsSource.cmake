# Locates the LAMMPS source tree whose headers match the installed library exactly (Debian ships
# an incomplete header set: no fmt/, exceptions.h, command.h, lammpsplugin.h ...).
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (with src/) matching the installed liblammps")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammpsplugin.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/fmt/format.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' is not a LAMMPS source tree with "
                      "src/lammpsplugin.h and src/fmt/: run tools/setup.sh, or pass "
                      "-DLAMMPS_SOURCE_DIR=<your LAMMPS source of version ${LAMMPS_VERSION}>")
endif()

# The library's version (YYYYMMDD from LAMMPSConfigVersion) must equal the source's version.h.
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" version_line REGEX "define LAMMPS_VERSION")
string(REGEX MATCH "\"([0-9]+) ([A-Za-z]+) ([0-9]+)\"" _ "${version_line}")
set(day ${CMAKE_MATCH_1})
set(month_name ${CMAKE_MATCH_2})
set(year ${CMAKE_MATCH_3})
set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND months "${month_name}" month_index)
math(EXPR month "${month_index} + 1")
if(month LESS 10)
  set(month "0${month}")
endif()
if(day LESS 10)
  set(day "0${day}")
endif()
set(LAMMPS_SOURCE_VERSION "${year}${month}${day}")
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
    file(SHA256 ${header} shipped_hash)
    if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/${name}")
      message(FATAL_ERROR "LAMMPS header mismatch: ${name} is installed but not in ${LAMMPS_SOURCE_DIR}/src")
    endif()
    file(SHA256 "${LAMMPS_SOURCE_DIR}/src/${name}" source_hash)
    if(NOT shipped_hash STREQUAL source_hash)
      message(FATAL_ERROR "LAMMPS header mismatch: ${header} differs from ${LAMMPS_SOURCE_DIR}/src/${name}")
    endif()
  endforeach()
endforeach()
message(STATUS "LAMMPS ${LAMMPS_VERSION}: library and headers from ${LAMMPS_SOURCE_DIR} match")

# Header-only interface: compile against the full source headers, link nothing.
add_library(lammps_headers INTERFACE)
target_include_directories(lammps_headers INTERFACE "${LAMMPS_SOURCE_DIR}/src")
target_compile_definitions(lammps_headers INTERFACE LAMMPS_SMALLBIG)
target_link_libraries(lammps_headers INTERFACE MPI::MPI_CXX)
