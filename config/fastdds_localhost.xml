<?xml version="1.0" encoding="UTF-8"?>
<!-- Keeps every DDS socket on 127.0.0.1 (plus shared memory), with no multicast.
     Loaded through FASTRTPS_DEFAULT_PROFILES_FILE by scripts/env.sh; see README "Network". -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>avar_loopback_udp</transport_id>
      <type>UDPv4</type>
      <!-- Initial peers without a port reach participant ids 0..N-1 only (default N = 4):
           with more processes on one domain, ids >= 4 would never discover each other. -->
      <maxInitialPeersRange>64</maxInitialPeersRange>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>avar_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="avar_loopback_participant" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>avar_loopback_udp</transport_id>
        <transport_id>avar_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <defaultUnicastLocatorList>
        <locator>
          <udpv4>
            <address>127.0.0.1</address>
          </udpv4>
        </locator>
      </defaultUnicastLocatorList>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
