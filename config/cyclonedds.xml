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
    <!-- A lost lockstep sample is repaired within ~0.3 ms instead of ~100 ms (docs/LOCKSTEP.md
         "Lost packets"): a writer with unacknowledged data heartbeats every 0.2 ms (default 100 ms,
         at least 20 ms), and a reader NACKs what a heartbeat shows missing at once (default 100 ms). -->
    <Internal>
      <HeartbeatInterval min="200 us" minsched="200 us" max="100 ms">200 us</HeartbeatInterval>
      <NackDelay>0 ms</NackDelay>
    </Internal>
    <!-- /loss repair -->
  </Domain>
</CycloneDDS>
