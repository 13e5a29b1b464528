// The monitor's functional core with made-up inputs: rate windows, the health table and
// its verdicts, the topology report and its QoS mismatches, QoS metadata round trips,
// first differences between samples, and the monitor configuration.
#include <gtest/gtest.h>

#include "dtr/common/config.hpp"
#include "dtr/monitor/health_table.hpp"
#include "dtr/monitor/monitor_config.hpp"
#include "dtr/monitor/rate_window.hpp"
#include "dtr/monitor/topology_report.hpp"
#include "dtr/testing/malloc_counter.hpp"
#include "dtr/testing/json_value.hpp"
#include "dtr/tools/qos_summary.hpp"
#include "dtr/tools/value_diff.hpp"

namespace dtr::monitor {
namespace {

using tools::QosSummary;
using tools::Value;

TEST(RateWindow, RateAndPeriodStatisticsOverTheLastSamples) {
  RateWindow w(5);
  EXPECT_EQ(w.stats().rate_hz, 0.0);
  // 1 ms, 1 ms, 2 ms, 1 ms periods; sizes 10..50.
  const std::int64_t t[] = {0, 1000000, 2000000, 4000000, 5000000};
  for (int i = 0; i < 5; ++i) w.add(t[i], static_cast<std::size_t>(10 * (i + 1)));
  RateStats s = w.stats();
  EXPECT_EQ(s.window, 5u);
  EXPECT_DOUBLE_EQ(s.rate_hz, 4 / 0.005);
  EXPECT_DOUBLE_EQ(s.period_min_s, 0.001);
  EXPECT_DOUBLE_EQ(s.period_max_s, 0.002);
  EXPECT_NEAR(s.period_mean_s, 0.00125, 1e-15);
  EXPECT_NEAR(s.period_std_s, std::sqrt((3 * 0.00025 * 0.00025 + 0.00075 * 0.00075) / 4), 1e-12);
  EXPECT_DOUBLE_EQ(s.bytes_per_s, (20 + 30 + 40 + 50) / 0.005);
  EXPECT_EQ(s.size_min, 10u);
  EXPECT_EQ(s.size_max, 50u);
  // The window slides: two more samples push out the first two.
  w.add(6000000, 10);
  w.add(7000000, 10);
  s = w.stats();
  EXPECT_EQ(s.total, 7u);
  EXPECT_EQ(s.window, 5u);
  EXPECT_DOUBLE_EQ(s.period_max_s, 0.002);
  EXPECT_DOUBLE_EQ(s.rate_hz, 4 / 0.005);
  dtr::testing::MallocCounter c;
  for (int i = 0; i < 1000; ++i) w.add(8000000 + i, 1);
  EXPECT_EQ(c.count(), 0u);
}

msg::Health health(const char* name, msg::LifecycleState state, double rate, double expected, std::uint64_t misses,
                   const char* error = "") {
  msg::Health h;
  h.component_name(name);
  h.header().source(std::string("dtr-") + name);
  h.state(state);
  h.loop_rate_hz(rate);
  h.expected_rate_hz(expected);
  h.deadline_misses(misses);
  h.last_error(error);
  msg::Counter c;
  c.name("samples");
  c.value(42);
  h.counters().push_back(c);
  return h;
}

TEST(HealthTable, VerdictsPerComponent) {
  HealthTable t(2.0, 0.1);
  const std::int64_t s = 1000000000;
  t.update(health("ft_sensor", msg::LC_ACTIVE, 999.0, 1000.0, 0), 1 * s);
  t.update(health("admittance", msg::LC_ACTIVE, 850.0, 1000.0, 0), 1 * s);
  t.update(health("coach", msg::LC_ACTIVE, 0.0, 0.0, 0), 1 * s);
  t.update(health("joint_servo", msg::LC_ERROR, 250.0, 250.0, 0, "drive 3 fault 0x2310"), 1 * s);
  t.update(health("leg_tracker", msg::LC_ACTIVE, 40.0, 40.0, 3), 1 * s);
  t.update(health("leg_tracker", msg::LC_ACTIVE, 40.0, 40.0, 5), 2 * s);  // misses grew
  t.update(health("face", msg::LC_INACTIVE, 0.0, 30.0, 0), 1 * s);
  t.update(health("sim", msg::LC_ACTIVE, 1000.0, 1000.0, 0), 1 * s);
  t.set_alive("sim", false);
  const std::int64_t now = 2500000000;
  auto verdict = [&](const char* n) { return t.verdict(t.rows().at(n), now); };
  EXPECT_EQ(verdict("ft_sensor"), "ok");
  EXPECT_EQ(verdict("admittance"), "slow");  // below 0.9 x 1000
  EXPECT_EQ(verdict("coach"), "ok");         // event driven: no rate check
  EXPECT_EQ(verdict("joint_servo"), "error");
  EXPECT_EQ(verdict("leg_tracker"), "deadline");
  EXPECT_EQ(verdict("face"), "inactive");
  EXPECT_EQ(verdict("sim"), "lost");
  EXPECT_EQ(t.verdict(t.rows().at("ft_sensor"), 3100000000), "stale");
  const std::string text = t.render_text(now);
  EXPECT_NE(text.find("joint_servo      error"), std::string::npos) << text;
  EXPECT_NE(text.find("drive 3 fault 0x2310"), std::string::npos) << text;
  Value v;
  std::string err;
  ASSERT_TRUE(testing::parse_json(t.render_json(now), v, err)) << err;
  ASSERT_EQ(v.find("components")->items().size(), 7u);
  const Value& first = v.find("components")->items()[0];  // sorted by name: admittance
  EXPECT_EQ(first.find("component")->as_string(), "admittance");
  EXPECT_EQ(first.find("status")->as_string(), "slow");
  EXPECT_EQ(first.find("state")->as_string(), "active");
  EXPECT_EQ(first.find("counters.samples")->as_double(), 42.0);
  EXPECT_DOUBLE_EQ(first.find("age_s")->as_double(), 1.5);
}

tools::DiscoveredEndpoint endpoint(const char* participant, bool writer, const char* topic, const char* type,
                                   QosSummary q) {
  tools::DiscoveredEndpoint e;
  e.participant = participant;
  e.guid = std::string(participant) + (writer ? ".w." : ".r.") + topic;
  e.is_writer = writer;
  e.topic = topic;
  e.type = type;
  e.qos = q;
  return e;
}

TEST(TopologyReport, FindsQosAndTypeMismatches) {
  QosSummary be;  // best effort, volatile
  QosSummary rel;
  rel.reliability = QosSummary::Reliability::reliable;
  rel.durability = QosSummary::Durability::transient_local;
  QosSummary dl5 = be;
  dl5.deadline_ns = 5000000;
  QosSummary dl20 = be;
  dl20.deadline_ns = 20000000;
  tools::DiscoverySnapshot s;
  s.participants = {{"p1", "dtr-ft-sensor", "robot", "root", "123", true, false},
                    {"p2", "dtr-admittance", "robot", "root", "124", true, false},
                    {"me", "dtr-monitor", "", "", "", true, true}};
  s.endpoints = {endpoint("p1", true, "dtr/ft/wrench", "dtr::msg::Wrench", dl20),
                 endpoint("p2", false, "dtr/ft/wrench", "dtr::msg::Wrench", dl5),
                 endpoint("p2", true, "dtr/coach/gains", "dtr::msg::AdmittanceGains", be),
                 endpoint("p1", false, "dtr/coach/gains", "dtr::msg::AdmittanceGains", rel),
                 endpoint("p1", true, "dtr/legs", "dtr::msg::Wrench", be),
                 endpoint("me", false, "dtr/health", "dtr::msg::Health", be)};
  const TopologyReport r = TopologyReport::build(s, "me");
  EXPECT_EQ(r.participants().size(), 2u);
  ASSERT_EQ(r.topics().size(), 3u);  // the monitor's own reader is left out
  EXPECT_EQ(r.mismatch_count(), 3u);
  const std::string text = r.render_text();
  EXPECT_NE(text.find("writer dtr-ft-sensor -> reader dtr-admittance: writer deadline 20 ms > reader 5 ms"),
            std::string::npos) << text;
  EXPECT_NE(text.find("writer best_effort < reader reliable; writer volatile < reader transient_local"),
            std::string::npos) << text;
  EXPECT_NE(text.find("type dtr::msg::Wrench is not the topic table's dtr::msg::LegTracks"), std::string::npos) << text;
  Value v;
  std::string err;
  ASSERT_TRUE(testing::parse_json(r.render_json(), v, err)) << err;
  EXPECT_EQ(v.find("mismatch_count")->as_uint(), 3u);
  EXPECT_EQ(v.find("topics[0].topic")->as_string(), "dtr/coach/gains");
  EXPECT_EQ(v.find("topics[0].writers[0].qos.reliability")->as_string(), "best_effort");
}

TEST(QosSummary, MetadataRoundTripAndTheMatchingRules) {
  QosSummary q;
  q.reliability = QosSummary::Reliability::reliable;
  q.durability = QosSummary::Durability::transient_local;
  q.history = QosSummary::History::keep_last;
  q.depth = 32;
  q.deadline_ns = 5000000;
  q.liveliness = QosSummary::Liveliness::automatic;
  q.lease_ns = 3000000000;
  const auto m = q.to_metadata();
  EXPECT_EQ(m.at("dds.qos.deadline_ns"), "5000000");
  QosSummary back;
  EXPECT_EQ(back.from_metadata(m), "");
  EXPECT_EQ(back.to_metadata(), m);
  EXPECT_EQ(back.text(), "reliable, transient_local, keep_last 32, deadline 5 ms, liveliness automatic 3 s");
  eprosima::fastdds::dds::DataWriterQos w;
  back.apply(w);
  EXPECT_EQ(QosSummary::from(w).to_metadata(), m);
  auto bad = m;
  bad["dds.qos.durability"] = "forever";
  EXPECT_EQ(QosSummary().from_metadata(bad), "dds.qos.durability = forever");
  // Request/offered: the offered side must be at least as strong.
  QosSummary weak;
  EXPECT_EQ(tools::qos_incompatibility(q, weak), "");
  EXPECT_NE(tools::qos_incompatibility(weak, q).find("writer best_effort < reader reliable"), std::string::npos);
  QosSummary lease = weak;
  lease.lease_ns = 1000000000;
  EXPECT_NE(tools::qos_incompatibility(weak, lease).find("writer lease inf > reader 1 s"), std::string::npos);
}

TEST(ValueDiff, FirstDifferenceInIdlOrderWithIgnoredFields) {
  Value a = Value::object();
  Value& h = a.set("header", Value::object());
  h.set("seq", Value::unsigned_integer(1));
  h.set("stamp_ns", Value::integer(5));
  Value& kd = a.set("kd", Value::array());
  for (double d : {1.0, 2.0, 3.0}) kd.push(Value::real(d));
  a.set("cps", Value::real(0.5));
  Value b = a;
  b.fields()[0].second.fields()[0].second = Value::unsigned_integer(99);  // header.seq
  EXPECT_EQ(tools::first_difference(a, b, {"header.seq"}), std::nullopt);
  auto d = tools::first_difference(a, b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "header.seq");
  b.fields()[1].second.items()[2] = Value::real(3.5);
  b.fields()[2].second = Value::real(0.25);
  d = tools::first_difference(a, b, {"header.seq"});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "kd[2]");
  EXPECT_EQ(d->left, "3");
  EXPECT_EQ(d->right, "3.5");
  Value nan = Value::real(std::nan(""));
  EXPECT_EQ(tools::first_difference(nan, Value::real(std::nan(""))), std::nullopt);
}

TEST(MonitorConfig, ShippedFileLoadsAndRangesAreChecked) {
  const MonitorConfig c = MonitorConfig::load_file(std::string(DTR_CONFIG_DIR) + "/monitor.yaml");
  EXPECT_EQ(c.window, 1000);
  try {
    MonitorConfig::from_node(ConfigNode::from_string(
        "window: 1\nreport_period_s: 1\ndiscovery_wait_s: 1\nhealth_stale_s: 1\nrate_tolerance: 0.1\n", "<t>"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtr::monitor
