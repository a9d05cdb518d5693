# DDS Security with real processes (docs/SECURITY.md). Driver: security/secure.sh, one case per test.
# Domains 100-106 are these tests' own (formation tests own 60-99, the launcher 10-59).
if(NOT TARGET formsim-vehicle OR NOT TARGET formsim-coordinator OR NOT TARGET formsim-probe)
  return()
endif()
set(_sec_domain 100)
foreach(case hashes watch attacks badfiles pairing standby)
  add_test(NAME security_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/secure.sh --case ${case} --build ${PROJECT_BINARY_DIR}
                   --source ${PROJECT_SOURCE_DIR} --domain ${_sec_domain})
  set_tests_properties(security_${case} PROPERTIES LABELS "multiprocess;security" TIMEOUT 300)
  math(EXPR _sec_domain "${_sec_domain} + 1")
endforeach()
# From another network namespace: needs unprivileged user namespaces and veth pairs in them
# (registered only where they work, as on the development machines; cf. tests/messaging.cmake).
execute_process(COMMAND unshare -rn ip link add fsa type veth peer name fsb RESULT_VARIABLE _sec_veth_rc
                OUTPUT_QUIET ERROR_QUIET)
if(_sec_veth_rc EQUAL 0)
  add_test(NAME security_attacks_netns
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/secure.sh --case attacks_netns --build ${PROJECT_BINARY_DIR}
                   --source ${PROJECT_SOURCE_DIR} --domain ${_sec_domain})
  # Alone: with another formation and its attackers beside it on 2 cores, vehicle-2's attacker from
  # the other namespace has stalled this formation (a reader that a compromised key may run slowing
  # the reliable writers; docs/SECURITY.md, threat model). Alone it passed every time.
  set_tests_properties(security_attacks_netns PROPERTIES LABELS "multiprocess;security" TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(STATUS "formsim: no veth pairs in a user network namespace here; security_attacks_netns is not registered")
endif()
