<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profile used by every launch script and test of this workspace.
  The default shared-memory segment (512 KiB) is smaller than one 640x480 rgb8 image, which makes
  Fast DDS fall back to fragmented UDP and drop frames. This profile gives shared memory a 16 MiB
  segment and keeps a UDPv4 transport restricted to loopback for everything SHM cannot carry.
  Built-in transports are off so nothing leaves 127.0.0.1.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>ts_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <maxMessageSize>16777216</maxMessageSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>ts_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="ts_participant" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>ts_shm</transport_id>
        <transport_id>ts_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
