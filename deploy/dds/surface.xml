<?xml version="1.0" encoding="UTF-8"?>
<!-- trackpilot DDS profile for the SURFACE PC of a two-host deployment (vehicle PC and surface PC
     joined by a tether). Used by every trackpilot process on this host (deploy/hosts/surface/host.env,
     TP_PROFILE).

     Transports: shared memory between the processes of this host; UDPv4 only on the tether
     address and loopback (interfaceWhiteList), so no DDS traffic leaks onto other networks of the
     host. Discovery is unicast only, as a tether link has no multicast: setting
     metatrafficUnicastLocatorList disables the default multicast locators, and the participant
     announcements go to initialPeersList: this host over loopback (its other processes) and the
     vehicle PC at 10.77.0.1. The addresses here are the documented defaults
     (vehicle 10.77.0.1, surface 10.77.0.2, a /24 on the tether); for others set TP_SELF_IP and
     TP_PEER_IP in deploy/hosts/surface/host.env and install with deploy/systemd/install.sh, which
     writes this file with them (deploy/hosts/render-profile.sh).

     The tether address must exist when a process starts (the whitelist is applied then): the
     systemd units wait for it (deploy/systemd/tp-wait-address).

     Participant lease: 20 s, announced every 2 s. A tether drops out for seconds at a time (modem
     retrain, slip ring, a connector); the lease only decides when DDS forgets a peer, not when the
     vehicle stops: that is the mission's link-loss timeout (operator heartbeat, 5 s by default) and
     motor_io's command/status timeouts, which are independent of DDS. A lease longer than the
     usual dropout keeps the matched endpoints, reliable sequence state and durable samples across
     it, so nothing is re-discovered or re-sent over the narrow link when it comes back; 2 s
     announcements let up to 9 in a row be lost before the lease runs out, and make a peer that
     restarts (new participant) or a cut longer than the lease be found again within about 2 s of
     the link returning (announcements to the initial peers never stop). A crashed peer lingers
     as a matched ghost for up to 20 s; readers and writers here are KEEP_LAST, so it blocks
     nothing.

     QoS per topic class: the same classes as deploy/dds/trackpilot.xml (names in
     common/bus/topics.hpp; a test compares them), plus a 0.5 s RTPS heartbeat on reliable writers
     (default 3 s) so a command or mission sample lost on the tether is repaired quickly.
     Durability: a station that starts late gets the mission (mission: transient local) and the
     last health of every service (diagnostics: transient local, keyed); the mission state comes
     in PathStatus (state: best effort, volatile) which guidance publishes at its loop rate, so a
     late station has it within one period. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- 8 MiB segment so camera frames (about 1 MiB) fit without falling back to slow paths -->
      <transport_descriptor>
        <transport_id>tp_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tp_udp_tether</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- participant ids 0-15 per host are announced to: a host runs fewer processes -->
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>10.77.0.2</address>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="trackpilot" is_default_profile="true">
      <rtps>
        <!-- DDS Security is required on this host (README, "DDS Security"): every service joins
             as its enclave KEYSTORE/enclaves/surface/SERVICE, KEYSTORE being --keystore, else
             TP_KEYSTORE (host.env), else the value below (deploy/systemd/install.sh
             --keystore installs the enclaves there). Without a keystore a service exits with
             code 2; --insecure runs it without security and puts a WARN in its Health. -->
        <propertiesPolicy>
          <properties>
            <property><name>tp.security</name><value>required</value></property>
            <property><name>tp.security.keystore</name><value>/etc/trackpilot/keys</value></property>
            <property><name>tp.security.host</name><value>surface</value></property>
          </properties>
        </propertiesPolicy>
        <name>trackpilot-surface</name>
        <userTransports>
          <transport_id>tp_shm</transport_id>
          <transport_id>tp_udp_tether</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>20</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
          <!-- port 0: the well-known port of the domain and participant id -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>10.77.0.2</address><port>0</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
            <locator><udpv4><address>10.77.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <!-- commands: track speed commands, mission commands: every one must arrive; old ones are useless to a late joiner -->
    <data_writer profile_name="commands.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>500000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="commands.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- state: navigation state, guidance reference, path status: only the newest matters -->
    <data_writer profile_name="state.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="state.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>5</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- sensors: encoders, gyro, pose fixes: fusion takes every sample of a step; loss is tolerated -->
    <data_writer profile_name="sensors.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="sensors.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- mission: the uploaded mission: a guidance or station that starts late still gets it -->
    <data_writer profile_name="mission.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>500000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="mission.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- diagnostics: health per service (keyed): a late station sees the last state of every service -->
    <data_writer profile_name="diagnostics.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>500000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="diagnostics.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- clock: the simulation clock: only the newest tick matters -->
    <data_writer profile_name="clock.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="clock.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- frames: camera images (up to 2 MiB): only the newest matters; never block the camera -->
    <data_writer profile_name="frames.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="frames.reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
