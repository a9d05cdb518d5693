# Analysis benchmark: wall time of a Monte-Carlo set with --jobs 1 and --jobs 2 in one invocation,
# their ratio, and that the per-seed hashes agree. `cmake --build <dir> --target bench-monte-carlo`.
if(NOT TARGET formsim)
  return()
endif()
add_custom_target(bench-monte-carlo
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analysis/bench-monte-carlo.sh --build-dir ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS formsim
  USES_TERMINAL
  COMMENT "Parallel Monte Carlo: wall time jobs 1 / jobs 2, per-seed hashes")
# Streaming summary: peak memory of a run and of its summary at 10⁵ and 10⁶ ticks.
# `cmake --build <dir> --target bench-summary-memory`.
add_custom_target(bench-summary-memory
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analysis/bench-summary-memory.sh --build-dir ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS formsim
  USES_TERMINAL
  COMMENT "Streaming summary: peak RSS at 10^5 and 10^6 ticks")
