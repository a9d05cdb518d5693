# What formsim-vehicle and formsim-coordinator share around their loops (process_cli.hpp).
add_library(formsim_process STATIC process_cli.cpp)
target_include_directories(formsim_process PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim_process PUBLIC formsim::sim formsim::messaging formsim_cli CLI11::CLI11 nlohmann_json::nlohmann_json)
formsim_warnings(formsim_process)
