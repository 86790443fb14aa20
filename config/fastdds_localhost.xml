<?xml version="1.0" encoding="UTF-8"?>
<!--
  nao-coop's default Fast DDS profile: the suite is reachable from this machine only.
  For Fast DDS 2.14 (rmw_fastrtps_cpp of the PyPI wheels). setup.bash points
  FASTRTPS_DEFAULT_PROFILES_FILE here unless you set a profile of your own, and then sets
  ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT (unless set), so that rmw_fastrtps leaves these
  transports alone: with LOCALHOST it would add a UDPv4 transport of its own on every interface.

  - Transports: shared memory (local by nature) and UDPv4 on the loopback interface only; the
    built-in ones (UDPv4 on every interface) are off. No socket binds 0.0.0.0 or a LAN address.
  - Discovery: unicast to 127.0.0.1 (the well-known ports of the first 32 participants of the
    domain on this host), no multicast.

  To open the suite to the network on purpose, see docs/reliability.md, "Who may command the arms".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>nao_coop_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>nao_coop_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- how many participants per host the initial announcements reach (as rmw_fastrtps' LOCALHOST) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="nao_coop_localhost" is_default_profile="true">
      <rtps>
        <builtin>
          <!-- an explicit unicast locator: Fast DDS then creates no multicast discovery listener.
               The data locators are left to Fast DDS: one per transport (shared memory first,
               then 127.0.0.1); an explicit UDP list there would take shared memory out. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <!-- no port: every participant port of the domain on this host, up to maxInitialPeersRange -->
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>nao_coop_shm</transport_id>
          <transport_id>nao_coop_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
