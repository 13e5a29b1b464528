// dtr-monitor as a process on a loopback domain of its own, against dtr_test_publisher:
// `echo --json --count N` prints N JSON objects with the IDL field names and exits 0;
// with no writer it exits non-zero after --timeout; `list` shows participants, topics,
// QoS and mismatches; `hz` measures the rate; `health --json` lists the components;
// `stop` and `reset` reach a component's reader as the operator.
#include <gtest/gtest.h>

#include <signal.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "dtr/common/dds.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/stop_latch.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/testing/json_value.hpp"
#include "dtr/tools/value.hpp"
#include "typed_samples.hpp"
#include "tool_test_support.hpp"

namespace dtr::testing {
namespace {

using tools::Value;

std::vector<std::string> monitor(int domain, std::vector<std::string> args) {
  std::vector<std::string> a{bin("dtr-monitor"), "--domain", std::to_string(domain), "--qos", loopback_qos(),
                             "--log-level", "warn"};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

std::vector<std::string> publisher(int domain, const std::string& topics, int count, double rate, int readers = 1,
                                   double linger_s = 0.5) {
  return {test_bin("dtr_test_publisher"), "--domain", std::to_string(domain), "--qos", loopback_qos(), "--topics",
          topics, "--count", std::to_string(count), "--rate", std::to_string(rate), "--wait-readers",
          std::to_string(readers), "--wait", "15", "--linger", std::to_string(linger_s)};
}

std::vector<Value> json_lines(const std::string& out) {
  std::vector<Value> v;
  for (const auto& l : lines_of(out)) {
    Value x;
    std::string err;
    EXPECT_TRUE(testing::parse_json(l, x, err)) << err << ": " << l;
    v.push_back(std::move(x));
  }
  return v;
}

TEST(MonitorProcess, EchoJsonPrintsOneObjectPerSampleWithTheIdlFieldNames) {
  const int domain = test_domain(21);
  const std::string dir = temp_dir("echo");
  Child echo;
  ASSERT_TRUE(echo.start(monitor(domain, {"echo", "dtr/ft/wrench", "--json", "--count", "3", "--timeout", "30"}),
                         dir + "/echo.out", dir + "/echo.err"));
  Child pub;
  ASSERT_TRUE(pub.start(publisher(domain, "dtr/ft/wrench", 200, 50), dir + "/pub.out", dir + "/pub.err"));
  ASSERT_EQ(echo.wait(40), 0) << echo.err();
  const auto v = json_lines(echo.out());
  ASSERT_EQ(v.size(), 3u) << echo.out();
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::uint64_t seq = v[k].find("header.seq")->as_uint();
    msg::Wrench w;
    fill(w, static_cast<std::uint32_t>(seq));
    EXPECT_EQ(v[k].find("header.stamp_ns")->as_int(), w.header().stamp_ns());
    EXPECT_EQ(v[k].find("header.source")->as_string(), "dtr-test-publisher");
    EXPECT_EQ(v[k].find("frame_id")->as_string(), w.frame_id().to_string());
    ASSERT_EQ(v[k].find("force")->items().size(), 3u);  // arrays as arrays
    EXPECT_EQ(v[k].find("force[1]")->as_double(), w.force()[1]);
    EXPECT_EQ(v[k].find("fault")->as_bool(), w.fault());
    ASSERT_EQ(v[k].fields().size(), 7u);
    EXPECT_EQ(v[k].fields()[0].first, "header");  // nested struct as an object, IDL order
    EXPECT_EQ(v[k].find("header")->kind(), Value::Kind::object);
  }
  pub.signal(SIGINT);
  pub.wait(10);
}

TEST(MonitorProcess, EchoWithoutWritersExitsNonZeroAfterTheTimeout) {
  const int domain = test_domain(22);
  const std::string dir = temp_dir("echo-none");
  std::string out, err;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run(monitor(domain, {"echo", "dtr/coach/gains", "--json", "--timeout", "1"}), dir, 30, &out, &err), 1);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 10.0);
  EXPECT_EQ(out, "");
  EXPECT_NE(err.find("no sample on dtr/coach/gains within 1 s"), std::string::npos) << err;
}

TEST(MonitorProcess, EchoFieldAndLatchedHistory) {
  const int domain = test_domain(23);
  const std::string dir = temp_dir("echo-field");
  // A latched topic: the newest sample is delivered to a late reader.
  Child pub;
  ASSERT_TRUE(pub.start(publisher(domain, "dtr/coach/gains", 5, 50, 0, 30), dir + "/pub.out", dir + "/pub.err"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::string out, err;
  EXPECT_EQ(run(monitor(domain, {"echo", "dtr/coach/gains", "--once", "--field", "kd", "--timeout", "20"}), dir, 30,
                &out, &err),
            0)
      << err;
  EXPECT_EQ(out.rfind("[", 0), 0u) << out;  // the kd array
  EXPECT_NE(out.find("---"), std::string::npos) << out;
  EXPECT_EQ(run(monitor(domain, {"echo", "dtr/coach/gains", "--once", "--field", "nope", "--timeout", "20"}), dir, 30,
                &out, &err),
            2);
  EXPECT_NE(err.find("has no field 'nope'"), std::string::npos) << err;
  pub.signal(SIGINT);
  pub.wait(10);
}

TEST(MonitorProcess, ListShowsParticipantsTopicsQosAndMismatches) {
  const int domain = test_domain(24);
  const std::string dir = temp_dir("list");
  Child pub;
  ASSERT_TRUE(pub.start(publisher(domain, "dtr/ft/wrench", 400, 50, 0), dir + "/pub.out", dir + "/pub.err"));
  // A reader whose requested deadline (1 ms) the writer (5 ms) cannot offer.
  DdsOptions o;
  o.domain = domain;
  o.qos_file = loopback_qos();
  o.name = "strict-reader";
  Participant p(o);
  auto reader = p.make_reader<msg::Wrench>("dtr/ft/wrench", "dtr_stream_5ms");
  eprosima::fastdds::dds::DataReaderQos q = reader.raw()->get_qos();
  q.deadline().period = eprosima::fastrtps::Duration_t(0, 1000000);
  ASSERT_EQ(reader.raw()->set_qos(q), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  std::string out, err;
  ASSERT_EQ(run(monitor(domain, {"list", "--json", "--wait", "2"}), dir, 30, &out, &err), 0) << err;
  Value v;
  std::string perr;
  ASSERT_TRUE(testing::parse_json(out, v, perr)) << perr << out;
  bool publisher_seen = false;
  for (const auto& p : v.find("participants")->items()) {
    if (p.find("name")->as_string() == "dtr-test-publisher") publisher_seen = true;
  }
  EXPECT_TRUE(publisher_seen) << out;
  const Value* wrench = nullptr;
  for (const auto& t : v.find("topics")->items()) {
    if (t.find("topic")->as_string() == "dtr/ft/wrench") wrench = &t;
  }
  ASSERT_NE(wrench, nullptr) << out;
  EXPECT_EQ(wrench->find("types[0]")->as_string(), "dtr::msg::Wrench");
  ASSERT_EQ(wrench->find("writers")->items().size(), 1u);
  EXPECT_EQ(wrench->find("writers[0].qos.deadline_ns")->as_string(), "5000000");
  EXPECT_EQ(wrench->find("writers[0].qos.reliability")->as_string(), "best_effort");
  ASSERT_EQ(wrench->find("mismatches")->items().size(), 1u) << out;
  EXPECT_NE(wrench->find("mismatches[0]")->as_string().find("writer deadline 5 ms > reader 1 ms"), std::string::npos);
  ASSERT_EQ(run(monitor(domain, {"list", "--wait", "1.5"}), dir, 30, &out, &err), 0) << err;
  EXPECT_NE(out.find("dtr/ft/wrench  [dtr::msg::Wrench]  1 writer(s), 1 reader(s)"), std::string::npos) << out;
  EXPECT_NE(out.find("MISMATCH writer dtr-test-publisher -> reader strict-reader"), std::string::npos) << out;
  pub.signal(SIGINT);
  pub.wait(10);
}

TEST(MonitorProcess, HzMeasuresTheRateAndBwTheBandwidth) {
  const int domain = test_domain(25);
  const std::string dir = temp_dir("hz");
  Child pub;
  ASSERT_TRUE(pub.start(publisher(domain, "dtr/ft/wrench", 1500, 200, 0), dir + "/pub.out", dir + "/pub.err"));
  std::string out, err;
  ASSERT_EQ(run(monitor(domain, {"hz", "dtr/ft/wrench", "--json", "--duration", "3.5"}), dir, 30, &out, &err), 0) << err;
  const auto v = json_lines(out);
  ASSERT_GE(v.size(), 2u) << out;
  const Value& last = v.back();
  EXPECT_GT(last.find("total")->as_uint(), 200u) << out;
  EXPECT_NEAR(last.find("rate_hz")->as_double(), 200.0, 40.0) << out;
  EXPECT_GT(last.find("period_max_s")->as_double(), last.find("period_min_s")->as_double());
  ASSERT_EQ(run(monitor(domain, {"bw", "dtr/ft/wrench", "--duration", "2.5"}), dir, 30, &out, &err), 0) << err;
  EXPECT_NE(out.find("dtr/ft/wrench: "), std::string::npos) << out;
  EXPECT_NE(out.find("kB/s"), std::string::npos) << out;
  pub.signal(SIGINT);
  pub.wait(10);
}

TEST(MonitorProcess, HealthJsonListsTheReportingComponents) {
  const int domain = test_domain(26);
  const std::string dir = temp_dir("health");
  Child pub;
  ASSERT_TRUE(pub.start(publisher(domain, "dtr/health", 40, 10, 0), dir + "/pub.out", dir + "/pub.err"));
  std::string out, err;
  ASSERT_EQ(run(monitor(domain, {"health", "--json", "--duration", "2.5"}), dir, 30, &out, &err), 0) << err;
  const auto v = json_lines(out);
  ASSERT_GE(v.size(), 2u) << out;
  const Value& last = v.back();
  ASSERT_GE(last.find("components")->items().size(), 1u) << out;
  msg::Health h;
  fill(h, 1);
  EXPECT_EQ(last.find("components[0].component")->as_string(), h.component_name().to_string()) << out;
  EXPECT_TRUE(last.find("components[0].alive")->as_bool());
  ASSERT_EQ(run(monitor(domain, {"health", "--once"}), dir, 30, &out, &err), 0) << err;
  EXPECT_NE(out.find("COMPONENT"), std::string::npos) << out;
  pub.signal(SIGINT);
  pub.wait(10);
}

TEST(MonitorProcess, HelpAndUsageErrors) {
  const std::string dir = temp_dir("monitor-cli");
  std::string out, err;
  for (const char* tool : {"dtr-monitor", "dtr-record", "dtr-replay"}) {
    EXPECT_EQ(run({bin(tool), "--help"}, dir, 30, &out, &err), 0) << tool;
    EXPECT_NE(out.find("--domain"), std::string::npos) << tool;
    EXPECT_NE(out.find("--qos"), std::string::npos) << tool;
    EXPECT_NE(out.find("--log-level"), std::string::npos) << tool;
  }
  EXPECT_EQ(run({bin("dtr-monitor"), "echo"}, dir, 30, &out, &err), 2);
  EXPECT_EQ(run({bin("dtr-monitor"), "--domain", "999", "list"}, dir, 30, &out, &err), 2);
  EXPECT_EQ(run({bin("dtr-monitor"), "echo", "x/y", "--timeout", "0.5"}, dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("not in the topic table"), std::string::npos) << err;
}

// The operator's stop and reset from a terminal (docs/safety.md): with no reader, exit 1 and
// say why; with one (a component's reader and its StopLatch, in this process), exit 0 once
// delivered, the request comes from the operator's identity, and the latch stops and resets.
TEST(MonitorProcess, StopAndResetAsTheOperator) {
  const int domain = test_domain(27);
  const std::string dir = temp_dir("stop");
  std::string out, err;
  ASSERT_EQ(run(monitor(domain, {"stop", "--timeout", "1"}), dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("stop not delivered: no reader of dtr/safety/operator"), std::string::npos) << err;

  DdsOptions o;
  o.domain = domain;
  o.qos_file = loopback_qos();
  o.name = identity::kAdmittance;
  Participant p(o);
  Reader<msg::StopRequest> r = p.make_reader<msg::StopRequest>(topics::kOperatorStop);
  StopLatch latch(identity::kAdmittance);
  latch.raise_event(msg::STOP_STALE_INPUT, "own stop, cause gone", 0);
  // The component's loop: takes what arrives, as every component does each cycle (with
  // shared-memory data sharing, Fast DDS acknowledges a sample once the reader took it).
  std::mutex m;
  std::vector<msg::StopRequest> got;
  std::atomic<bool> done{false};
  std::thread loop([&] {
    msg::StopRequest x;
    while (!done) {
      {
        std::lock_guard<std::mutex> l(m);
        while (r.take(x)) {
          got.push_back(x);
          latch.on_request(x, 0);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done = true;
      t.join();
    }
  } join{done, loop};
  auto take_all = [&](std::vector<msg::StopRequest>&) { std::this_thread::sleep_for(std::chrono::milliseconds(20)); };
  std::unique_lock<std::mutex> lock(m, std::defer_lock);
  ASSERT_EQ(run(monitor(domain, {"stop", "--detail", "teacher pressed stop"}), dir, 30, &out, &err), 0) << err;
  EXPECT_NE(out.find("stop delivered to 1 reader(s)"), std::string::npos) << out;
  take_all(got);  // acknowledged: the component has it
  lock.lock();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header().source().to_string(), "operator");
  EXPECT_EQ(got[0].command(), msg::STOP_CMD_STOP);
  EXPECT_EQ(got[0].reason(), msg::STOP_OPERATOR);
  EXPECT_EQ(got[0].detail().to_string(), "teacher pressed stop");
  EXPECT_TRUE(latch.external_active());
  EXPECT_STREQ(latch.reason_source(), "admittance");  // own stop first, then the operator's

  lock.unlock();
  ASSERT_EQ(run(monitor(domain, {"reset"}), dir, 30, &out, &err), 0) << err;
  take_all(got);
  lock.lock();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].header().source().to_string(), "operator");
  EXPECT_EQ(got[1].command(), msg::STOP_CMD_RESET);
  EXPECT_FALSE(latch.active());  // own stop released, operator's request cleared
  EXPECT_EQ(latch.resets(), 1u);
  lock.unlock();

  EXPECT_EQ(run(monitor(domain, {"stop", "--detail", std::string(200, 'x')}), dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("at most 127"), std::string::npos) << err;
}

// Fast DDS statistics (for eProsima's Fast DDS Monitor): a participant made from our profile
// (as every executable makes it) announces the statistics DataWriters; another participant
// discovers them by their topic names. Both shipped profiles carry the property.
TEST(MonitorStatistics, OurParticipantsAnnounceTheFastDdsStatisticsWriters) {
  namespace fdds = eprosima::fastdds::dds;
  struct Listener : fdds::DomainParticipantListener {
    std::mutex m;
    std::set<std::string> topics;
    void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& i) override {
      std::lock_guard<std::mutex> g(m);
      topics.insert(i.info.topicName().to_string());
    }
  } listener;
  const int domain = test_domain(27);
  DdsOptions o;
  o.domain = domain;
  o.qos_file = loopback_qos();
  o.name = "statistics-test";
  Participant ours(o);  // loads the profiles
  fdds::DomainParticipantQos q;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile("dtr_participant", q),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const std::string* value = nullptr;
  for (const auto& p : q.properties().properties()) {
    if (p.name() == "fastdds.statistics") value = &p.value();
  }
  ASSERT_NE(value, nullptr) << "config/qos/loopback.xml: no fastdds.statistics property";
  q.properties().properties().clear();  // the observer itself publishes no statistics
  fdds::DomainParticipant* observer =
      fdds::DomainParticipantFactory::get_instance()->create_participant(domain, q, &listener);
  ASSERT_NE(observer, nullptr);
  std::set<std::string> seen;
  for (int i = 0; i < 100 && !(seen.count("_fastdds_statistics_discovered_entity") &&
                                seen.count("_fastdds_statistics_physical_data"));
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::lock_guard<std::mutex> g(listener.m);
    seen = listener.topics;
  }
  observer->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(observer);
  for (const char* t : {"_fastdds_statistics_discovered_entity", "_fastdds_statistics_physical_data"}) {
    EXPECT_TRUE(seen.count(t)) << t << " not announced; " << seen.size() << " topic(s) seen";
  }
  // Left out on purpose: the per-sample latencies (1 kHz streams) and the packet/count topics
  // written from Fast DDS's send path (they deadlocked participant deletion).
  for (const char* t : {"_fastdds_statistics_history2history_latency", "_fastdds_statistics_rtps_sent",
                        "_fastdds_statistics_edp_packets", "_fastdds_statistics_pdp_packets"}) {
    EXPECT_FALSE(seen.count(t)) << t;
  }
  // The robot profile: the same property (its participant needs the board's address).
  std::ifstream f(std::string(DTR_CONFIG_DIR) + "/qos/robot.xml");
  std::stringstream b;
  b << f.rdbuf();
  EXPECT_NE(b.str().find("<name>fastdds.statistics</name>"), std::string::npos);
  EXPECT_NE(b.str().find("<value>DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC</value>"), std::string::npos);
}

}  // namespace
}  // namespace dtr::testing
