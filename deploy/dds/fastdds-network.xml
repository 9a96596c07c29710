<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Opt-in: Fast DDS on every interface with multicast discovery, for a graph
  spread over machines. Use it with
    FASTRTPS_DEFAULT_PROFILES_FILE=/usr/local/share/omnirotor/dds/fastdds-network.xml
  (the variable wins over the host-only default). Shared memory stays off, so
  every process, local or remote, speaks plain RTPS/UDP as Cyclone does.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>omni_udp</transport_id>
        <type>UDPv4</type>
        <!-- As in fastdds-host.xml; raise net.core.rmem_max for them to take effect. -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="omni_network" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>omni_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
