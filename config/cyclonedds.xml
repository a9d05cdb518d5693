<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    <!-- loss repair -->
    <!-- A lost lockstep sample is repaired about 0.5 ms after it was sent instead of ~100 ms
         (docs/LOCKSTEP.md "Lost packets"): a writer with unacknowledged data heartbeats every 0.5 ms
         (default 100 ms, at least 20 ms), and a reader NACKs what a heartbeat shows missing at once
         (default 100 ms). -->
    <Internal>
      <HeartbeatInterval min="500 us" minsched="500 us" max="100 ms">500 us</HeartbeatInterval>
      <NackDelay>0 ms</NackDelay>
    </Internal>
    <!-- /loss repair -->
  </Domain>
</CycloneDDS>
