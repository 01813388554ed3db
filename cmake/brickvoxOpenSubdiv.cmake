# OpenSubdiv::osdCPU as an IMPORTED target. Debian's OpenSubdivConfig.cmake names static libraries
# that are not shipped, so find the header and the shared library directly. Used by the build and,
# installed, by brickvoxConfig.cmake (the static brickvox's link interface names this target).
if(NOT TARGET OpenSubdiv::osdCPU)
  find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h)
  find_library(OPENSUBDIV_OSDCPU_LIBRARY osdCPU)
  if(NOT OPENSUBDIV_INCLUDE_DIR OR NOT OPENSUBDIV_OSDCPU_LIBRARY)
    message(FATAL_ERROR "OpenSubdiv not found (opensubdiv/far/topologyRefiner.h: ${OPENSUBDIV_INCLUDE_DIR}, "
                        "osdCPU: ${OPENSUBDIV_OSDCPU_LIBRARY}); on Debian install libosd-dev")
  endif()
  add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED GLOBAL)
  # An imported target's include directories are SYSTEM for its users: OpenSubdiv's headers warn
  # under -Wall -Wextra.
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES
    IMPORTED_LOCATION ${OPENSUBDIV_OSDCPU_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${OPENSUBDIV_INCLUDE_DIR})
endif()
