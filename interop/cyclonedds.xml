<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS settings for joining an ActFormer-DDS run that uses the UDP
     transport (ACTFORMER_TRANSPORT=udp). The project's participants discover
     each other by unicast to their peers (ACTFORMER_PEERS, default
     127.0.0.1) and accept samples up to several MB: list the same peers here
     and allow large messages. Use with CYCLONEDDS_URI=file://<this file>. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
