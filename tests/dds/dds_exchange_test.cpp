// Two separate processes exchange 1000 samples of every IDL type over the loopback
// profile, each topic with its intended QoS profile; both sides count and compare.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "dds_exchange.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr::testing {
namespace {

using ::testing::HasSubstr;
namespace fdds = eprosima::fastdds::dds;

constexpr std::uint32_t kCount = 1000;

// A reserved domain per salt (dtr/testing/test_domain.hpp); DTR_TEST_DOMAIN=D: D + salt.
int test_domain(int salt = 0) { return dtr::testing::test_domain(salt); }
std::string qos_file() { return std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml"; }

struct Child {
  pid_t pid = -1;
  int out_fd = -1;
};

Child spawn_peer(int domain) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  const std::string path = std::string(DTR_TEST_BIN_DIR) + "/dds_peer";
  const std::string d = std::to_string(domain), n = std::to_string(kCount), q = qos_file();
  char* argv[] = {const_cast<char*>(path.c_str()), const_cast<char*>(d.c_str()),
                  const_cast<char*>(n.c_str()), const_cast<char*>(q.c_str()), nullptr};
  Child c;
  EXPECT_EQ(posix_spawn(&c.pid, path.c_str(), &actions, nullptr, argv, environ), 0) << path;
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  c.out_fd = fds[0];
  return c;
}

std::string read_all(int fd) {
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(fd);
  return out;
}

TEST(DdsExchange, ThousandSamplesOfEveryTypeBetweenTwoProcesses) {
  const int domain = test_domain();
  Child peer = spawn_peer(domain);
  ASSERT_GT(peer.pid, 0);
  std::map<std::string, ExchangeResult> results;
  {
    DdsOptions o;
    o.domain = domain;
    o.qos_file = qos_file();
    o.name = "dds_exchange_test";
    Participant p(o);
    results["dtr/ft/wrench"] = publish_and_confirm<msg::Wrench>(p, topics::kWrench, kCount);
    results["dtr/joints/state"] = publish_and_confirm<msg::JointState>(p, topics::kJointState, kCount);
    results["dtr/joints/command"] =
        publish_and_confirm<msg::JointCommand>(p, topics::kJointCommand, kCount);
    results["dtr/laser/scan"] = publish_and_confirm<msg::LaserScan>(p, topics::kLaserScan, kCount);
    results["dtr/legs"] = publish_and_confirm<msg::LegTracks>(p, topics::kLegTracks, kCount);
    results["dtr/couple/state"] =
        publish_and_confirm<msg::CoupleState>(p, topics::kCoupleState, kCount);
    results["dtr/lesson/figure"] =
        publish_and_confirm<msg::FigureEvent>(p, topics::kFigureEvent, kCount);
    results["dtr/coach/gains"] = publish_and_confirm<msg::AdmittanceGains>(p, topics::kGains, kCount);
    results["dtr/coach/feedback"] =
        publish_and_confirm<msg::CoachFeedback>(p, topics::kFeedback, kCount);
    results["dtr/safety/stop"] = publish_and_confirm<msg::StopRequest>(p, topics::kStop, kCount);
    results["dtr/health"] = publish_and_confirm<msg::Health>(p, topics::kHealth, kCount);
    results["dtr/sim/truth"] =
        publish_and_confirm<msg::SimGroundTruth>(p, topics::kSimTruth, kCount);
    results["dtr/admittance/inputs"] =
        publish_and_confirm<msg::AdmittanceStepInputs>(p, topics::kAdmittanceInputs, kCount);
    results["dtr/coach/inputs"] = publish_and_confirm<msg::CoachStepInput>(p, topics::kCoachInputs, kCount);
  }
  const std::string out = read_all(peer.out_fd);
  int status = 0;
  ASSERT_EQ(waitpid(peer.pid, &status, 0), peer.pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  for (const auto& spec : topics::kAll) {
    const auto& r = results[spec.name];
    EXPECT_EQ(r.confirmed, kCount) << spec.name;
    EXPECT_EQ(r.bad, 0u) << spec.name;
    // The peer saw every sample, intact.
    EXPECT_THAT(out, HasSubstr(std::string(spec.name) + " distinct=1000 bad=0")) << out;
    std::printf("%-20s confirmed=%u resent=%u\n", spec.name, r.confirmed, r.resent);
  }
  // No assertion on resends: on a loaded machine an echo can take longer than the 100 ms
  // the publisher waits, even on a reliable topic (timing, not loss); every sample was
  // still confirmed intact on both sides above.
}

// The profiles give each topic the QoS SYSTEM.md section 3 asks for (table restated here
// independently of topics.hpp).
struct ExpectedQos {
  const char* topic;
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  int depth;            // writer history depth (KEEP_LAST)
  double deadline_s;    // 0 = none
};

TEST(DdsQos, EveryTopicHasItsIntendedQos) {
  const ExpectedQos expected[] = {
      {"dtr/ft/wrench", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 0.005},
      {"dtr/joints/state", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 0.02},
      {"dtr/joints/command", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 0.005},
      {"dtr/laser/scan", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 4, 0},
      {"dtr/legs", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 0.1},
      {"dtr/couple/state", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 4, 0},
      {"dtr/lesson/figure", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 32, 0},
      {"dtr/coach/gains", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 8, 0},
      {"dtr/coach/feedback", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 8, 0},
      {"dtr/safety/stop", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1, 0},
      {"dtr/health", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 0},
      {"dtr/sim/truth", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 4, 0},
      {"dtr/admittance/inputs", fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1000, 0},
      {"dtr/coach/inputs", fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1000, 0},
  };
  DdsOptions o;
  o.domain = test_domain(1);
  o.qos_file = qos_file();
  Participant p(o);
  for (const auto& e : expected) {
    const topics::TopicSpec* spec = nullptr;
    for (const auto& s : topics::kAll) {
      if (std::string(s.name) == e.topic) spec = &s;
    }
    ASSERT_NE(spec, nullptr) << e.topic;
    fdds::DataWriterQos wq;
    auto w = p.make_writer<msg::Health>(std::string("qos_probe/") + e.topic, spec->profile);
    wq = w.raw()->get_qos();
    EXPECT_EQ(wq.reliability().kind, e.reliability) << e.topic;
    EXPECT_EQ(wq.durability().kind, e.durability) << e.topic;
    EXPECT_EQ(wq.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << e.topic;
    EXPECT_EQ(wq.history().depth, e.depth) << e.topic;
    if (e.deadline_s > 0) {
      EXPECT_NEAR(wq.deadline().period.to_ns() * 1e-9, e.deadline_s, 1e-9) << e.topic;
    } else {
      EXPECT_TRUE(wq.deadline().period == eprosima::fastrtps::c_TimeInfinite) << e.topic;
    }
  }
}

TEST(DdsErrors, MissingProfileAndMissingFileAreNamed) {
  DdsOptions o;
  o.domain = test_domain(2);
  o.qos_file = "/nonexistent/qos.xml";
  try {
    Participant p(o);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/qos.xml"));
  }
  o.qos_file = qos_file();
  o.participant_profile = "no_such_profile";
  try {
    Participant p(o);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_profile"));
  }
  o.participant_profile = "dtr_participant";
  Participant p(o);
  try {
    p.make_writer<msg::Wrench>("dtr/ft/wrench", "no_such_writer_profile");
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_writer_profile"));
    EXPECT_THAT(e.what(), HasSubstr("dtr/ft/wrench"));
  }
}

TEST(DdsValidation, InvalidSamplesAreNotWritten) {
  DdsOptions o;
  o.domain = test_domain(3);
  o.qos_file = qos_file();
  Participant p(o);
  auto w = p.make_writer<msg::CoachFeedback>(topics::kFeedback);
  msg::CoachFeedback f;
  fill(f, 3);
  f.online_zone(9);  // not a zone
  EXPECT_THAT(w.write(f), HasSubstr("online_zone"));
  fill(f, 3);
  f.error(std::nan(""));
  EXPECT_THAT(w.write(f), HasSubstr("error"));
  fill(f, 3);
  f.accuracy(1.5);
  EXPECT_THAT(w.write(f), HasSubstr("accuracy"));
  fill(f, 3);
  EXPECT_EQ(w.write(f), nullptr);
  EXPECT_EQ(w.counters().rejected.load(), 3u);
  EXPECT_EQ(w.counters().samples.load(), 1u);

  auto ws = p.make_writer<msg::LaserScan>(topics::kLaserScan);
  msg::LaserScan s;
  fill(s, 1);
  s.ranges().resize(1082);
  EXPECT_THAT(ws.write(s), HasSubstr("1081"));
}

// The *_nodeadline reader profiles: the same QoS as their stream profile without the
// requested deadline (no Fast DDS deadline timer re-armed per sample); they match the
// writers, which keep offering theirs.
TEST(DdsQos, NoDeadlineReaderProfilesDifferOnlyInTheDeadlineAndMatch) {
  using namespace std::chrono_literals;
  DdsOptions o;
  o.domain = test_domain() + 4;
  o.qos_file = qos_file();
  Participant p(o);
  const std::pair<const char*, std::int64_t> streams[] = {
      {"dtr_stream_5ms", 5000000}, {"dtr_stream_20ms", 20000000}, {"dtr_stream_100ms", 100000000}};
  for (const auto& [profile, period] : streams) {
    const std::string topic = std::string("nodeadline_probe/") + profile;
    auto w = p.make_writer<msg::Wrench>(topic, profile);
    auto with = p.make_reader<msg::Wrench>(topic, profile);
    auto without = p.make_reader<msg::Wrench>(topic, std::string(profile) + "_nodeadline");
    const fdds::DataReaderQos a = with.raw()->get_qos(), b = without.raw()->get_qos();
    EXPECT_EQ(a.deadline().period.to_ns(), period) << profile;
    EXPECT_TRUE(b.deadline().period == eprosima::fastrtps::c_TimeInfinite) << profile;
    EXPECT_EQ(a.reliability().kind, b.reliability().kind) << profile;
    EXPECT_EQ(a.durability().kind, b.durability().kind) << profile;
    EXPECT_EQ(a.history().kind, b.history().kind) << profile;
    EXPECT_EQ(a.history().depth, b.history().depth) << profile;
    EXPECT_EQ(w.raw()->get_qos().deadline().period.to_ns(), period) << profile;
    EXPECT_TRUE(without.wait_for_writers(1, 10s)) << profile;
    EXPECT_TRUE(w.wait_for_readers(2, 10s)) << profile;
    EXPECT_EQ(w.counters().incompatible_qos.load(), 0u) << profile;
  }
}

}  // namespace
}  // namespace dtr::testing
