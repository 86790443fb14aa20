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
    domain on this host), no multicast. Each participant announces itself every 0.5 s, not
    Fast DDS's 3 s: a participant that joins a running suite (nao-coop watch from another shell)
    hears of the others only at their next announcement: its first joint_states came after a
    median 2.45 s (0.55 to 3.31 s) at 3 s, 0.80 s (0.59 to 1.10 s) at 0.5 s, start-up included
    (bench/bench_watch.py, 6 runs each, 2026-12-21).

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
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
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
