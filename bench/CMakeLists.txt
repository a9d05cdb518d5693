# Benchmarks: Google Benchmark executables and bench commands with a summary. Each area keeps its own fragment.
include(${CMAKE_CURRENT_SOURCE_DIR}/messaging.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/environment.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/vehicle.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/coordinator.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/formation.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/analysis.cmake OPTIONAL)
