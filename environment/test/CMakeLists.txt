# Unit tests of the environment layer: one GoogleTest executable, every test registered with ctest
# (label "environment"). They compare against the seeds' worked examples (with errata), ERFA,
# official IGRF values and conservation laws.
formsim_unit_test(environment_test
  SOURCES
    time_test.cpp
    earth_test.cpp
    sun_test.cpp
    moon_test.cpp
    igrf_test.cpp
    orbit_test.cpp
    relative_orbit_test.cpp
    atmosphere_test.cpp
    eclipse_test.cpp
  DEPS formsim::environment PkgConfig::ERFA
  LABELS environment)
if(TARGET environment_test)
  target_compile_definitions(environment_test PRIVATE
    FORMSIM_IGRF14_TABLE_PATH="${FORMSIM_IGRF14_TABLE}")
endif()
