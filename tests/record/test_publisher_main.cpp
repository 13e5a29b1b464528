// dtr_test_publisher: publishes the deterministic samples of tests/dds/dds_samples.hpp
// (sample i of every type; header.seq from the writer) on our topics, for the tests and
// benchmarks of dtr-monitor, dtr-record and dtr-replay.
//   dtr_test_publisher --domain D [--qos F] [--topics t1,t2|all] [--count N] [--rate HZ]
//                      [--wait-readers K] [--wait S] [--linger S] [--name NAME]
// Every topic gets samples 1..N at HZ per topic (0 = as fast as possible), after up to
// --wait seconds for K readers per topic. Prints "TOPIC N" per topic when done.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "dds_samples.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/periodic_loop.hpp"

using namespace dtr;

namespace {

struct Channel {
  std::string topic;
  std::function<bool(std::uint32_t)> publish;
  std::function<std::size_t()> matched;
};

template <typename T>
Channel channel(Participant& p, const topics::TopicSpec& spec) {
  auto w = std::make_shared<Writer<T>>(p.make_writer<T>(spec));
  auto sample = std::make_shared<T>();
  Channel c;
  c.topic = spec.name;
  c.publish = [w, sample](std::uint32_t i) {
    dtr::testing::fill(*sample, i);
    return w->write(*sample) == nullptr;
  };
  c.matched = [w] { return w->matched(); };
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dtr_test_publisher", "dtr_test_publisher"};
  DdsOptions o;
  o.name = "dtr-test-publisher";
  std::vector<std::string> topics{"all"};
  std::uint32_t count = 100;
  double rate = 100.0;
  std::size_t wait_readers = 0;
  double wait_s = 5.0;
  double linger_s = 0.5;
  app.add_option("--domain", o.domain);
  app.add_option("--qos", o.qos_file);
  app.add_option("--name", o.name);
  app.add_option("--topics", topics)->delimiter(',');
  app.add_option("--count", count);
  app.add_option("--rate", rate);
  app.add_option("--wait-readers", wait_readers);
  app.add_option("--wait", wait_s);
  app.add_option("--linger", linger_s);
  CLI11_PARSE(app, argc, argv);
  StopSignal::install();
  try {
    Participant p(o);
    std::vector<Channel> all;
    all.push_back(channel<msg::Wrench>(p, topics::kWrench));
    all.push_back(channel<msg::JointState>(p, topics::kJointState));
    all.push_back(channel<msg::JointCommand>(p, topics::kJointCommand));
    all.push_back(channel<msg::LaserScan>(p, topics::kLaserScan));
    all.push_back(channel<msg::LegTracks>(p, topics::kLegTracks));
    all.push_back(channel<msg::CoupleState>(p, topics::kCoupleState));
    all.push_back(channel<msg::FigureEvent>(p, topics::kFigureEvent));
    all.push_back(channel<msg::AdmittanceGains>(p, topics::kGains));
    all.push_back(channel<msg::CoachFeedback>(p, topics::kFeedback));
    all.push_back(channel<msg::StopRequest>(p, topics::kStop));
    all.push_back(channel<msg::Health>(p, topics::kHealth));
    all.push_back(channel<msg::SimGroundTruth>(p, topics::kSimTruth));
    all.push_back(channel<msg::AdmittanceStepInputs>(p, topics::kAdmittanceInputs));
    all.push_back(channel<msg::CoachStepInput>(p, topics::kCoachInputs));
    std::vector<Channel*> use;
    for (auto& c : all) {
      for (const auto& t : topics) {
        if (t == "all" || t == c.topic) {
          use.push_back(&c);
          break;
        }
      }
    }
    if (use.empty()) {
      std::fprintf(stderr, "dtr_test_publisher: no such topic\n");
      return 2;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (wait_readers > 0 && std::chrono::steady_clock::now() < until && !StopSignal::requested()) {
      bool ok = true;
      for (auto* c : use) ok = ok && c->matched() >= wait_readers;
      if (ok) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // endpoint discovery settles
    std::vector<std::uint32_t> failed(use.size(), 0);
    PeriodicLoop loop(rate > 0 ? 1.0 / rate : 1.0);
    for (std::uint32_t i = 1; i <= count && !StopSignal::requested(); ++i) {
      for (std::size_t k = 0; k < use.size(); ++k) {
        if (!use[k]->publish(i)) ++failed[k];
      }
      if (rate > 0) loop.wait_next();
    }
    const auto linger_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
    while (std::chrono::steady_clock::now() < linger_end && !StopSignal::requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (std::size_t k = 0; k < use.size(); ++k) {
      std::printf("%s %u%s\n", use[k]->topic.c_str(), count - failed[k], failed[k] ? " (write failures)" : "");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr_test_publisher: error: %s\n", e.what());
    return 1;
  }
}
