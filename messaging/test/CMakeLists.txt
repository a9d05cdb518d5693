# Unit tests of the messaging layer (`ctest -L messaging` runs them with the multi-process ones).
# Cases run in parallel as separate processes: each uses its own DDS partition on the unit-test domain
# (test_support.hpp).
set(_vendor_deps formsim::messaging formsim_messaging_testing formsim_idl_fastdds formsim_idl_cyclonedds)
formsim_unit_test(messaging_validation_test SOURCES validation_test.cpp
                  DEPS formsim::messaging formsim_messaging_testing LABELS messaging)
formsim_unit_test(messaging_convert_test SOURCES convert_test.cpp DEPS ${_vendor_deps} LABELS messaging)
formsim_unit_test(messaging_qos_test SOURCES qos_test.cpp DEPS ${_vendor_deps} LABELS messaging)
formsim_unit_test(messaging_endpoint_test SOURCES endpoint_test.cpp
                  DEPS formsim::messaging formsim_messaging_testing LABELS messaging)
formsim_unit_test(messaging_security_test SOURCES security_test.cpp DEPS formsim_security LABELS "messaging;security")
