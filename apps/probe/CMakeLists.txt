# formsim-probe: publish/watch the formation topics (see main.cpp and `formsim-probe --help`).
add_executable(formsim-probe main.cpp json.cpp inject.cpp attack.cpp)
target_include_directories(formsim-probe PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim-probe PRIVATE formsim::messaging formsim_messaging_testing formsim_cli CLI11::CLI11
                                            nlohmann_json::nlohmann_json)
formsim_warnings(formsim-probe)
install(TARGETS formsim-probe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
