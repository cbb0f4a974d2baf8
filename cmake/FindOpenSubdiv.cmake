# Finds OpenSubdiv's headers and CPU library.
#
# Debian's own OpenSubdivConfig.cmake (libosd-dev 3.5) names a static libosdCPU.a that the
# package does not ship, so find_package(OpenSubdiv CONFIG) fails. This module looks for the
# header and the shared osdCPU library directly and defines the imported target
# OpenSubdiv::osdCPU.
include(FindPackageHandleStandardArgs)

find_path(OpenSubdiv_INCLUDE_DIR NAMES opensubdiv/version.h)
find_library(OpenSubdiv_CPU_LIBRARY NAMES osdCPU)

if(OpenSubdiv_INCLUDE_DIR AND EXISTS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h")
  file(STRINGS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h" _osd_version_lines
       REGEX "#define OPENSUBDIV_VERSION_(MAJOR|MINOR|PATCH) ")
  foreach(_part MAJOR MINOR PATCH)
    string(REGEX REPLACE ".*OPENSUBDIV_VERSION_${_part} ([0-9]+).*" "\\1" _osd_${_part}
           "${_osd_version_lines}")
  endforeach()
  set(OpenSubdiv_VERSION "${_osd_MAJOR}.${_osd_MINOR}.${_osd_PATCH}")
endif()

find_package_handle_standard_args(OpenSubdiv
  REQUIRED_VARS OpenSubdiv_INCLUDE_DIR OpenSubdiv_CPU_LIBRARY
  VERSION_VAR OpenSubdiv_VERSION)

if(OpenSubdiv_FOUND AND NOT TARGET OpenSubdiv::osdCPU)
  add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED)
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES
    IMPORTED_LOCATION "${OpenSubdiv_CPU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}")
endif()
mark_as_advanced(OpenSubdiv_INCLUDE_DIR OpenSubdiv_CPU_LIBRARY)
