# formsim: the user-facing umbrella executable. main.cpp is a list of subcommand registrations; each
# subcommand lives in its own file (env_command.cpp: `formsim env …`, run_command.cpp: `formsim run …`).
add_executable(formsim
  main.cpp
  env_command.cpp
  run_command.cpp
  summarize_command.cpp
  pki_command.cpp
  monte_carlo_run.cpp
  progress.cpp
  launcher.cpp
  faults.cpp)
target_include_directories(formsim PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(formsim PRIVATE formsim::environment formsim::sim formsim_security formsim_cli CLI11::CLI11 nlohmann_json::nlohmann_json)
formsim_warnings(formsim)
# `formsim run` plots with scripts/plot_run.py: the build puts it next to the executable, with the
# interpreter CMake found (Debian's python3, which has matplotlib) in plot_run.python; the program
# finds both through /proc/self/exe (--python / --plot-script override them).
# configure_file re-copies whenever the script changes (it is a configure dependency).
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_run.py ${CMAKE_CURRENT_BINARY_DIR}/plot_run.py COPYONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/plot_run.python CONTENT "${FORMSIM_PYTHON}\n")
install(TARGETS formsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # plot_run.py: the top-level install rules
