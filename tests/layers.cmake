# Layer rule, checked on the built binaries: no unit test executable of a model library (any
# executable target named *_test under environment/, vehicle/, coordinator/ or sim/) may load a DDS library.
# The configure-time check (formsim_check_layers) looks at CMake's link graph; this one looks at what
# the dynamic linker actually resolves (ldd), so a dependency smuggled in some other way shows up too.
# The list is rebuilt at every configure, so tests added later are checked without editing this file.

function(_formsim_collect_model_tests dir out)
  set(found "")
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "_test$")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    _formsim_collect_model_tests(${sub} sub_found)
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

set(_layer_tests "")
foreach(layer environment vehicle coordinator sim)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    _formsim_collect_model_tests(${PROJECT_SOURCE_DIR}/${layer} _found)
    list(APPEND _layer_tests ${_found})
  endif()
endforeach()

set(_layer_list_content "")
foreach(t IN LISTS _layer_tests)
  string(APPEND _layer_list_content "${t} $<TARGET_FILE:${t}>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers/model_tests.txt CONTENT "${_layer_list_content}")
list(LENGTH _layer_tests _n)
message(STATUS "formsim: ldd layer test covers ${_n} model unit test executables")

add_test(NAME layers_model_tests_load_no_dds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_no_dds.sh ${CMAKE_CURRENT_BINARY_DIR}/layers/model_tests.txt)
set_tests_properties(layers_model_tests_load_no_dds PROPERTIES LABELS "layers" TIMEOUT 60)

# Include direction (tests/layers/check_includes.py): no file includes a header of a layer above its
# own, even header-only, and no model layer includes a DDS, CLI11 or (below sim/) TOML/JSON header.
# The self-test plants violations in a scratch tree and expects each to be reported.
add_test(NAME layers_include_direction
         COMMAND ${FORMSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME layers_include_direction_self_test
         COMMAND ${FORMSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py --self-test)
set_tests_properties(layers_include_direction layers_include_direction_self_test PROPERTIES LABELS "layers" TIMEOUT 60)
