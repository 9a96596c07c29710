<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Opt-in: Cyclone DDS on the machine's network interface with multicast
  discovery, for a graph spread over machines. Use it with
    CYCLONEDDS_URI=file:///usr/local/share/omnirotor/dds/cyclonedds-network.xml
  (the variable wins over the host-only default).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" priority="default" multicast="default"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
