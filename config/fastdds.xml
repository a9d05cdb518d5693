<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>formsim_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>40</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>formsim_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="formsim_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>formsim_shm</transport_id>
          <transport_id>formsim_udp</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <!-- loss repair: the lockstep writers' heartbeat period (docs/LOCKSTEP.md "Lost packets") -->
    <data_writer profile_name="formsim_lockstep">
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
