# Tests that span processes. Each area keeps its own fragment.
include(${CMAKE_CURRENT_SOURCE_DIR}/messaging.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/environment.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenarios.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/analysis.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/formation.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/docker.cmake)
