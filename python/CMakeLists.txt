# The Python module `formsim` (pybind11 from Debian's pybind11-dev / python3-pybind11, for Debian's
# interpreter FORMSIM_PYTHON): a C++ extension formsim/_formsim (the same sim:: code as `formsim
# run`, so the same bits) and the Python package around it (formsim/__init__.py: run, load, env).
# The build tree is importable: PYTHONPATH=<build>/python python3 -c "import formsim".
set(PYTHON_EXECUTABLE ${FORMSIM_PYTHON})
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "formsim Python module: pybind11 not found (scripts/setup installs pybind11-dev); not built")
  return()
endif()
# formsim.env: `formsim env`'s own code (apps/formsim/env_command.cpp) compiled in, run in process.
pybind11_add_module(_formsim MODULE formsim_module.cpp ${PROJECT_SOURCE_DIR}/apps/formsim/env_command.cpp)
target_include_directories(_formsim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_formsim PRIVATE formsim::sim formsim::environment nlohmann_json::nlohmann_json CLI11::CLI11)
set_target_properties(_formsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/formsim)
configure_file(formsim/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/formsim/__init__.py COPYONLY)
configure_file(formsim/env.py ${CMAKE_CURRENT_BINARY_DIR}/formsim/env.py COPYONLY)
# Installed beside Debian's own modules' path for /usr/local: <prefix>/lib/python3/dist-packages.
install(TARGETS _formsim LIBRARY DESTINATION lib/python3/dist-packages/formsim)
install(FILES formsim/__init__.py formsim/env.py DESTINATION lib/python3/dist-packages/formsim)

if(FORMSIM_BUILD_TESTS)
  add_test(NAME python_module COMMAND ${FORMSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_formsim.py
                                      $<TARGET_FILE:formsim> ${PROJECT_SOURCE_DIR}/scenarios)
  add_test(NAME python_example_sweep COMMAND ${FORMSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/sweep_process_noise.py
                                             --seeds 4 --out ${CMAKE_CURRENT_BINARY_DIR}/example-sweep)
  set_tests_properties(python_module python_example_sweep PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FORMSIM_SCENARIO_DIR=${PROJECT_SOURCE_DIR}/scenarios;MPLBACKEND=Agg"
    LABELS python TIMEOUT 300)
endif()
