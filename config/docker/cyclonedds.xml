<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS inside a container (docker/): discovery by multicast on the container's own
     interface, which the compose bridge network carries between containers. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface autodetermine="true"/></Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <!-- loss repair between hosts (docs/LOCKSTEP.md "Lost packets"): a writer with unacknowledged
         data heartbeats every 0.2 ms (default 100 ms), a reader NACKs what is missing at once
         (default 100 ms) -->
    <Internal>
      <HeartbeatInterval min="200 us" minsched="200 us" max="100 ms">200 us</HeartbeatInterval>
      <NackDelay>0 ms</NackDelay>
    </Internal>
  </Domain>
</CycloneDDS>
