# Fuzz targets (fuzz/README.md). With FORMSIM_FUZZ (clang): libFuzzer fuzzers, and a ctest per target
# (label fuzz) that fuzzes it for FORMSIM_FUZZ_SECONDS from its seed corpus. Without: each target is
# linked with replay_main.cpp, and a ctest (label fuzz) replays its seed corpus and every input that
# once failed (fuzz/regressions/<target>/) — so a fixed finding stays fixed in every build.
set(FORMSIM_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in ctest (FORMSIM_FUZZ builds)")
add_custom_target(formsim_fuzz)
set(_fuzz_run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)

function(formsim_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SEEDS" ${ARGN})
  if(FORMSIM_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(mode fuzz)
  else()
    add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    set(mode replay)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  formsim_warnings(${name})
  add_dependencies(formsim_fuzz ${name})
  add_test(NAME fuzz_${name}
           COMMAND bash ${_fuzz_run} ${mode} $<TARGET_FILE:${name}> ${FORMSIM_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${ARG_SEEDS})
  math(EXPR timeout "${FORMSIM_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

formsim_fuzz_target(scenario_fuzz SOURCES scenario_fuzz.cpp DEPS formsim::sim
                    SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/tests/scenarios/bad)
formsim_fuzz_target(config_fuzz SOURCES config_fuzz.cpp DEPS formsim_process formsim_cli
                    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/config)

# The wire target's seeds are samples of every type, serialized at build time.
add_executable(formsim_make_wire_corpus make_wire_corpus.cpp)
target_include_directories(formsim_make_wire_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(formsim_make_wire_corpus PRIVATE formsim_messaging formsim_messaging_testing formsim_idl_fastdds)
formsim_warnings(formsim_make_wire_corpus)
set(_wire_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/wire)
add_custom_command(OUTPUT ${_wire_seeds}/.stamp
                   COMMAND formsim_make_wire_corpus ${_wire_seeds}
                   COMMAND ${CMAKE_COMMAND} -E touch ${_wire_seeds}/.stamp
                   DEPENDS formsim_make_wire_corpus
                   COMMENT "Serializing the seed corpus of wire_fuzz")
add_custom_target(formsim_wire_seeds ALL DEPENDS ${_wire_seeds}/.stamp)
formsim_fuzz_target(wire_fuzz SOURCES wire_fuzz.cpp wire_cyclonedds.cpp
                    DEPS formsim_messaging formsim_messaging_testing formsim_idl_fastdds formsim_idl_cyclonedds
                    SEEDS ${_wire_seeds})
add_dependencies(wire_fuzz formsim_wire_seeds)
