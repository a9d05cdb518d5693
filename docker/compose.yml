# A three-vehicle formation with one container per process on a private bridge network, mixing
# the two DDS vendors: coordinator and vehicle 2 on Cyclone DDS, vehicles 1 and 3 on Fast DDS.
# DDS runs over UDP with multicast discovery (config/docker/); shared memory does not cross
# containers. docker/run-formation.sh builds the images, runs this file and checks the result.
#   FORMSIM_SCENARIO  scenario name in scenarios/ (three vehicles, with a [coordinator])
#   FORMSIM_OUT       host folder for telemetry/, stats/, journal/ (mounted at /out; default
#                     out/docker/compose of the repository: relative paths here are taken from this file's folder)
# Restarts (docs/LOCKSTEP.md "Faults"): a vehicle container that dies (docker kill, a crash) is
# restarted by Docker (restart: on-failure) and resumes from its journal on the /out volume
# (--resume); the coordinator holds the lockstep for it (--restart-grace).
version: "3.7"

x-formsim: &formsim
  image: formsim:latest
  networks: [formation]
  volumes:
    - ${FORMSIM_OUT:-../out/docker/compose}:/out

services:
  coordinator:
    <<: *formsim
    command: >-
      formsim-coordinator --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds cyclonedds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120
      --restart-grace 20
  vehicle-1:
    <<: *formsim
    restart: on-failure:5
    command: >-
      formsim-vehicle --id 1 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds fastdds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --resume
  vehicle-2:
    <<: *formsim
    restart: on-failure:5
    command: >-
      formsim-vehicle --id 2 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds cyclonedds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --resume
  vehicle-3:
    <<: *formsim
    restart: on-failure:5
    command: >-
      formsim-vehicle --id 3 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds fastdds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --resume

networks:
  formation: {}
