// The table-driven health counters (HealthCounters): the names registered in the table's
// order after the reporter's own two, the values read from the source in one call, the
// reporter's cap, a table whose slots are not consecutive refused, and publishing allocates
// nothing (on the real HealthReporter's slots and on a stand-in).
#include "dtr/common/health_counters.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <unistd.h>

#include "dtr/common/dds.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/testing/malloc_counter.hpp"

namespace dtr {
namespace {

struct Node {
  std::uint64_t steps = 0;
  int state = 0;
  double ratio = 0.0;
};

constexpr HealthCounter<Node> kTable[] = {
    {"steps", [](const Node& n) noexcept { return static_cast<double>(n.steps); }},
    {"state", [](const Node& n) noexcept { return static_cast<double>(n.state); }},
    {"force_ratio", [](const Node& n) noexcept { return n.ratio; }},
};

// What HealthReporter offers the table, without DDS.
struct StandInReporter {
  std::vector<std::string> names;
  std::vector<double> values;
  std::size_t cap = 24;
  std::size_t add_counter(const std::string& name) {
    if (names.size() >= cap) throw std::runtime_error("more than 24 counters");
    names.push_back(name);
    values.push_back(0.0);
    return names.size() - 1;
  }
  void set_counter(std::size_t slot, double v) noexcept {
    if (slot < values.size()) values[slot] = v;
  }
};

TEST(HealthCounters, RegisteredInOrderAndPublishedInOneCall) {
  StandInReporter r;
  r.add_counter("write_block_max_ms");
  r.add_counter("write_block_period_ms");
  HealthCounters<Node> counters(kTable);
  Node n;
  counters.publish(r, n);  // before registering: nothing
  EXPECT_EQ(r.values.size(), 2u);
  counters.register_on(r);
  ASSERT_EQ(r.names.size(), 5u);
  EXPECT_EQ(r.names[2], "steps");
  EXPECT_EQ(r.names[3], "state");
  EXPECT_EQ(r.names[4], "force_ratio");
  EXPECT_EQ(counters.first_slot(), 2u);
  EXPECT_EQ(counters.size(), 3u);
  n.steps = 12345;
  n.state = 3;
  n.ratio = 0.25;
  counters.publish(r, n);
  EXPECT_EQ(r.values[2], 12345.0);
  EXPECT_EQ(r.values[3], 3.0);
  EXPECT_EQ(r.values[4], 0.25);
}

TEST(HealthCounters, OneTablePerSensorWithAPrefix) {
  StandInReporter r;
  HealthCounters<Node> front(kTable), rear(kTable);
  front.register_on(r, "front.");
  rear.register_on(r, "rear.");
  ASSERT_EQ(r.names.size(), 6u);
  EXPECT_EQ(r.names[0], "front.steps");
  EXPECT_EQ(r.names[5], "rear.force_ratio");
  front.publish(r, Node{1, 0, 0.0});
  rear.publish(r, Node{2, 0, 0.0});
  EXPECT_EQ(r.values[0], 1.0);
  EXPECT_EQ(r.values[3], 2.0);
}

TEST(HealthCounters, TheReportersCapAndInterleavedSlotsAreErrors) {
  StandInReporter full;
  full.cap = 4;
  HealthCounters<Node> counters(kTable);
  full.add_counter("a");
  full.add_counter("b");
  EXPECT_THROW(counters.register_on(full), std::runtime_error);

  // A reporter that hands out slots that are not consecutive (another counter in between).
  struct Interleaving : StandInReporter {
    std::size_t add_counter(const std::string& name) {
      StandInReporter::add_counter("other");
      return StandInReporter::add_counter(name);
    }
  } odd;
  HealthCounters<Node> again(kTable);
  try {
    again.register_on(odd);
    FAIL() << "interleaved slots accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'state'"), std::string::npos) << e.what();
  }
}

TEST(HealthCounters, PublishingAllocatesNothing) {
  StandInReporter r;
  HealthCounters<Node> counters(kTable);
  counters.register_on(r);
  Node n;
  testing::MallocCounter c;
  for (int k = 0; k < 1000; ++k) {
    n.steps = static_cast<std::uint64_t>(k);
    counters.publish(r, n);
  }
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(r.values[0], 999.0);
}

TEST(HealthCounters, OnTheRealReporterTheSampleCarriesTheTable) {
  DdsOptions o;
  o.domain = 40 + static_cast<int>(::getpid() % 150);  // loopback only (config/qos/loopback.xml)
  o.qos_file = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  o.name = "health_counters_test";
  Participant participant(o);
  HealthReporter health(participant, "test", 250.0);
  HealthCounters<Node> counters(kTable);
  counters.register_on(health);
  Node n{7, 2, 0.5};
  testing::MallocCounter c;
  counters.publish(health, n);
  EXPECT_EQ(c.count(), 0u);
  const auto& sample = health.sample().counters();
  ASSERT_EQ(sample.size(), 5u);
  EXPECT_EQ(sample[0].name(), "write_block_max_ms");
  EXPECT_EQ(sample[2].name(), "steps");
  EXPECT_EQ(sample[2].value(), 7.0);
  EXPECT_EQ(sample[3].value(), 2.0);
  EXPECT_EQ(sample[4].name(), "force_ratio");
  EXPECT_EQ(sample[4].value(), 0.5);
}

}  // namespace
}  // namespace dtr
