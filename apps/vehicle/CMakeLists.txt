# formsim-vehicle: one spacecraft as its own process (main.cpp; conversions in convert.cpp).
# Built next to the `formsim` executable, whose launcher starts it from there (apps/formsim/launcher.cpp).
add_executable(formsim-vehicle main.cpp convert.cpp)
target_include_directories(formsim-vehicle PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim-vehicle PRIVATE formsim_process)
set_target_properties(formsim-vehicle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps/formsim)
formsim_warnings(formsim-vehicle)
install(TARGETS formsim-vehicle RUNTIME DESTINATION bin)
add_dependencies(formsim formsim-vehicle)  # `formsim run` starts it
