# formsim-coordinator: the group coordinator and lockstep time master as its own process (main.cpp;
# conversions in convert.cpp). Built next to the `formsim` executable, whose launcher starts it.
add_executable(formsim-coordinator main.cpp convert.cpp standby.cpp)
target_include_directories(formsim-coordinator PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim-coordinator PRIVATE formsim_process)
set_target_properties(formsim-coordinator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps/formsim)
formsim_warnings(formsim-coordinator)
install(TARGETS formsim-coordinator RUNTIME DESTINATION bin)
add_dependencies(formsim formsim-coordinator)  # `formsim run` starts it
