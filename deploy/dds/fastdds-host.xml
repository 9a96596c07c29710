<?xml version="1.0" encoding="UTF-8" ?>
<!--
  omnirotor default for Fast DDS 2.9: traffic stays on this host.
  Loopback has no multicast, so discovery is unicast to 127.0.0.1. Fast DDS
  then probes only maxInitialPeersRange participant ports per peer (4 by
  default); 120 covers every participant index a domain's port range allows,
  so the graph plus tools plus tests (64+ participants) all find each other.
  Shared memory is off, both the SHM transport (here) and data sharing (which
  Fast DDS turns on by itself per endpoint, and lib/bus turns off): the same
  wire as Cyclone's, nothing left in /dev/shm by a killed process, and no
  shared payload pool that a slow reader can exhaust.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>omni_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <!-- 4 MiB socket buffers, where net.core.rmem_max / wmem_max allow (the kernel caps a
             larger request silently). A 208 KiB default holds ~20 ms of a lockstep graph's
             datagrams; a recorder that fell behind that much overflowed it, its NACKs and
             the repairs then overflowed the writers' sockets too, and the whole graph
             crawled at one step per second (docs/PERFORMANCE.md, "socket buffers"). -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="omni_host">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>omni_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
