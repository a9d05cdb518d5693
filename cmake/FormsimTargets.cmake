# Helpers that every folder uses to declare its targets.
#
#   formsim_warnings(<target>)             warnings on (and -Werror when FORMSIM_WERROR) for project code
#   formsim_model_library(<name> LAYER <environment|vehicle|coordinator|sim> SOURCES ... DEPS ...)
#                                          a pure model library: no DDS may appear in its link closure;
#                                          installed (with its folder's headers) and exported as formsim::<name>
#   formsim_unit_test(<name> SOURCES ... DEPS ...)   a GoogleTest executable registered with ctest
#   formsim_check_layers()                 fails configuration if a model library reaches a DDS library

set(FORMSIM_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wcast-align -Wformat=2 -Wimplicit-fallthrough -Wmissing-declarations)

# Determinism: no fused multiply-add contraction and no fast-math anywhere in project code,
# so results are bit-identical across runs, processes and machines (docs/ARCHITECTURE.md).
set(FORMSIM_FP_FLAGS -ffp-contract=off -fno-fast-math)

function(formsim_warnings target)
  target_compile_options(${target} PRIVATE ${FORMSIM_WARNING_FLAGS} ${FORMSIM_FP_FLAGS})
  if(FORMSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

set_property(GLOBAL PROPERTY FORMSIM_MODEL_LIBRARIES "")

function(formsim_model_library name)
  cmake_parse_arguments(ARG "" "LAYER" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(formsim::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/formsim>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  formsim_warnings(${name})
  # Installed as lib/lib<name>.a and include/formsim/<layer>/*.hpp; `find_package(formsim)` gives
  # formsim::<name> (cmake/formsimConfig.cmake.in).
  install(TARGETS ${name} EXPORT formsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/formsim/${ARG_LAYER}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "test" EXCLUDE PATTERN "cmake" EXCLUDE PATTERN "data" EXCLUDE)
  set_property(TARGET ${name} PROPERTY FORMSIM_LAYER ${ARG_LAYER})
  set_property(GLOBAL APPEND PROPERTY FORMSIM_MODEL_LIBRARIES ${name})
endfunction()

function(formsim_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT FORMSIM_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  formsim_warnings(${name})
  # gtest_discover_tests cannot pass a list-valued property, so the labels are joined into one
  # ("unit:environment"); `ctest -L unit` and `ctest -L environment` both match it (-L is a regex).
  set(labels unit)
  foreach(l ${ARG_LABELS})
    string(APPEND labels ":${l}")
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

# Walk the link closure of a target (names only) into OUT.
function(_formsim_link_closure target out)
  set(seen "")
  set(stack ${target})
  while(stack)
    list(POP_BACK stack t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(TARGET ${t})
      get_target_property(aliased ${t} ALIASED_TARGET)
      if(aliased)
        list(APPEND stack ${aliased})
        continue()
      endif()
      get_target_property(type ${t} TYPE)
      set(props INTERFACE_LINK_LIBRARIES)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        list(APPEND props LINK_LIBRARIES)
      endif()
      foreach(p ${props})
        get_target_property(libs ${t} ${p})
        if(libs)
          foreach(l ${libs})
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
            list(APPEND stack ${l})
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Layer rule of docs/ARCHITECTURE.md: model libraries never link a DDS library or the messaging layer.
function(formsim_check_layers)
  get_property(models GLOBAL PROPERTY FORMSIM_MODEL_LIBRARIES)
  foreach(m ${models})
    _formsim_link_closure(${m} closure)
    foreach(dep ${closure})
      if(dep MATCHES "fastrtps|fastcdr|CycloneDDS|ddsc|formsim_messaging|formsim_idl")
        message(FATAL_ERROR "Layer violation: model library '${m}' links '${dep}'. "
                            "Model libraries (environment/, vehicle/, coordinator/) must not depend on DDS.")
      endif()
    endforeach()
  endforeach()
  list(LENGTH models n)
  message(STATUS "formsim: layer check passed for ${n} model libraries")
endfunction()
