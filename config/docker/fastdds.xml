<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS inside a container (docker/): one container per process on a bridge network.
     UDPv4 only: shared memory does not work between containers. Discovery by the default
     multicast locators on the container's interface (the bridge carries multicast). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>formsim_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="formsim_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>formsim_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
    <!-- loss repair: the lockstep writers' heartbeat period (docs/LOCKSTEP.md "Lost packets") -->
    <data_writer profile_name="formsim_lockstep">
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>200000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
