# Messaging benchmark: two-process round trip of the messaging layer (all four vendor pairings) next to
# Cyclone's own ddsperf ping/pong. `scripts/bench-messaging` runs it and prints the table.
if(NOT TARGET formsim_messaging)
  return()
endif()
# pingpong.cpp measures through the layer; raw.cpp the same exchange on the vendor APIs directly.
add_executable(formsim-bench-messaging ${CMAKE_CURRENT_SOURCE_DIR}/messaging/pingpong.cpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/messaging/raw.cpp)
target_include_directories(formsim-bench-messaging PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim-bench-messaging PRIVATE formsim::messaging formsim_messaging_testing CLI11::CLI11
                                                      formsim_idl_fastdds formsim_idl_cyclonedds)
formsim_warnings(formsim-bench-messaging)

# `cmake --build <dir> --target bench-messaging` builds and runs it.
add_custom_target(bench-messaging
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/bench-messaging --build-dir ${PROJECT_BINARY_DIR}
  DEPENDS formsim-bench-messaging
  USES_TERMINAL
  COMMENT "Messaging round-trip benchmark (four pairings + ddsperf)")

# Exclusive OWNERSHIP + liveliness takeover across vendors (docs/LOCKSTEP.md "Faults");
# bench/messaging/ownership.sh runs the vendor matrix and prints the table.
add_executable(formsim-bench-ownership ${CMAKE_CURRENT_SOURCE_DIR}/messaging/ownership.cpp)
target_include_directories(formsim-bench-ownership PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim-bench-ownership PRIVATE formsim::messaging formsim_messaging_testing CLI11::CLI11
                                                      formsim_idl_fastdds formsim_idl_cyclonedds)
formsim_warnings(formsim-bench-ownership)
