# What every formsim command line shares: bounded --config reading, decimal integer options, one-line
# error text (cli.hpp).
add_library(formsim_cli STATIC cli.cpp)
target_include_directories(formsim_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(formsim_cli PUBLIC CLI11::CLI11 PRIVATE formsim::sim)
formsim_warnings(formsim_cli)
