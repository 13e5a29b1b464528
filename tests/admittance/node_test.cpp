// dtr-admittance run as its own process over DDS (loopback), against peers in this test
// that play the F/T sensor (1 kHz wrench), the joint servo (250 Hz joint states integrating
// the commands it receives), the coach (gains) and an operator (stop/reset):
// commands flow with sequence and source time, figure events and couple state arrive, gains
// apply, a non-finite wrench stops it with STOP_INVALID_INPUT, an operator reset clears it,
// a lost wrench stream stops it with STOP_STALE_INPUT and the commands ramp to a held zero,
// SIGTERM exits 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dtr/admittance/motion_kinematics.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using dtr::msg::FigureEvent;
using dtr::msg::JointCommand;
using dtr::msg::StopRequest;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Node {
 public:
  Node(const std::vector<std::string>& args, const std::string& log) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Node() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // SIGTERM and the exit status (-1 on timeout or a signal).
  int stop(std::chrono::seconds timeout) {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  bool running() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

template <typename Pred>
bool wait_until(Pred p, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return p();
}

TEST(AdmittanceNode, RunsOverDdsAndStopsSafely) {
  const int domain = dtr::testing::test_domain();
  const std::string qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  const std::string lesson = ::testing::TempDir() + "/adm_node_lesson.yaml";
  std::ofstream(lesson) << "tempo_bars_per_min: 30\ncount_in_bars: 0\nrepeat: 5\n"
                           "figures: [forward, backward]\n"
                           "student: {name: node-test, step_length: 1.0, height: 1.0}\n";
  const std::string log = ::testing::TempDir() + "/adm_node.log";
  // The default configuration with deadlines a loaded CI machine keeps (the test's 1 kHz
  // peer thread may stall for tens of ms while other tests run).
  const std::string dir = DTR_CONFIG_DIR;
  std::string text = slurp(dir + "/admittance.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
  };
  replace("urdf: robot.urdf", "urdf: " + dir + "/robot.urdf");
  replace("figures: figures", "figures: " + dir + "/figures");
  replace("lesson: lesson.yaml", "lesson: " + dir + "/lesson.yaml");
  replace("wrench_timeout_s: 0.02", "wrench_timeout_s: 0.3");
  replace("joint_state_timeout_s: 0.1", "joint_state_timeout_s: 0.5");
  const std::string config = ::testing::TempDir() + "/adm_node_config.yaml";
  std::ofstream(config) << text;

  dtr::DdsOptions o;
  o.domain = domain;
  o.qos_file = qos;
  o.name = "admittance-test";
  dtr::Participant p(o);
  auto wrench_w = p.make_writer<dtr::msg::Wrench>(dtr::topics::kWrench);
  auto joints_w = p.make_writer<dtr::msg::JointState>(dtr::topics::kJointState);
  auto gains_w = p.make_writer<dtr::msg::AdmittanceGains>(dtr::topics::kGains);
  auto stop_w = p.make_writer<StopRequest>(dtr::topics::kStop);
  auto cmd_r = p.make_reader<JointCommand>(dtr::topics::kJointCommand);
  auto couple_r = p.make_reader<dtr::msg::CoupleState>(dtr::topics::kCoupleState);
  auto fig_r = p.make_reader<FigureEvent>(dtr::topics::kFigureEvent);
  auto stop_r = p.make_reader<StopRequest>(dtr::topics::kStop);

  Node node({std::string(DTR_BIN_DIR) + "/dtr-admittance", "run", "--domain",
             std::to_string(domain), "--qos", qos, "--lesson", lesson, "--config", config},
            log);
  ASSERT_TRUE(node.running());

  // The peers: the sensor and the servo, in one thread.
  const dtr::RobotModel model = dtr::RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  std::atomic<bool> publish_wrench{true};
  std::atomic<bool> send_nan{false};
  std::atomic<bool> done{false};
  std::mutex m;
  std::vector<JointCommand> cmds;
  std::vector<FigureEvent> events;
  std::vector<StopRequest> stops;
  std::vector<dtr::msg::CoupleState> couples;
  std::thread peers([&] {
    dtr::msg::Wrench w;
    w.frame_id("ft_sensor_link");
    w.force({4.0, -2.0, 0.0});
    dtr::msg::JointState js;
    for (auto& s : js.drive_state()) s = dtr::msg::DRIVE_OPERATION_ENABLED;
    std::array<double, 7> vel{}, pos{};
    JointCommand c;
    int k = 0;
    int quiet = 0;  // ms without a valid wrench after the non-finite one
    auto next = std::chrono::steady_clock::now();
    while (!done) {
      next += 1ms;
      std::this_thread::sleep_until(next);
      const std::int64_t now = dtr::wall_time_ns();
      if (publish_wrench) {
        w.header().stamp_ns(now);
        if (send_nan.exchange(false)) {
          dtr::msg::Wrench bad = w;
          bad.force()[0] = std::nan("");
          bad.header().source("ft-sensor-test");
          wrench_w.raw()->write(&bad);  // bypasses validation: the reader must reject it
          quiet = 40;  // keep-last-1: let the reader take it before the next sample
        } else if (quiet > 0) {
          --quiet;
        } else {
          wrench_w.write(w);
        }
      }
      while (cmd_r.take(c)) {
        vel = c.velocity();
        std::lock_guard<std::mutex> l(m);
        cmds.push_back(c);
      }
      for (std::size_t i = 0; i < 7; ++i) pos[i] += vel[i] * 0.001;
      if (++k % 4 == 0) {  // 250 Hz
        js.header().stamp_ns(now);
        js.position(pos);
        js.velocity(vel);
        joints_w.write(js);
      }
      FigureEvent e;
      StopRequest s;
      dtr::msg::CoupleState cs;
      std::lock_guard<std::mutex> l(m);
      while (fig_r.take(e)) events.push_back(e);
      while (stop_r.take(s)) stops.push_back(s);
      while (couple_r.take(cs)) couples.push_back(cs);
    }
  });
  auto count_cmds = [&] {
    std::lock_guard<std::mutex> l(m);
    return cmds.size();
  };
  auto find_stop = [&](bool active, std::uint8_t reason) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& s : stops) {
      if (s.header().source().to_string() == "admittance" && (s.command() == dtr::msg::STOP_CMD_STOP) == active &&
          s.reason() == reason) {
        return true;
      }
    }
    return false;
  };

  // Commands, figure events and couple state flow.
  EXPECT_TRUE(wait_until([&] { return count_cmds() > 500; }, 15s)) << slurp(log);
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        for (const auto& e : events) {
          if (e.kind() == dtr::msg::FIGURE_END) return true;
        }
        return false;
      },
      10s))
      << slurp(log);
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events[0].kind(), dtr::msg::FIGURE_START);
    EXPECT_EQ(events[0].figure(), dtr::msg::FIG_FORWARD);
    EXPECT_EQ(events[0].figure_index(), 0u);
    EXPECT_DOUBLE_EQ(events[0].duration_s(), 2.0);
    EXPECT_EQ(events[1].kind(), dtr::msg::FIGURE_BEAT);
    EXPECT_EQ(events[1].beat(), 1);
    EXPECT_FALSE(couples.empty());
    // Sequence numbers and source time on the commands; the robot moved.
    ASSERT_GT(cmds.size(), 10u);
    double max_w = 0.0;
    for (std::size_t i = 1; i < cmds.size(); ++i) {
      EXPECT_GT(cmds[i].header().seq(), cmds[i - 1].header().seq());
      EXPECT_GT(cmds[i].header().stamp_ns(), 0);
      EXPECT_EQ(cmds[i].mode(), dtr::msg::MODE_VELOCITY);
      for (const double v : cmds[i].velocity()) max_w = std::max(max_w, std::abs(v));
    }
    EXPECT_GT(max_w, 1.0) << "the wheels never turned";
    EXPECT_EQ(cmds.back().header().source().to_string(), "admittance");
  }

  // Gains from the coach apply (rate-limited).
  dtr::msg::AdmittanceGains g;
  g.student_id("node-test");
  g.kd({128.0, 128.0, 98.0, 0, 0, 0, 0});
  g.kf({0.97, 0.97, 0.97, 1, 1, 1, 1});
  g.adaptive(true);
  ASSERT_EQ(gains_w.write(g), nullptr);
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return !couples.empty() && couples.back().kd()[0] == 128.0 &&
               couples.back().kf()[0] == 0.97;
      },
      10s))
      << slurp(log);

  // A non-finite wrench: STOP_INVALID_INPUT.
  send_nan = true;
  EXPECT_TRUE(wait_until([&] { return find_stop(true, dtr::msg::STOP_INVALID_INPUT); }, 10s))
      << slurp(log);
  // The command ramps to a held zero with the stop flag.
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        if (cmds.empty() || !cmds.back().stop()) return false;
        for (const double v : cmds.back().velocity()) {
          if (v != 0.0) return false;
        }
        return true;
      },
      10s));
  // Operator reset: our stop request is cleared, the dance goes on.
  StopRequest reset;
  reset.header().source("operator");
  reset.command(dtr::msg::STOP_CMD_RESET);
  reset.reason(dtr::msg::STOP_OPERATOR);
  reset.detail("reset");
  // The operator speaks on its own topic (docs/security.md).
  auto operator_w = p.make_writer<StopRequest>(dtr::topics::kOperatorStop);
  ASSERT_TRUE(operator_w.wait_for_readers(1, 10s));
  ASSERT_EQ(operator_w.write(reset), nullptr);
  EXPECT_TRUE(wait_until([&] { return find_stop(false, dtr::msg::STOP_INVALID_INPUT); }, 10s))
      << slurp(log);
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return !cmds.empty() && !cmds.back().stop();
      },
      10s));

  // The F/T sensor goes silent: STOP_STALE_INPUT, ramp to a held zero.
  publish_wrench = false;
  EXPECT_TRUE(wait_until([&] { return find_stop(true, dtr::msg::STOP_STALE_INPUT); }, 10s))
      << slurp(log);
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard<std::mutex> l(m);
        return !cmds.empty() && cmds.back().stop() &&
               cmds.back().velocity() == std::array<double, 7>{};
      },
      10s));
  const std::size_t before = count_cmds();
  std::this_thread::sleep_for(1s);
  EXPECT_GT(count_cmds(), before + 10) << "commands must keep flowing (the servo's deadline)";

  EXPECT_EQ(node.stop(10s), 0) << slurp(log);
  done = true;
  peers.join();
}

}  // namespace
