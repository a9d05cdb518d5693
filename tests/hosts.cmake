# Hosts tests (issue 9): every process of a formation on its own network namespace with its own
# address on a bridge (tests/hosts/hosts.sh: real UDP between "hosts", configured peers, nftables
# input-hook loss, cut-off). They need root (ip netns, nft): registered only where a probe
# namespace with an nftables table can be made, as on the development machines and in CI's
# privileged job. Each test makes namespaces of its own (fsh<pid>-*), so they may run in parallel.
if(NOT TARGET formsim-vehicle OR NOT TARGET formsim-coordinator)
  return()
endif()
execute_process(COMMAND sh -c "ip netns add formsim-probe-$$ && ip netns exec formsim-probe-$$ nft add table inet formsim_probe; r=$?; ip netns del formsim-probe-$$ 2>/dev/null; exit $r"
                RESULT_VARIABLE _hosts_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _hosts_rc EQUAL 0)
  message(STATUS "formsim: ip netns / nft not permitted here; the hosts tests are not registered")
  return()
endif()

set(_hosts_driver ${CMAKE_CURRENT_SOURCE_DIR}/hosts/hosts_test.sh)
function(formsim_hosts_test name timeout)
  add_test(NAME ${name} COMMAND bash ${_hosts_driver} --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "multiprocess;hosts" TIMEOUT ${timeout})
endfunction()

# Loss on every host's input: the in-process hash, no loss decision (the lockstep repairs, docs/LOCKSTEP.md).
formsim_hosts_test(hosts_loss_10_cyclonedds 300 --case loss --dds cyclonedds --loss 10)
formsim_hosts_test(hosts_loss_30_mixed 300 --case loss --dds mixed --loss 30)
formsim_hosts_test(hosts_loss_10_fastdds_udp 300 --case loss --dds fastdds --loss 10)
# A host cut off for less than the loss timeout and reconnected: the in-process hash. Longer: one
# loss decision stamped with a tick, the others finish.
formsim_hosts_test(hosts_cut_short_mixed 300 --case cut-short --dds mixed)
formsim_hosts_test(hosts_cut_long_cyclonedds 300 --case cut-long --dds cyclonedds)
