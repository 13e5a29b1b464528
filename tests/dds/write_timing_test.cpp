// The write() durations (WriteTiming, dds.hpp) and their health counters: the max tracking
// logic, a DataWriter::write() that really blocks (a reliable KEEP_ALL writer whose reader
// does not take: write() waits max_blocking_time for acknowledgements), and HealthReporter's
// write_block_max_ms / write_block_period_ms. Loopback only (127.0.0.1).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "dtr/common/dds.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dds_samples.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr {
namespace {

int test_domain() { return dtr::testing::test_domain(); }

double counter(const msg::Health& h, const std::string& name) {
  for (const auto& c : h.counters())
    if (c.name().to_string() == name) return c.value();
  ADD_FAILURE() << "no counter " << name;
  return -1.0;
}

TEST(WriteTiming, KeepsTheLongestSinceStartAndPerPeriod) {
  WriteTiming t;
  EXPECT_EQ(t.max_ns.load(), 0);
  t.record(3'000'000);
  t.record(7'000'000);
  t.record(5'000'000);
  EXPECT_EQ(t.max_ns.load(), 7'000'000);
  EXPECT_EQ(t.take_period(), 7'000'000);
  EXPECT_EQ(t.take_period(), 0) << "a new period starts empty";
  t.record(2'000'000);
  EXPECT_EQ(t.take_period(), 2'000'000);
  EXPECT_EQ(t.max_ns.load(), 7'000'000) << "the since-start maximum is not reset by a period";
}

TEST(WriteTiming, ConcurrentWritersKeepTheLargest) {
  WriteTiming t;
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&t, k] {
      for (std::int64_t i = 0; i < 20000; ++i) t.record(i * 4 + k);
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(t.max_ns.load(), 19999 * 4 + 3);
  EXPECT_EQ(t.take_period(), 19999 * 4 + 3);
}

TEST(WriteTiming, HealthReportsTheParticipantsWriteDurations) {
  DdsOptions o;
  o.domain = test_domain();
  o.qos_file = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  o.name = "write_timing_test";
  Participant p(o);
  HealthReporter health(p, "write_timing_test", 10.0);
  const std::size_t own = health.add_counter("own");
  ASSERT_GE(health.sample().counters().size(), 3u);
  EXPECT_EQ(health.sample().counters()[0].name().to_string(), "write_block_max_ms");
  EXPECT_EQ(health.sample().counters()[1].name().to_string(), "write_block_period_ms");
  EXPECT_EQ(own, 2u) << "a component's counters come after the common two";
  // A write that took 500 ms (far above any real health write on a loaded machine).
  p.write_timing()->record(500'000'000);
  health.maybe_publish(wall_time_ns(), true);
  EXPECT_DOUBLE_EQ(counter(health.sample(), "write_block_max_ms"), 500.0);
  EXPECT_DOUBLE_EQ(counter(health.sample(), "write_block_period_ms"), 500.0);
  health.maybe_publish(wall_time_ns(), true);
  EXPECT_DOUBLE_EQ(counter(health.sample(), "write_block_max_ms"), 500.0);
  const double period = counter(health.sample(), "write_block_period_ms");
  EXPECT_GT(period, 0.0) << "the previous report's own write() was timed";
  EXPECT_LT(period, 500.0) << "the period restarted at the previous report";
}

// The two common counters leave MAX_COUNTERS - 2 to a component; a report with all of them, each
// name at its 31-character bound, fits the type (sequence<Counter, MAX_COUNTERS>) and arrives.
TEST(WriteTiming, AHealthReportWithEveryCounterArrives) {
  DdsOptions o;
  o.domain = test_domain();
  o.qos_file = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  o.name = "write_timing_full";
  Participant p(o);
  auto reader = p.make_reader<msg::Health>(topics::kHealth);
  HealthReporter health(p, "write_timing_full", 10.0);
  for (std::size_t k = 2; k < msg::MAX_COUNTERS; ++k) {
    std::string name = "counter_" + std::to_string(k);
    name.resize(31, 'x');
    health.set_counter(health.add_counter(name), static_cast<double>(k));
  }
  EXPECT_THROW(health.add_counter("one_too_many"), DdsError);
  ASSERT_TRUE(reader.wait_for_writers(1, std::chrono::seconds(10)));
  msg::Health h;
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) {
    health.maybe_publish(wall_time_ns(), true);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    while (reader.take(h))
      if (h.component_name().to_string() == "write_timing_full") got = true;
  }
  ASSERT_TRUE(got) << "no health report of " << msg::MAX_COUNTERS << " counters arrived";
  ASSERT_EQ(h.counters().size(), static_cast<std::size_t>(msg::MAX_COUNTERS));
  EXPECT_EQ(h.counters()[0].name().to_string(), "write_block_max_ms");
  EXPECT_EQ(h.counters()[msg::MAX_COUNTERS - 1].value(), static_cast<double>(msg::MAX_COUNTERS - 1));
}

// A reliable KEEP_ALL writer of one sample whose reader (KEEP_ALL, one sample) never takes:
// the reader's history is full from the second sample on, it does not acknowledge, and the
// writer's write() waits max_blocking_time (100 ms) for room and then fails.
constexpr const char* kBlockingXml = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wb_test_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wb_test_participant">
      <rtps>
        <builtin>
          <initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></initialPeersList>
          <metatrafficUnicastLocatorList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></metatrafficUnicastLocatorList>
        </builtin>
        <userTransports><transport_id>wb_test_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <data_writer profile_name="wb_test_blocking">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>1</max_samples><max_instances>1</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="wb_test_blocking">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>1</max_samples><max_instances>1</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
)";

TEST(WriteTiming, AWriteThatBlocksIsMeasured) {
  const std::string path = "/tmp/dtr-write-timing-" + std::to_string(getpid()) + ".xml";
  {
    std::ofstream f(path);
    f << kBlockingXml;
    ASSERT_TRUE(f.good()) << path;
  }
  DdsOptions o;
  o.domain = test_domain();
  o.qos_file = path;
  o.participant_profile = "wb_test_participant";
  o.name = "write_timing_block";
  {
    Participant p(o);
    auto writer = p.make_writer<msg::FigureEvent>("write_timing/blocking", "wb_test_blocking");
    auto reader = p.make_reader<msg::FigureEvent>("write_timing/blocking", "wb_test_blocking");
    ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(10)));
    ASSERT_TRUE(reader.wait_for_writers(1, std::chrono::seconds(10)));
    HealthReporter health(p, "write_timing_block", 10.0);
    msg::FigureEvent e;
    int failed = 0;
    for (std::uint32_t i = 0; i < 4; ++i) {
      testing::fill(e, i);
      e.header().source("");
      if (const char* why = writer.write(e)) {
        EXPECT_STREQ(why, "DataWriter::write failed") << "sample " << i << " did not reach write()";
        ++failed;
      }
    }
    EXPECT_GE(failed, 1) << "the writer's history never filled: nothing blocked";
    // Each failed write() waited max_blocking_time (100 ms) before giving up.
    EXPECT_GE(writer.counters().write_max_ns.load(), 90'000'000);
    EXPECT_GE(p.write_timing()->max_ns.load(), 90'000'000);
    health.maybe_publish(wall_time_ns(), true);
    EXPECT_GE(counter(health.sample(), "write_block_max_ms"), 90.0);
    EXPECT_GE(counter(health.sample(), "write_block_period_ms"), 90.0);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace dtr
