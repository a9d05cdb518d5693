# Scenario tests (label: scenario): the scenarios/*.toml files of Santos, §VIII run in process and
# checked against the paper's figures (scenario_figures_test), and `formsim run` end to end
# (run_cli_test: files, hashes, Monte Carlo, malformed scenarios in tests/scenarios/bad/). The whole
# set runs in ~30 s of CPU.
if(TARGET sim)
  add_executable(scenario_figures_test ${CMAKE_CURRENT_LIST_DIR}/scenarios/scenario_figures_test.cpp)
  target_link_libraries(scenario_figures_test PRIVATE formsim::sim GTest::gtest_main)
  target_compile_definitions(scenario_figures_test PRIVATE FORMSIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  formsim_warnings(scenario_figures_test)
  gtest_discover_tests(scenario_figures_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "scenario" TIMEOUT 300)
endif()
if(TARGET formsim AND TARGET sim)
  add_executable(run_cli_test ${CMAKE_CURRENT_LIST_DIR}/scenarios/run_cli_test.cpp)
  target_link_libraries(run_cli_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(run_cli_test PRIVATE
    FORMSIM_EXECUTABLE="$<TARGET_FILE:formsim>"
    FORMSIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    FORMSIM_BAD_SCENARIO_DIR="${CMAKE_CURRENT_LIST_DIR}/scenarios/bad")
  add_dependencies(run_cli_test formsim)
  formsim_warnings(run_cli_test)
  gtest_discover_tests(run_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "scenario:cli" TIMEOUT 300)
endif()
