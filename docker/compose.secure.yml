# DDS Security variant of compose.yml (docs/SECURITY.md): use as `-f compose.yml -f compose.secure.yml`
# (docker/run-formation.sh --secure). Each container mounts only its own identity, read-only:
#   FORMSIM_PKI_HOSTS/<identity>/ = ca.cert.pem, governance.p7s, <identity>/{cert.pem,key.pem,permissions.p7s}
# (run-formation.sh makes these from `formsim pki init`; the CA's key stays on the host).
# Vendor placement: a Cyclone 0.10.2 <-> Fast DDS 2.9.1 pair authenticates only when the Cyclone side
# starts the handshake (smaller GUID, which follows from the identity's subject), so vehicles 2 and
# 3 run Cyclone DDS and the coordinator and vehicle 1 Fast DDS (what `formsim run --dds mixed
# --security` chooses, too).
version: "3.7"

services:
  coordinator:
    volumes:
      - ${FORMSIM_PKI_HOSTS}/coordinator:/pki:ro
    command: >-
      formsim-coordinator --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds fastdds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --security /pki
  vehicle-1:
    volumes:
      - ${FORMSIM_PKI_HOSTS}/vehicle-1:/pki:ro
    command: >-
      formsim-vehicle --id 1 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds fastdds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --security /pki
  vehicle-2:
    volumes:
      - ${FORMSIM_PKI_HOSTS}/vehicle-2:/pki:ro
    command: >-
      formsim-vehicle --id 2 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds cyclonedds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --security /pki
  vehicle-3:
    volumes:
      - ${FORMSIM_PKI_HOSTS}/vehicle-3:/pki:ro
    command: >-
      formsim-vehicle --id 3 --scenario /usr/local/share/formsim/scenarios/${FORMSIM_SCENARIO:-formation-converse}.toml
      --dds cyclonedds --dds-config /usr/local/share/formsim/config/docker --out /out --startup-timeout 120 --security /pki
