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
  <!--
    Writers announce their state (heartbeat) every 5 ms instead of Fast DDS's default 3 s, so a
    reliable publisher that waits for acknowledgements (bag_play max-speed flow control,
    wait_for_all_acked) learns within milliseconds that its readers have everything.
  -->
  <data_writer profile_name="ts_writer" is_default_profile="true">
    <qos>
      <publishMode>
        <kind>SYNCHRONOUS</kind>
      </publishMode>
    </qos>
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>5000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
