# A formation with one container per process, mixed DDS vendors over a bridge network, must give
# the same telemetry as the in-process run (docker/run-formation.sh). Registered when a Docker
# engine answers at configure time (this machine kind has one); -DFORMSIM_DOCKER_TESTS=OFF drops it.
option(FORMSIM_DOCKER_TESTS "Register the docker formation test when a Docker engine is available" ON)
if(FORMSIM_DOCKER_TESTS)
  find_program(FORMSIM_DOCKER docker)
  find_program(FORMSIM_DOCKER_COMPOSE docker-compose)  # or the `docker compose` plugin (run-formation.sh takes either)
  if(FORMSIM_DOCKER AND NOT FORMSIM_DOCKER_COMPOSE)
    execute_process(COMMAND ${FORMSIM_DOCKER} compose version RESULT_VARIABLE compose_rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 20)
    if(compose_rc EQUAL 0)
      set(FORMSIM_DOCKER_COMPOSE "${FORMSIM_DOCKER} compose")
    endif()
  endif()
  find_program(FORMSIM_DEBOOTSTRAP debootstrap PATHS /usr/sbin /sbin)
  set(docker_ok FALSE)
  if(FORMSIM_DOCKER AND FORMSIM_DOCKER_COMPOSE AND FORMSIM_DEBOOTSTRAP)
    execute_process(COMMAND ${FORMSIM_DOCKER} info RESULT_VARIABLE docker_rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 20)
    if(docker_rc EQUAL 0)
      set(docker_ok TRUE)
    endif()
  endif()
  if(docker_ok)
    add_test(NAME docker_formation_mixed_vendors_matches_inprocess
             COMMAND ${PROJECT_SOURCE_DIR}/docker/run-formation.sh formation-converse ${PROJECT_BINARY_DIR}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_property(TEST docker_formation_mixed_vendors_matches_inprocess PROPERTY
      ENVIRONMENT "FORMSIM_DOCKER_OUT=${PROJECT_BINARY_DIR}/tests/docker-out")
    set_tests_properties(docker_formation_mixed_vendors_matches_inprocess PROPERTIES
      LABELS "docker;multiprocess" TIMEOUT 1200 RESOURCE_LOCK docker
      # Alone: while it imports images and starts containers, formation runs beside it on the host
      # have seen their DDS traffic stall for 0.5-2 s (false losses in two real-time tests).
      RUN_SERIAL TRUE)
    # docker kill of a vehicle container mid-run: Docker restarts it (restart: on-failure), it resumes
    # from its journal on the /out volume; same hash as in one process (docs/LOCKSTEP.md "Faults").
    add_test(NAME docker_formation_vehicle_killed_restarts_same_hash
             COMMAND ${PROJECT_SOURCE_DIR}/docker/run-formation.sh formation-converse ${PROJECT_BINARY_DIR}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_property(TEST docker_formation_vehicle_killed_restarts_same_hash PROPERTY
      ENVIRONMENT "FORMSIM_DOCKER_OUT=${PROJECT_BINARY_DIR}/tests/docker-kill-out;FORMSIM_DOCKER_KILL=vehicle-2")
    set_tests_properties(docker_formation_vehicle_killed_restarts_same_hash PROPERTIES
      LABELS "docker;multiprocess" TIMEOUT 1200 RESOURCE_LOCK docker RUN_SERIAL TRUE)
    # The same with DDS Security: each container mounts only its own identity (docker/compose.secure.yml).
    add_test(NAME docker_formation_secure_matches_inprocess
             COMMAND ${PROJECT_SOURCE_DIR}/docker/run-formation.sh --secure formation-converse ${PROJECT_BINARY_DIR}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_property(TEST docker_formation_secure_matches_inprocess PROPERTY
      ENVIRONMENT "FORMSIM_DOCKER_OUT=${PROJECT_BINARY_DIR}/tests/docker-secure-out")
    set_tests_properties(docker_formation_secure_matches_inprocess PROPERTIES
      LABELS "docker;multiprocess;security" TIMEOUT 1200 RESOURCE_LOCK docker RUN_SERIAL TRUE)
    # The .deb (cpack -G DEB) installs on a clean Debian 12 container and runs the formation there.
    add_test(NAME docker_deb_installs_and_runs_on_clean_debian
             COMMAND bash -c "cd '${PROJECT_BINARY_DIR}' && '${CMAKE_CPACK_COMMAND}' -G DEB >cpack.log 2>&1 || { cat cpack.log; exit 1; }; '${PROJECT_SOURCE_DIR}/docker/test-deb.sh' '${PROJECT_BINARY_DIR}'"
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(docker_deb_installs_and_runs_on_clean_debian PROPERTIES
      LABELS "docker;install" TIMEOUT 1200 RESOURCE_LOCK docker RUN_SERIAL TRUE)
  else()
    message(STATUS "formsim: no Docker engine answering: the docker tests are not registered")
  endif()
endif()
