// End to end: the emulated Net F/T (SimFtServer, in this process, on 127.0.0.1) + the real
// dtr-ft-sensor process + DDS readers and a joint-state writer in this test. Every fault
// path (missing joint state, status word, saturation, malformed datagrams, timeout,
// sensor power cycle, non-finite after processing) must flag the wrench and publish a stop
// request, then clear when the sensor is healthy again; sequence gaps are counted exactly;
// a stalled driver publishes the newest record, not the queue; SIGUSR1 tares; SIGTERM stops
// the stream and exits 0. Plus the start-up errors and --help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dtr/common/dds.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/ft_sensor/gravity_compensator.hpp"
#include "dtr/ft_sensor/wrench_transform.hpp"
#include "dtr/sim_ft/sim_ft_server.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr::ft {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

int test_domain() { return dtr::testing::test_domain(); }
std::string qos_file() { return std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml"; }
std::string binary() { return std::string(DTR_BIN_DIR) + "/dtr-ft-sensor"; }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// config/ft_sensor.yaml with `key: value` replacements (first occurrence of each key).
std::string write_config(const std::vector<std::pair<std::string, std::string>>& changes,
                         const std::string& name) {
  std::string text = read_file(std::string(DTR_CONFIG_DIR) + "/ft_sensor.yaml");
  for (const auto& [key, value] : changes) {
    const std::regex re("(\\n\\s*" + key + ":)[^\\n#]*");
    EXPECT_TRUE(std::regex_search(text, re)) << key;
    text = std::regex_replace(text, re, "$1 " + value + " ", std::regex_constants::format_first_only);
  }
  const std::string path =
      ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// A free port number (bound, then released).
std::uint16_t closed_port(int type) {
  const int fd = ::socket(AF_INET, type, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

class Process {
 public:
  explicit Process(const std::vector<std::string>& args) {
    int err[2], out[2];
    EXPECT_EQ(pipe(err), 0);
    EXPECT_EQ(pipe(out), 0);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, err[1], 2);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, err[0]);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<char*> argv;
    const std::string bin = binary();
    argv.push_back(const_cast<char*>(bin.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, bin.c_str(), &fa, nullptr, argv.data(), environ) != 0) {
      ADD_FAILURE() << "cannot start " << bin;
      pid_ = -1;
    }
    posix_spawn_file_actions_destroy(&fa);
    close(err[1]);
    close(out[1]);
    err_fd_ = err[0];
    out_fd_ = out[0];
  }
  ~Process() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(err_fd_);
    close(out_fd_);
  }
  pid_t pid() const { return pid_; }
  void signal(int sig) {
    // Never kill(-1, ...) or kill(0, ...): that would hit every process we may signal.
    if (pid_ > 0 && !exited_) kill(pid_, sig);
  }
  // Exit status, or -1 if it did not exit in time (then killed).
  int wait(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return -1;
    if (exited_) return status_;
    const auto until = Clock::now() + timeout;
    int status = 0;
    while (Clock::now() < until) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return status_;
      }
      std::this_thread::sleep_for(5ms);
    }
    return -1;
  }
  std::string stderr_text() { return drain(err_fd_); }
  std::string stdout_text() { return drain(out_fd_); }

 private:
  // What the process wrote so far (does not wait for it to exit).
  static std::string drain(int fd) {
    std::string s;
    char buf[4096];
    pollfd p{fd, POLLIN, 0};
    while (poll(&p, 1, 50) > 0) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      s.append(buf, static_cast<std::size_t>(n));
    }
    return s;
  }
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
  int err_fd_ = -1;
  int out_fd_ = -1;
};

double counter(const msg::Health& h, const std::string& name) {
  for (const auto& c : h.counters()) {
    if (c.name().to_string() == name) return c.value();
  }
  ADD_FAILURE() << "no health counter " << name;
  return -1;
}

const RobotModel& model() {
  static const RobotModel m = RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  return m;
}

// The test's DDS side: readers of the driver's topics and a joint-state publisher, pumped
// from the test thread.
class Bus {
 public:
  explicit Bus(int domain) : participant_(options(domain)) {
    wrench_ = participant_.make_reader<msg::Wrench>(topics::kWrench.name, "dtr_stream");
    stop_ = participant_.make_reader<msg::StopRequest>(topics::kStop);
    health_ = participant_.make_reader<msg::Health>(topics::kHealth);
    joints_ = participant_.make_writer<msg::JointState>(topics::kJointState);
  }
  static DdsOptions options(int domain) {
    DdsOptions o;
    o.domain = domain;
    o.qos_file = qos_file();
    o.name = "ft_sensor_e2e_test";
    return o;
  }

  void publish_joints(bool on) { publish_joints_ = on; }
  void set_q(const JointPositions& q) { q_ = q; }

  void pump() {
    msg::Wrench w;
    while (wrench_.take(w)) wrenches.push_back(w);
    msg::StopRequest s;
    while (stop_.take(s)) stops.push_back(s);
    msg::Health h;
    while (health_.take(h)) {
      if (h.component_name().to_string() == "ft_sensor") last_health = h, ++health_count;
    }
    if (publish_joints_ && Clock::now() >= next_joints_) {
      next_joints_ = Clock::now() + 10ms;
      msg::JointState js;
      js.header().stamp_ns(wall_time_ns());
      std::array<double, 7> p{};
      for (std::size_t i = 0; i < 7; ++i) p[i] = q_[i];
      js.position(p);
      joints_.write(js);
    }
  }
  // Pumps until pred() or the timeout; returns pred().
  bool until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      pump();
      if (pred()) return true;
      std::this_thread::sleep_for(1ms);
    }
    pump();
    return pred();
  }
  void run_for(std::chrono::milliseconds d) {
    until([] { return false; }, d);
  }
  // A fresh health sample (published after this call).
  msg::Health fresh_health() {
    const std::uint64_t n = health_count;
    EXPECT_TRUE(until([&] { return health_count >= n + 2; }, 3s)) << "no health";
    return last_health;
  }
  // Stop requests received since index `from` that match.
  const msg::StopRequest* stop_since(std::size_t from, bool active) const {
    for (std::size_t i = from; i < stops.size(); ++i) {
      if ((stops[i].command() == msg::STOP_CMD_STOP) == active) return &stops[i];
    }
    return nullptr;
  }

  std::vector<msg::Wrench> wrenches;
  std::vector<msg::StopRequest> stops;
  msg::Health last_health;
  std::uint64_t health_count = 0;

 private:
  Participant participant_;
  Reader<msg::Wrench> wrench_;
  Reader<msg::StopRequest> stop_;
  Reader<msg::Health> health_;
  Writer<msg::JointState> joints_;
  bool publish_joints_ = false;
  JointPositions q_{};
  Clock::time_point next_joints_{};
};

std::array<double, 6> to_array(const Wrench6& w) {
  return {w[0], w[1], w[2], w[3], w[4], w[5]};
}

class FtSensorEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ft::SimFtConfig sc = sim_ft::load_sim_ft_config(std::string(DTR_CONFIG_DIR) + "/sim_ft.yaml");
    sc.udp_port = 0;
    sc.tcp_port = 0;
    sim_ = std::make_unique<sim_ft::SimFtServer>(sc);
    q0_ = JointPositions{};
    q0_[kQ2] = 0.2;
    q0_[kQ4] = -0.1;
    const auto sensor = *model().frame_id("ft_sensor_link");
    load_ = GravityCompensator(model(), sensor, true, 0, Eigen::Vector3d::Zero(), 9.80665);
    to_base_ = WrenchTransform(model(), sensor, *model().frame_id("base_link"));
    contact_ << 25.0, -8.0, 3.0, 0.5, -0.4, 1.5;  // at the sensor, sensor frame
    sim_->set_wrench(to_array(load_.load(q0_) + contact_));
  }

  Wrench6 expected(const Wrench6& contact) const { return to_base_.apply(contact, q0_); }

  static bool near(const msg::Wrench& m, const Wrench6& want, double tol) {
    for (int i = 0; i < 3; ++i) {
      if (std::abs(m.force()[i] - want[i]) > tol || std::abs(m.torque()[i] - want[i + 3]) > tol) {
        return false;
      }
    }
    return true;
  }

  std::unique_ptr<sim_ft::SimFtServer> sim_;
  JointPositions q0_{};
  GravityCompensator load_;
  WrenchTransform to_base_;
  Wrench6 contact_;
};

TEST_F(FtSensorEndToEnd, FaultPathsRecoveryGapsDrainAndTare) {
  const std::string config = write_config(
      {{"connect_timeout_s", "15"}, {"stream_timeout_s", "0.25"}, {"restart_interval_s", "0.05"},
       {"tcp_port", std::to_string(sim_->tcp_port())}, {"recovery_records", "20"},
       {"at_startup", "false"}, {"urdf", std::string(DTR_CONFIG_DIR) + "/robot.urdf"},
       {"timeout_s", "2.0"},  // calibration.timeout_s (first timeout_s in the file)
       {"period_s", "0.1"}},
      "ft_e2e");
  // joint_state.timeout_s is the second timeout_s: patch it separately.
  {
    std::string text = read_file(config);
    text = std::regex_replace(text, std::regex("(joint_state:[\\s\\S]*?timeout_s:)[^\\n#]*"),
                              "$1 0.5 ");
    std::ofstream(config) << text;
  }
  const int domain = test_domain();
  Bus bus(domain);
  Process driver({"--config", config, "--sensor", "127.0.0.1:" + std::to_string(sim_->udp_port()),
                  "--domain", std::to_string(domain), "--qos", qos_file()});

  // 1. No joint state yet: flagged wrenches and a stale-input stop request.
  ASSERT_TRUE(bus.until([&] { return !bus.wrenches.empty() && bus.stop_since(0, true); }, 20s))
      << bus.wrenches.size() << " wrenches, " << bus.stops.size() << " stop requests, "
      << bus.health_count << " health samples; driver log:\n"
      << driver.stderr_text();
  EXPECT_TRUE(bus.wrenches.back().fault());
  EXPECT_EQ(bus.stop_since(0, true)->reason(), msg::STOP_STALE_INPUT);
  EXPECT_THAT(bus.stop_since(0, true)->detail().to_string(), HasSubstr("no joint state"));
  EXPECT_EQ(bus.stop_since(0, true)->header().source().to_string(), "ft_sensor");
  EXPECT_EQ(sim_->stats().calinfo_requests, 1u) << "calibration read over TCP";

  // 2. Joint state arrives: the stop is cleared and the wrench is the contact wrench in
  //    base_link, gravity removed.
  bus.set_q(q0_);
  bus.publish_joints(true);
  std::size_t mark = bus.stops.size();
  ASSERT_TRUE(bus.until([&] { return bus.stop_since(mark, false) != nullptr; }, 5s));
  ASSERT_TRUE(bus.until([&] { return !bus.wrenches.back().fault() && near(bus.wrenches.back(), expected(contact_), 1e-3); }, 5s))
      << "got Fx " << bus.wrenches.back().force()[0] << " want " << expected(contact_)[0];
  {
    const msg::Wrench& w = bus.wrenches.back();
    EXPECT_EQ(w.frame_id().to_string(), "base_link");
    EXPECT_EQ(w.sensor_status(), 0u);
    EXPECT_NEAR(static_cast<double>(w.header().stamp_ns()), static_cast<double>(wall_time_ns()), 1e9)
        << "source time = datagram arrival";
    EXPECT_GT(w.rdt_sequence(), 0u);
    EXPECT_GT(w.header().seq(), 0u);
  }
  bus.wrenches.clear();
  bus.run_for(100ms);
  ASSERT_GT(bus.wrenches.size(), 20u) << "~1 kHz";
  for (std::size_t i = 1; i < bus.wrenches.size(); ++i) {
    EXPECT_GT(bus.wrenches[i].rdt_sequence(), bus.wrenches[i - 1].rdt_sequence());
  }

  const auto fault_round = [&](const char* what, const std::function<void()>& inject,
                               const std::function<void()>& heal, const std::string& detail,
                               std::uint8_t reason) {
    SCOPED_TRACE(what);
    const std::size_t from = bus.stops.size();
    bus.wrenches.clear();
    inject();
    ASSERT_TRUE(bus.until([&] { return bus.stop_since(from, true) != nullptr; }, 5s));
    const msg::StopRequest stop = *bus.stop_since(from, true);
    EXPECT_EQ(stop.reason(), reason);
    EXPECT_THAT(stop.detail().to_string(), HasSubstr(detail));
    ASSERT_TRUE(bus.until([&] { return !bus.wrenches.empty() && bus.wrenches.back().fault(); }, 5s))
        << "the wrench carries the fault flag";
    heal();
    ASSERT_TRUE(bus.until([&] { return bus.stop_since(from, false) != nullptr; }, 10s))
        << "cleared when healthy";
    ASSERT_TRUE(bus.until([&] { return !bus.wrenches.back().fault(); }, 5s));
    EXPECT_TRUE(near(bus.wrenches.back(), expected(contact_), 1e-3));
  };

  // 3. Status word.
  fault_round("status", [&] { sim_->set_status(0x80000001u); }, [&] { sim_->set_status(0); },
              "status word 0x80000001", msg::STOP_SENSOR_FAULT);
  // 4. Saturation (Fx beyond its 660 N range).
  fault_round("saturation", [&] { sim_->set_saturated(0, true); },
              [&] { sim_->set_saturated(0, false); }, "Fx = 693.0 N saturated",
              msg::STOP_SENSOR_FAULT);

  // 5. Malformed: 2 in a row are counted and dropped; 3 in a row are a fault.
  {
    const double m0 = counter(bus.fresh_health(), "malformed");
    const std::size_t from = bus.stops.size();
    sim_->send_malformed(2);
    ASSERT_TRUE(bus.until([&] { return counter(bus.last_health, "malformed") >= m0 + 2; }, 3s));
    bus.run_for(150ms);
    EXPECT_EQ(counter(bus.last_health, "malformed"), m0 + 2);
    EXPECT_EQ(bus.stop_since(from, true), nullptr) << "below the limit: no fault";
  }
  fault_round("malformed", [&] { sim_->send_malformed(3); }, [] {},
              "3 malformed RDT datagrams in a row", msg::STOP_SENSOR_FAULT);

  // 5b. issue 18: one foreign datagram from the sensor's address ("NOT-RDT-HDR!" then 0xA5:
  //     sequence 0x4E4F542D, status word 0x48445221) is implausible: counted and dropped; no
  //     fault, no stop, no gap counted, no stream restart, the real stream goes on.
  {
    const msg::Health h0 = bus.fresh_health();
    const std::size_t from = bus.stops.size();
    const std::size_t wrenches0 = bus.wrenches.size();
    sim_->send_malformed(1, sim_ft::MalformedKind::kForeign);
    ASSERT_TRUE(bus.until([&] { return counter(bus.last_health, "implausible") >= counter(h0, "implausible") + 1; }, 3s))
        << driver.stderr_text();
    bus.run_for(150ms);
    const msg::Health h1 = bus.fresh_health();
    EXPECT_EQ(counter(h1, "implausible"), counter(h0, "implausible") + 1);
    EXPECT_EQ(counter(h1, "lost"), counter(h0, "lost"));
    EXPECT_EQ(counter(h1, "status_faults"), counter(h0, "status_faults"));
    EXPECT_EQ(counter(h1, "stream_restarts"), counter(h0, "stream_restarts"));
    EXPECT_EQ(counter(h1, "timeouts"), counter(h0, "timeouts"));
    EXPECT_EQ(bus.stop_since(from, true), nullptr);
    EXPECT_GT(bus.wrenches.size(), wrenches0 + 10) << "the real stream goes on";
    for (std::size_t i = wrenches0; i < bus.wrenches.size(); ++i) {
      EXPECT_FALSE(bus.wrenches[i].fault()) << i;
      EXPECT_NE(bus.wrenches[i].rdt_sequence(), 0x4E4F542Du);
    }
  }

  // 6. A short dropout: an exact gap, no fault.
  {
    const double lost0 = counter(bus.fresh_health(), "lost");
    const std::size_t from = bus.stops.size();
    sim_->drop_records(7);
    ASSERT_TRUE(bus.until([&] { return counter(bus.last_health, "lost") >= lost0 + 7; }, 3s));
    bus.run_for(250ms);
    EXPECT_EQ(counter(bus.last_health, "lost"), lost0 + 7);
    EXPECT_EQ(bus.stop_since(from, true), nullptr);
  }

  // 7. A dropout longer than the timeout: a fault, then the gap counted exactly.
  {
    const msg::Health h0 = bus.fresh_health();
    fault_round("timeout", [&] { sim_->drop_records(400); }, [] {}, "no RDT record",
                msg::STOP_SENSOR_FAULT);
    const msg::Health h1 = bus.fresh_health();
    EXPECT_EQ(counter(h1, "lost"), counter(h0, "lost") + 400);
    EXPECT_EQ(counter(h1, "timeouts"), counter(h0, "timeouts") + 1);
  }

  // 8. The sensor is power-cycled: the driver re-establishes the stream (new start
  //    request, a new stream from rdt_sequence 1).
  {
    const auto streams0 = sim_->stats().streams;
    fault_round("power cycle", [&] { sim_->set_offline(true); },
                [&] {
                  std::this_thread::sleep_for(100ms);
                  sim_->set_offline(false);
                },
                "no RDT record", msg::STOP_SENSOR_FAULT);
    EXPECT_EQ(sim_->stats().streams, streams0 + 1);
    EXPECT_EQ(counter(bus.fresh_health(), "stream_restarts"), 1.0);
  }

  // 9. A finite but absurd joint state overflows the frame transform: non-finite.
  {
    JointPositions bad = q0_;
    bad[kQ1] = 1e308;
    fault_round("non-finite", [&] { bus.set_q(bad); }, [&] { bus.set_q(q0_); },
                "not finite after processing", msg::STOP_SENSOR_FAULT);
  }

  // 10. Drain and keep the newest: stall the driver ~100 records, then let it go.
  {
    const double skipped0 = counter(bus.fresh_health(), "skipped_stale");
    const std::size_t from = bus.stops.size();
    driver.signal(SIGSTOP);
    std::this_thread::sleep_for(100ms);
    bus.pump();
    bus.wrenches.clear();
    const std::uint32_t newest = sim_->stats().last_rdt_sequence;
    driver.signal(SIGCONT);
    bus.run_for(60ms);
    std::size_t stale = 0;
    for (const auto& w : bus.wrenches) stale += w.rdt_sequence() + 2 < newest;
    EXPECT_LE(stale, 2u) << "published the queue instead of the newest record";
    ASSERT_FALSE(bus.wrenches.empty());
    const double skipped = counter(bus.fresh_health(), "skipped_stale");
    EXPECT_GE(skipped - skipped0, 50.0);
    EXPECT_EQ(bus.stop_since(from, true), nullptr) << "a drained backlog is no timeout";
  }

  // 11. Tare on SIGUSR1: the contact wrench becomes the zero; a change shows as itself.
  {
    driver.signal(SIGUSR1);
    ASSERT_TRUE(bus.until([&] { return near(bus.wrenches.back(), Wrench6::Zero(), 1e-3); }, 5s));
    Wrench6 delta;
    delta << 0.0, 4.0, 0.0, 0.0, 0.0, 0.0;
    sim_->set_wrench(to_array(load_.load(q0_) + contact_ + delta));
    ASSERT_TRUE(bus.until([&] { return near(bus.wrenches.back(), expected(delta), 1e-3); }, 5s));
  }

  // 12. SIGTERM: stream stopped, a last stop request, exit 0.
  const std::size_t from = bus.stops.size();
  const auto stops0 = sim_->stats().stop_requests;
  driver.signal(SIGTERM);
  // Keep taking while it shuts down: a reader drops the samples it has not handed out yet
  // of a writer that goes away.
  int exit_status = -1;
  for (int i = 0; i < 1000 && exit_status < 0; ++i) {
    bus.pump();
    exit_status = driver.wait(10ms);
  }
  EXPECT_EQ(exit_status, 0);
  const std::string log = driver.stderr_text();
  EXPECT_THAT(log, ::testing::Not(HasSubstr("[error]"))) << log;
  EXPECT_GT(sim_->stats().stop_requests, stops0);
  EXPECT_FALSE(sim_->stats().streaming);
  const bool got_stop = bus.until([&] { return bus.stop_since(from, true) != nullptr; }, 3s);
  std::string seen;
  for (std::size_t i = from; i < bus.stops.size(); ++i) {
    seen += std::string(bus.stops[i].command() == msg::STOP_CMD_STOP ? "active: " : "clear: ") +
            bus.stops[i].detail().to_string() + "\n";
  }
  ASSERT_TRUE(got_stop) << log << "stop requests seen after SIGTERM:\n" << seen;
  EXPECT_THAT(bus.stop_since(from, true)->detail().to_string(), HasSubstr("stopped"));
}

TEST(FtSensorCommandLine, HelpExitsZero) {
  Process p({"--help"});
  EXPECT_EQ(p.wait(10s), 0);
  const std::string out = p.stdout_text();
  EXPECT_THAT(out, HasSubstr("--sensor"));
  EXPECT_THAT(out, HasSubstr("--config"));
  EXPECT_THAT(out, HasSubstr("--domain"));
  EXPECT_THAT(out, HasSubstr("--qos"));
}

std::string single_line_error(Process& p) {
  EXPECT_EQ(p.wait(20s), 1);
  const std::string err = p.stderr_text();
  std::string last;
  std::istringstream s(err);
  for (std::string line; std::getline(s, line);) {
    if (line.rfind("dtr-ft-sensor: error: ", 0) == 0) last = line;
  }
  EXPECT_FALSE(last.empty()) << err;
  return last;
}

TEST(FtSensorCommandLine, RefusesToRunWithoutCalibration) {
  const std::uint16_t tcp = closed_port(SOCK_STREAM);
  const std::string config =
      write_config({{"tcp_port", std::to_string(tcp)}, {"timeout_s", "0.5"}}, "ft_nocal");
  Process p({"--config", config, "--sensor", "127.0.0.1:" + std::to_string(closed_port(SOCK_DGRAM)),
             "--domain", std::to_string(test_domain()), "--qos", qos_file()});
  EXPECT_THAT(single_line_error(p),
              HasSubstr("READCALINFO from 127.0.0.1:" + std::to_string(tcp) + " (TCP)"));
}

TEST(FtSensorCommandLine, NoStreamWithinTheConnectTimeoutIsAStartUpError) {
  const std::uint16_t udp = closed_port(SOCK_DGRAM);
  const std::string config = write_config(
      {{"connect_timeout_s", "0.5"}, {"counts_per_force", "1000000"}, {"counts_per_torque", "1000000"}},
      "ft_nostream");
  Process p({"--config", config, "--sensor", "127.0.0.1:" + std::to_string(udp), "--domain",
             std::to_string(test_domain()), "--qos", qos_file()});
  EXPECT_THAT(single_line_error(p),
              HasSubstr("no RDT record from the F/T sensor at 127.0.0.1:" + std::to_string(udp)));
}

TEST(FtSensorCommandLine, BadAddressesAndConfigurationsNameTheCause) {
  {
    Process p({"--sensor", "127.0.0.1:notaport"});
    EXPECT_THAT(single_line_error(p), HasSubstr("--sensor '127.0.0.1:notaport'"));
  }
  {
    const std::string config = write_config({{"cutoff_hz", "900"}}, "ft_badcfg");
    Process p({"--config", config});
    EXPECT_THAT(single_line_error(p), HasSubstr("key 'filter.cutoff_hz' = 900 is out of range"));
  }
  {
    Process p({"--config", "/nonexistent/ft.yaml"});
    EXPECT_THAT(single_line_error(p), HasSubstr("/nonexistent/ft.yaml: cannot open"));
  }
}

}  // namespace
}  // namespace dtr::ft
