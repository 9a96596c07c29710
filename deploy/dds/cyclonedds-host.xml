<?xml version="1.0" encoding="UTF-8" ?>
<!--
  omnirotor default for Cyclone DDS 0.10: traffic stays on this host.
  Loopback has no multicast, so Cyclone turns unicast and probes the
  participant indices of its peers; past MaxAutoParticipantIndex (9 by
  default) a new participant fails with "Failed to find a free participant
  index". 119 is the most one domain's port range holds, enough for the graph,
  the tools and the tests.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
