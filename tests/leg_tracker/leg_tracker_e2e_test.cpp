// End to end: two dtr-sim-lrf (the emulated UST-10LX on loopback, legs swaying as
// config/sim_lrf.yaml says) and dtr-leg-tracker as processes; this test reads dtr/legs,
// dtr/laser/scan and dtr/health over DDS. Then a sensor goes away and comes back (reconnect),
// both go away (legs lost, with a reason), and the tracker stops cleanly on SIGTERM.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dtr/common/dds.hpp"
#include "dtr/sim_lrf/sim_lrf_config.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

class Process {
 public:
  Process() = default;
  Process(const Process&) = delete;
  ~Process() { kill_now(); }
  void start(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    ASSERT_EQ(posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ), 0) << exe;
    posix_spawn_file_actions_destroy(&fa);
    log_ = log;
  }
  // SIGTERM and wait; the exit status (-1 if it had to be killed).
  int stop(double timeout_s = 5.0) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (Clock::now() < until) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill_now();
    return -1;
  }
  // Waits for the process to end by itself; its exit status (-1: killed after the timeout).
  int wait(double timeout_s) {
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (Clock::now() < until) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill_now();
    return -1;
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  void kill_now() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  pid_t pid_ = -1;
  std::string log_;
};

std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

std::string bin(const char* name) { return std::string(DTR_BIN_DIR) + "/" + name; }
std::string tmp(const std::string& name) {
  return "/tmp/dtr_leg_tracker_e2e_" + std::to_string(getpid()) + "_" + name;
}

double counter(const msg::Health& h, const std::string& name) {
  for (const auto& c : h.counters()) {
    if (c.name().to_string() == name) return c.value();
  }
  return -1.0;
}

// Runs a command to its end (at most 20 s) and returns (exit status, its output).
std::pair<int, std::string> run_command(const std::vector<std::string>& args) {
  Process p;
  p.start(args[0], std::vector<std::string>(args.begin() + 1, args.end()), tmp("cmd.log"));
  const int status = p.wait(20.0);
  return {status, p.log()};
}

TEST(LegTrackerProcess, HelpExitsZero) {
  const auto [status, out] = run_command({bin("dtr-leg-tracker"), "--help"});
  EXPECT_EQ(status, 0) << out;
  EXPECT_THAT(out, HasSubstr("--lrf"));
  EXPECT_THAT(out, HasSubstr("NAME=HOST[:PORT]"));
  const auto [s2, out2] = run_command({bin("dtr-sim-lrf"), "--help"});
  EXPECT_EQ(s2, 0) << out2;
  EXPECT_THAT(out2, HasSubstr("--port"));
}

TEST(LegTrackerProcess, AnUnknownSensorFrameIsAOneLineStartUpError) {
  const auto [status, out] = run_command({bin("dtr-leg-tracker"), "--domain", "231", "--lrf",
                                          "lrf_nose_link=127.0.0.1:1"});
  EXPECT_EQ(status, 1) << out;
  EXPECT_THAT(out, HasSubstr("dtr-leg-tracker: error: LRF 'lrf_nose_link' is not a frame"));
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  const auto [s2, out2] = run_command({bin("dtr-leg-tracker"), "--domain", "231", "--lrf", "nonsense"});
  EXPECT_EQ(s2, 1) << out2;
  EXPECT_THAT(out2, HasSubstr("expected NAME=HOST[:PORT]"));
}

TEST(LegTrackerEndToEnd, TwoEmulatedLasersTheTrackerAndADdsReader) {
#if defined(__SANITIZE_ADDRESS__)
  // The Debug + ASan emulated lasers make about 24 scans/s instead of 40, which trips the
  // driver's stream timeout and this test's 40 Hz checks; the components' own tests run
  // under the sanitizer, this one runs in the default preset.
  GTEST_SKIP() << "the end-to-end laser test does not run in a sanitizer build (40 Hz scans); "
                  "it runs in the default preset";
#endif
  const int domain = dtr::testing::test_domain();
  const std::string qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  const std::uint16_t pl = free_port(), pr = free_port();
  Process sim_left, sim_right, tracker;
  sim_left.start(bin("dtr-sim-lrf"), {"--port", std::to_string(pl), "--frame", "lrf_left_link", "--seed", "1"},
                 tmp("sim_left.log"));
  sim_right.start(bin("dtr-sim-lrf"), {"--port", std::to_string(pr), "--frame", "lrf_right_link", "--seed", "2"},
                  tmp("sim_right.log"));
  tracker.start(bin("dtr-leg-tracker"),
                {"--domain", std::to_string(domain), "--qos", qos, "--lrf",
                 "lrf_left_link=127.0.0.1:" + std::to_string(pl), "--lrf",
                 "lrf_right_link=127.0.0.1:" + std::to_string(pr)},
                tmp("tracker.log"));

  DdsOptions o;
  o.domain = domain;
  o.qos_file = qos;
  o.name = "leg_tracker_e2e";
  Participant p(o);
  auto legs_reader = p.make_reader<msg::LegTracks>(topics::kLegTracks);
  auto scan_reader = p.make_reader<msg::LaserScan>(topics::kLaserScan);
  auto health_reader = p.make_reader<msg::Health>(topics::kHealth);
  const sim_lrf::SimLrfFileConfig sim = sim_lrf::load_sim_lrf_config(std::string(DTR_CONFIG_DIR) + "/sim_lrf.yaml");

  msg::LegTracks legs;
  msg::LaserScan scan;
  msg::Health health, last_health;
  bool have_health = false;
  const auto pump_health = [&] {
    while (health_reader.take(health)) {
      if (health.component_name().to_string() == "leg_tracker") {
        last_health = health;
        have_health = true;
      }
    }
  };
  // Waits until `done` (checked as samples come), at most `timeout_s`.
  const auto wait_for = [&](double timeout_s, const std::function<bool()>& done) {
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < until) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done();
  };

  // 1. Tracking: positions against the emulator's trajectory, both scans, 40 Hz.
  std::set<std::string> scan_frames;
  int good = 0, total = 0;
  double max_err = 0.0;
  std::int64_t first_stamp = 0, last_stamp = 0;
  const bool tracked = wait_for(15.0, [&] {
    while (legs_reader.take(legs)) {
      if (legs.confidence() < 0.8) continue;
      const double t = static_cast<double>(legs.header().stamp_ns()) * 1e-9;
      const sim_lrf::LegPair g = sim.legs.at(t);
      const double el = std::hypot(legs.left().position()[0] - g.left.x(), legs.left().position()[1] - g.left.y());
      const double er = std::hypot(legs.right().position()[0] - g.right.x(), legs.right().position()[1] - g.right.y());
      max_err = std::max(max_err, std::max(el, er));
      if (first_stamp == 0) first_stamp = legs.header().stamp_ns();
      last_stamp = legs.header().stamp_ns();
      ++total;
      good += el < 0.03 && er < 0.03;
    }
    while (scan_reader.take(scan)) {
      if (scan.ranges().size() == 1081) scan_frames.insert(scan.frame_id().to_string());
    }
    pump_health();
    return total >= 120 && scan_frames.size() == 2 && have_health && counter(last_health, "left.scans") > 0;
  });
  ASSERT_TRUE(tracked) << "tracked " << total << " samples, scans from " << scan_frames.size()
                       << " lasers\n" << tracker.log();
  EXPECT_GE(good, total * 95 / 100) << "max error " << max_err;
  const double rate = (total - 1) / ((last_stamp - first_stamp) * 1e-9);
  EXPECT_GT(rate, 30.0);
  EXPECT_LT(rate, 50.0);
  EXPECT_EQ(counter(last_health, "left.checksum_errors"), 0.0);
  EXPECT_EQ(counter(last_health, "right.reconnects"), 0.0);
  EXPECT_GE(counter(last_health, "right.scans"), 40.0);
  EXPECT_EQ(last_health.state(), msg::LC_ACTIVE);
  // No dtr/joints/state in this test: the base-frame fallback, said in health.
  EXPECT_EQ(last_health.last_error().to_string(),
            "no odometry (dtr/joints/state not received): legs filtered in the base frame");
  EXPECT_EQ(counter(last_health, "odometry"), 0.0);

  // 2. The right laser goes away: reported, and the left one keeps both legs tracked.
  EXPECT_EQ(sim_right.stop(), 0);
  EXPECT_TRUE(wait_for(5.0, [&] {
    pump_health();
    return last_health.last_error().to_string().find("lrf_right_link") != std::string::npos;
  })) << last_health.last_error().to_string();
  int confident = 0;
  wait_for(1.0, [&] {
    while (legs_reader.take(legs)) confident += legs.confidence() > 0.5;
    return false;
  });
  EXPECT_GT(confident, 20);

  // 3. It comes back on the same port: the tracker reconnects.
  sim_right.start(bin("dtr-sim-lrf"), {"--port", std::to_string(pr), "--frame", "lrf_right_link"},
                  tmp("sim_right2.log"));
  EXPECT_TRUE(wait_for(8.0, [&] {
    pump_health();
    return counter(last_health, "right.reconnects") >= 1.0;
  })) << tracker.log();

  // 4. Both go away: the legs are lost, with a reason on the health topic.
  EXPECT_EQ(sim_left.stop(), 0);
  EXPECT_EQ(sim_right.stop(), 0);
  bool lost = false;
  EXPECT_TRUE(wait_for(5.0, [&] {
    while (legs_reader.take(legs)) lost = lost || legs.confidence() == 0.0;
    pump_health();
    return lost && last_health.last_error().to_string().find("no laser scans") != std::string::npos;
  })) << last_health.last_error().to_string();
  EXPECT_GE(counter(last_health, "track_losses"), 2.0);

  // 5. SIGTERM: a clean stop.
  EXPECT_EQ(tracker.stop(), 0) << tracker.log();
}

}  // namespace
}  // namespace dtr
