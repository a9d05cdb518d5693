# DDS Security files (security.hpp, pki.hpp): OpenSSL only, no DDS, so `formsim pki init` and the
# launcher's early checks can use it without joining a domain.
add_library(formsim_security STATIC security.cpp pki.cpp)
target_include_directories(formsim_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(formsim_security PRIVATE OpenSSL::Crypto)
formsim_warnings(formsim_security)

# Layer 4b: the vendor-neutral messaging layer (formsim::messaging) with its two back ends, both linked
# into every executable and chosen at run time (Participant::create(Vendor, ...)).
# Public headers: types.hpp, topics.hpp, validation.hpp, participant.hpp, presence.hpp, lockstep.hpp,
# config.hpp, log.hpp.
# No vendor header is reachable from them; fastdds/ and cyclonedds/ are internal.
add_library(formsim_messaging STATIC
  types.cpp
  topics.cpp
  validation.cpp
  participant.cpp
  config.cpp
  log.cpp
  presence.cpp
  lockstep.cpp
  fastdds/convert.cpp
  fastdds/qos.cpp
  fastdds/participant.cpp
  cyclonedds/convert.cpp
  cyclonedds/qos.cpp
  cyclonedds/participant.cpp)
add_library(formsim::messaging ALIAS formsim_messaging)
target_include_directories(formsim_messaging PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(formsim_messaging PUBLIC formsim_security PRIVATE formsim_idl_fastdds formsim_idl_cyclonedds)
# Cyclone's DDS Security plugins: Debian installs them outside the loader's path, so the back end
# loads them by their full path (messaging/cyclonedds/security.cpp).
find_path(FORMSIM_CYCLONE_SECURITY_DIR NAMES libdds_security_auth.so
          PATH_SUFFIXES libddsc0debian lib/x86_64-linux-gnu/libddsc0debian lib)
if(FORMSIM_CYCLONE_SECURITY_DIR)
  target_compile_definitions(formsim_messaging PRIVATE FORMSIM_CYCLONE_SECURITY_DIR="${FORMSIM_CYCLONE_SECURITY_DIR}")
endif()
formsim_warnings(formsim_messaging)

# The DDS configuration files (config/) are copied into the build tree at configure time (and again
# whenever they change): Participant finds <build>/config by searching upwards from the executable
# (messaging/config.hpp).
set(FORMSIM_DDS_CONFIG_FILES
  ${PROJECT_SOURCE_DIR}/config/fastdds.xml
  ${PROJECT_SOURCE_DIR}/config/cyclonedds.xml)
foreach(f IN LISTS FORMSIM_DDS_CONFIG_FILES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/config/${name} COPYONLY)
endforeach()
install(FILES ${FORMSIM_DDS_CONFIG_FILES} DESTINATION share/formsim/config)

# Deterministic samples and bit-exact comparison for the probe, tests and benchmarks (no DDS).
add_library(formsim_messaging_testing STATIC testing/samples.cpp)
target_link_libraries(formsim_messaging_testing PUBLIC formsim_messaging)
formsim_warnings(formsim_messaging_testing)

if(FORMSIM_BUILD_TESTS)
  add_subdirectory(test)
endif()
