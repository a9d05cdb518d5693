# Layer 1 — environment: time scales, Earth shape and frames, Sun, Moon, IGRF-14, orbits, eclipse.
# Plain C++ + Eigen + ERFA; no DDS, no global state, no I/O besides an optional coefficient file.

# The IGRF-14 coefficient table is embedded at build time (docs/ARCHITECTURE.md).
set(FORMSIM_IGRF14_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/data/igrf14coeffs.txt)
set(FORMSIM_IGRF14_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/igrf14_table.cpp)
add_custom_command(
  OUTPUT ${FORMSIM_IGRF14_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${FORMSIM_IGRF14_TABLE} -DOUTPUT=${FORMSIM_IGRF14_EMBEDDED}
          -DSYMBOL=kIgrf14Table -DNAMESPACE=formsim::environment::detail
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${FORMSIM_IGRF14_TABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the IGRF-14 coefficient table"
  VERBATIM)

formsim_model_library(environment LAYER environment
  SOURCES
    time.cpp
    earth.cpp
    sun.cpp
    moon.cpp
    igrf.cpp
    orbit.cpp
    relative_orbit.cpp
    atmosphere.cpp
    eclipse.cpp
    ${FORMSIM_IGRF14_EMBEDDED}
  DEPS Eigen3::Eigen PkgConfig::ERFA)

if(FORMSIM_BUILD_TESTS)
  add_subdirectory(test)
endif()
