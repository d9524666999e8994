<?xml version="1.0" encoding="UTF-8"?>
<!-- trackpilot DDS profiles for one host (development and simulation): shared memory and UDP
     on loopback. QoS per topic class; the classes are named in common/bus/topics.hpp. -->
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
        <transport_id>tp_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <!-- UDPv4 on loopback only (profile trackpilot_udp): participant ids 0-15 are announced to -->
      <transport_descriptor>
        <transport_id>tp_udp_lo</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="trackpilot" is_default_profile="true">
      <rtps>
        <name>trackpilot</name>
        <userTransports>
          <transport_id>tp_shm</transport_id>
          <transport_id>tp_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- trackpilot_statistics: as "trackpilot", and the participant publishes Fast DDS statistics
         topics for monitoring tools (Fast DDS Monitor; tests/system_monitor reads one). Switch on
         per process: give a service the command-line option participant-profile trackpilot_statistics.
         Other ways: BusOptions::statistics (common/bus/bus.hpp), or Fast DDS's environment
         variable FASTDDS_STATISTICS="PUBLICATION_THROUGHPUT_TOPIC;..." with any profile.
         Cost: one more writer per listed topic, and their samples (latency topics: one per
         matched reader and sample). Keep this profile's transports and discovery equal to
         "trackpilot" above. -->
    <participant profile_name="trackpilot_statistics">
      <rtps>
        <name>trackpilot</name>
        <userTransports>
          <transport_id>tp_shm</transport_id>
          <transport_id>tp_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property>
              <name>fastdds.statistics</name>
              <value>HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;ACKNACK_COUNT_TOPIC;DATA_COUNT_TOPIC;DISCOVERY_TOPIC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
    <!-- trackpilot_udp: UDPv4 on loopback only, no shared memory, unicast discovery to this host's
         participants. Every packet, discovery included, goes over `lo`, so a capture tool
         (Wireshark/tshark's RTPS dissector) sees the topic and type names, and another DDS
         implementation on this host (Cyclone DDS, CYCLONEDDS_URI on 127.0.0.1, peer 127.0.0.1)
         finds the participants without multicast. Used by tests/system_monitor. -->
    <participant profile_name="trackpilot_udp">
      <rtps>
        <name>trackpilot</name>
        <userTransports>
          <transport_id>tp_udp_lo</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <!-- port 0: the well-known port of the domain and participant id -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>0</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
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
