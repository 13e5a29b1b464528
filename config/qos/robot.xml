<?xml version="1.0" encoding="UTF-8"?>
<!--
  DTR QoS profiles, robot network (several onboard computers). Same endpoint profiles as
  loopback.xml; only the participant (transport, discovery) differs.
  Topic -> profile table: README.md ("Topics") and components/common/include/dtr/common/topics.hpp.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dtr_udp_robot</transport_id>
        <type>UDPv4</type>
        <!-- A 1 MiB send buffer: with a smaller one, write() blocked for ~3 s when one
             board's link was cut and every other board starved (SYSTEM.md section 5). -->
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
        <!-- The board's own address on the robot network: a template. Each board's profile
             (qos/robot-BOARD.xml, robot-BOARD-ds.xml) is written from deploy/robot.yaml by
             `dtr-launch deploy/robot.yaml --network-profiles DIR`, which replaces it. -->
        <interfaceWhiteList>
          <address>192.168.74.10</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="dtr_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <!-- UDPv4 only, multicast discovery across the boards; SHM off (boards differ). -->
        <userTransports>
          <transport_id>dtr_udp_robot</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- Fast DDS statistics (libfastrtps 2.9 of Debian is built with FASTDDS_STATISTICS) for
             eProsima's Fast DDS Monitor: the entity graph (DISCOVERY) and each participant's
             host, user and process (PHYSICAL_DATA) only. The packet and count topics are written
             from inside Fast DDS's send path: with them, deleting a participant deadlocked
             (StatisticsParticipantImpl::on_edp_packet against StatefulWriter's mutex), and a
             component that cannot stop cleanly was SIGKILLed by the launcher. docs/tools.md. -->
        <propertiesPolicy>
          <properties>
            <property>
              <name>fastdds.statistics</name>
              <value>DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Sensor and command streams (wrench, joint command): newest sample only, 5 ms deadline. -->
    <data_writer profile_name="dtr_stream_5ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>5000000</nanosec></period></deadline>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_stream_5ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>5000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The same without the requested deadline, for a reader whose deadline misses nobody
         counts (the writer still offers it): Fast DDS 2.9 re-arms a reader's deadline timer
         on its event thread for every sample (docs/performance.md). -->
    <data_reader profile_name="dtr_stream_5ms_nodeadline">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Joint state at the servo cycle (250 Hz): 20 ms deadline (5 cycles). -->
    <data_writer profile_name="dtr_stream_20ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>20000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_stream_20ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>20000000</nanosec></period></deadline>
      </qos>
      <!-- 8, not 1: dtr-admittance applies each sample at the step its stamp says
           (InputScheduler); a reader holding only the newest would lose one it still
           needs whenever the controller runs late by a sample period. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The same without the requested deadline, for a reader whose deadline misses nobody
         counts (the writer still offers it): Fast DDS 2.9 re-arms a reader's deadline timer
         on its event thread for every sample (docs/performance.md). -->
    <data_reader profile_name="dtr_stream_20ms_nodeadline">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- 8, not 1: dtr-admittance applies each sample at the step its stamp says
           (InputScheduler); a reader holding only the newest would lose one it still
           needs whenever the controller runs late by a sample period. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Leg tracks at 40 Hz: 100 ms deadline. -->
    <data_writer profile_name="dtr_stream_100ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_stream_100ms">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
      </qos>
      <!-- 8, not 1: dtr-admittance applies each sample at the step its stamp says
           (InputScheduler); a reader holding only the newest would lose one it still
           needs whenever the controller runs late by a sample period. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The same without the requested deadline, for a reader whose deadline misses nobody
         counts (the writer still offers it): Fast DDS 2.9 re-arms a reader's deadline timer
         on its event thread for every sample (docs/performance.md). -->
    <data_reader profile_name="dtr_stream_100ms_nodeadline">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- 8, not 1: dtr-admittance applies each sample at the step its stamp says
           (InputScheduler); a reader holding only the newest would lose one it still
           needs whenever the controller runs late by a sample period. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Best-effort streams without a deadline (raw scans, couple state for recording). -->
    <data_writer profile_name="dtr_stream">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_stream">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Latest state (gains, feedback, stop requests): reliable, transient local, so a
         process that (re)starts gets the newest value at once. -->
    <data_writer profile_name="dtr_latched">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_latched">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- A dtr_latched topic read without its history (the servo's reader of the operator's
         requests: a replayed RESET must not release the stop a restarted servo starts with). -->
    <data_reader profile_name="dtr_latched_volatile">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- dtr_latched with a history (the coach's gains and feedback): a reader that matches a
         restarted writer late (the recorder) still gets its first samples, not only the last;
         readers that want the latest take it from the end. Not for the stop topics: a restarted
         component must not replay old stop requests. -->
    <data_writer profile_name="dtr_latched_history">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_latched_history">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Lesson events: every beat matters, reliable with a deeper history. -->
    <data_writer profile_name="dtr_events">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_events">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- What each core used at each step (dtr/admittance/inputs at the controller's 1 kHz,
         dtr/coach/inputs), for the regression mode of dtr-replay: reliable so that a recorder that fell
         behind gets a lost sample again (keep last 1000: 1 s of steps; the writer never blocks,
         the oldest unacknowledged sample is what a recorder more than 1 s behind loses). -->
    <data_writer profile_name="dtr_step_inputs">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_step_inputs">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Health: best effort, automatic liveliness (a dead process shows as lost). -->
    <data_writer profile_name="dtr_health">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
          <announcement_period><sec>1</sec></announcement_period>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="dtr_health">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
