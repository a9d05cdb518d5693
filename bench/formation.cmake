# Formation benchmark: lockstep ticks per second over DDS (3 vehicles under every vendor setting, 3,
# 6 and 12 vehicles) next to ddsperf's round trip measured in the same run, peak RSS per process.
# `cmake --build <dir> --target bench-formation` builds what it needs and runs it.
if(NOT TARGET formsim-vehicle OR NOT TARGET formsim-coordinator)
  return()
endif()
add_custom_target(bench-formation
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formation/bench-formation.sh --build-dir ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS formsim formsim-vehicle formsim-coordinator
  USES_TERMINAL
  COMMENT "Formation lockstep benchmark (ticks/s per vendor setting and N, ddsperf RTT, peak RSS)")
if(TARGET formsim-bench-messaging)
  add_dependencies(bench-formation formsim-bench-messaging)
endif()

# DDS Security overhead: ticks/s secure vs plain per vendor setting (bench/formation/bench-security.sh).
add_custom_target(bench-security
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formation/bench-security.sh --build-dir ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDS formsim formsim-vehicle formsim-coordinator
  USES_TERMINAL
  COMMENT "DDS Security overhead (ticks/s secure / plain per vendor setting)")
