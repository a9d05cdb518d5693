# Analysis tests (label: scenario:analysis): Monte Carlo in parallel, --set, --sweep, --shard and
# `formsim merge`, progress lines, end to end through the built formsim.
if(TARGET formsim AND TARGET sim)
  add_executable(analysis_cli_test ${CMAKE_CURRENT_LIST_DIR}/scenarios/analysis_cli_test.cpp)
  target_link_libraries(analysis_cli_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(analysis_cli_test PRIVATE
    FORMSIM_EXECUTABLE="$<TARGET_FILE:formsim>"
    FORMSIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  add_dependencies(analysis_cli_test formsim)
  formsim_warnings(analysis_cli_test)
  gtest_discover_tests(analysis_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "scenario:analysis" TIMEOUT 300)
endif()
