# What a user gets from `cmake --install` (label: install): the tree is installed into a scratch
# prefix (fixture), a ten-line downstream CMake project finds it with find_package(formsim), links
# formsim::vehicle_models and runs a closed loop, and the installed `formsim run` works from another
# directory, finding its processes, DDS configuration and plot script relative to itself.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/install/prefix)
add_test(NAME install_tree COMMAND ${CMAKE_COMMAND} -E env DESTDIR= ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
set_tests_properties(install_tree PROPERTIES LABELS install FIXTURES_SETUP formsim_installed TIMEOUT 120)

set(_downstream ${CMAKE_CURRENT_BINARY_DIR}/install/downstream)
add_test(NAME install_downstream_find_package
         COMMAND bash -c "rm -rf '${_downstream}' && '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/downstream' -B '${_downstream}' -DCMAKE_PREFIX_PATH='${_prefix}' -DCMAKE_BUILD_TYPE=Release >'${_downstream}.log' 2>&1 && '${CMAKE_COMMAND}' --build '${_downstream}' >>'${_downstream}.log' 2>&1 || { cat '${_downstream}.log'; exit 1; }; '${_downstream}/closed_loop'")
set_tests_properties(install_downstream_find_package PROPERTIES LABELS install FIXTURES_REQUIRED formsim_installed TIMEOUT 300)

add_test(NAME install_formsim_run_from_anywhere
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run_installed.sh ${_prefix} ${CMAKE_CURRENT_BINARY_DIR}/install/run)
set_tests_properties(install_formsim_run_from_anywhere PROPERTIES LABELS "install;multiprocess" FIXTURES_REQUIRED formsim_installed
                     TIMEOUT 300)
