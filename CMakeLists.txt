cmake_minimum_required(VERSION 3.22)
project(formsim VERSION 0.1.0 DESCRIPTION "Distributed spacecraft-formation attitude simulator" LANGUAGES C CXX)

# Release by default: the simulator is benchmarked and run for real.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FORMSIM_BUILD_TESTS "Build unit and multi-process tests" ON)
option(FORMSIM_BUILD_BENCHMARKS "Build benchmarks" ON)
option(FORMSIM_WERROR "Treat warnings in project code as errors" ON)
# Sanitizers for every target, e.g. -DFORMSIM_SANITIZE=address,undefined (CMakePresets.json: asan-ubsan).
# UBSan does not recover: the first report ends the program, so a test that meets one fails.
set(FORMSIM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
if(FORMSIM_SANITIZE)
  add_compile_options(-fsanitize=${FORMSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FORMSIM_SANITIZE})
endif()
# libFuzzer fuzzers of fuzz/ (clang only; CMakePresets.json: fuzz); without it they are corpus replays.
option(FORMSIM_FUZZ "Build the fuzz targets as libFuzzer fuzzers (clang)" OFF)
if(FORMSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FORMSIM_FUZZ needs clang (Debian: clang-14 libclang-rt-14-dev; scripts/setup installs them)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzers in every library they reach
endif()

# ---- dependencies (all from Debian 12 packages, see scripts/setup) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
find_package(LAPACK REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
# matplotlib comes from Debian's python3-matplotlib, i.e. the system interpreter.
find_program(FORMSIM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FORMSIM_PYTHON)
  find_program(FORMSIM_PYTHON NAMES python3 REQUIRED)
endif()
if(FORMSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(FORMSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(FormsimTargets)

# Generated version header shared by every executable.
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/formsim/version.hpp @ONLY)

# ---- layers, bottom to top (docs/ARCHITECTURE.md); dependencies point down only ----
add_subdirectory(environment)   # 1. space environment: plain C++ + Eigen + ERFA
add_subdirectory(vehicle)       # 2. vehicle models: attitude maths, dynamics, sensors, estimators, control
add_subdirectory(coordinator)   # 3. coordinator models: relative attitude, group strategies
add_subdirectory(sim)           # 3½. scenarios, assembly, tick semantics, telemetry: the one wiring place
add_subdirectory(idl)           # 4a. topic types, generated for both vendors
add_subdirectory(messaging)     # 4b. vendor-neutral messaging layer with Fast DDS and Cyclone DDS back ends
add_subdirectory(apps)          # 5. processes: formsim, formsim-probe, formsim-vehicle, formsim-coordinator
add_subdirectory(python)        # the Python module formsim (pybind11): run, load, env
if(FORMSIM_BUILD_TESTS)
  add_subdirectory(tests)       # what spans processes
  add_subdirectory(fuzz)        # fuzz targets of the readers and wire decoders (replayed, or fuzzed with clang)
endif()
if(FORMSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

formsim_check_layers()

# ---- install (cmake --install BUILD --prefix P) and package (cpack -G DEB) ----
# P/bin: every executable; P/share/formsim: plot_run.py (+ the interpreter it runs under), scenarios/,
# config/ (DDS discovery files, found by the processes relative to themselves); P/lib and
# P/include/formsim: the model libraries and their headers, with find_package(formsim) support.
install(FILES scripts/plot_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/formsim)
install(CODE "file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/formsim/plot_run.python\" \"${FORMSIM_PYTHON}\\n\")")
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/formsim/scenarios FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")
install(DIRECTORY config/docker DESTINATION ${CMAKE_INSTALL_DATADIR}/formsim/config FILES_MATCHING PATTERN "*.xml")
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/formsim)
include(CMakePackageConfigHelpers)
set(FORMSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/formsim)
install(EXPORT formsimTargets NAMESPACE formsim:: DESTINATION ${FORMSIM_CMAKE_DIR})
configure_package_config_file(cmake/formsimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake
                              INSTALL_DESTINATION ${FORMSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake
        DESTINATION ${FORMSIM_CMAKE_DIR})

set(CPACK_PACKAGE_NAME formsim)
set(CPACK_PACKAGE_VENDOR "formsim")
set(CPACK_PACKAGE_CONTACT "formsim maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: the Debian packages of every shared library linked
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib")  # formsim run's plots (optional)
include(CPack)
