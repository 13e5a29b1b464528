// End to end: dtr-sim-drives and dtr-joint-servo as separate processes on the virtual CAN bus
// (a private UDP port), and this test as the DDS peer: joint commands in, joint states out;
// a drive fault -> every drive quick-stopped and a stop request published; no re-enable
// until fresh commands and an explicit reset; a missed command deadline stops again; both
// processes stop cleanly on SIGTERM. A servo killed in motion: every drive quick-stops by
// itself (0x6007, set at boot), seen on the bus by this test as an SDO client.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "dtr/canopen/bus_address.hpp"
#include "dtr/canopen/can_transport.hpp"
#include "dtr/canopen/cia402.hpp"
#include "dtr/canopen/emcy.hpp"
#include "dtr/canopen/frame_queue.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/canopen/sdo_client.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/topics.hpp"
#include "process.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr::joint_servo {
namespace {

using namespace std::chrono_literals;
using testing::Process;

const std::string kServo = std::string(DTR_BIN_DIR) + "/dtr-joint-servo";
const std::string kSim = std::string(DTR_BIN_DIR) + "/dtr-sim-drives";
const std::string kQos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";

class Peer {
 public:
  explicit Peer(int domain, const std::string& qos = kQos) {
    DdsOptions o;
    o.domain = domain;
    o.qos_file = qos;
    o.name = "e2e_peer";
    participant_ = std::make_unique<Participant>(o);
    commands_ = participant_->make_writer<msg::JointCommand>(topics::kJointCommand);
    stop_writer_ = participant_->make_writer<msg::StopRequest>(topics::kStop);
    operator_writer_ = participant_->make_writer<msg::StopRequest>(topics::kOperatorStop);  // docs/security.md
    states_ = participant_->make_reader<msg::JointState>(topics::kJointState);
    stops_ = participant_->make_reader<msg::StopRequest>(topics::kStop);
    commander_ = std::thread([this] { command_loop(); });
  }
  ~Peer() {
    quit_ = true;
    commander_.join();
  }

  void set_velocity(double v) { velocity_ = v; }
  void set_streaming(bool on) { streaming_ = on; }

  // Polls the readers until pred(latest state) or the timeout.
  bool wait_state(const std::function<bool(const msg::JointState&)>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      poll();
      if (have_state_ && pred(state_)) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  // Waits for a StopRequest from the servo: STOP_CMD_STOP (active) or CLEAR_OWN.
  // `start`: the stop the servo starts with (sent at the start and again once booted);
  // otherwise those are skipped.
  bool wait_servo_stop(bool active, msg::StopRequest& out, std::chrono::milliseconds timeout, bool start = false) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      poll();
      for (std::size_t i = seen_stops_; i < servo_stops_.size(); ++i) {
        const bool is_start = servo_stops_[i].detail().to_string().find("until the operator's reset") != std::string::npos;
        if (active && is_start != start) continue;
        if ((servo_stops_[i].command() == msg::STOP_CMD_STOP) == active) {
          out = servo_stops_[i];
          seen_stops_ = i + 1;
          return true;
        }
      }
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  void send_reset() {
    msg::StopRequest r;
    r.header().stamp_ns(wall_time_ns());
    r.header().source("operator");
    r.command(msg::STOP_CMD_RESET);
    r.reason(msg::STOP_OPERATOR);
    r.detail("reset: e2e test");
    ASSERT_EQ(operator_writer_.write(r), nullptr);
  }
  // The operator's reset, again every second until every drive is enabled: the servo reads the
  // operator's topic volatile, so a reset written before its reader matched ours is not seen
  // (what the launcher's operator and dtr-monitor, which waits for the match, do too).
  bool reset_until_enabled(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      send_reset();
      if (wait_state([](const msg::JointState& s) {
            for (auto st : s.drive_state()) if (st != msg::DRIVE_OPERATION_ENABLED) return false;
            return true;
          }, 1000ms)) return true;
    }
    return false;
  }
  std::uint64_t states_received() const { return states_received_; }
  double state_rate_hz() const {
    const double dt = std::chrono::duration<double>(last_time_ - first_time_).count();
    return dt > 0 ? static_cast<double>(last_seq_ - first_seq_) / dt : 0.0;
  }
  const msg::JointState& state() const { return state_; }

 private:
  void poll() {
    msg::JointState s;
    while (states_.take(s)) {
      state_ = s;
      if (!have_state_) {
        first_seq_ = s.header().seq();
        first_time_ = std::chrono::steady_clock::now();
      }
      last_seq_ = s.header().seq();
      last_time_ = std::chrono::steady_clock::now();
      have_state_ = true;
      ++states_received_;
    }
    msg::StopRequest r;
    while (stops_.take(r)) {
      if (r.header().source().to_string() == "joint_servo") servo_stops_.push_back(r);
    }
  }
  void command_loop() {
    msg::JointCommand c;
    c.header().source("e2e_peer");
    c.mode(msg::MODE_VELOCITY);
    auto next = std::chrono::steady_clock::now();
    while (!quit_) {
      next += 2ms;  // 500 Hz (the QoS deadline is 5 ms)
      std::this_thread::sleep_until(next);
      if (!streaming_) continue;
      c.header().stamp_ns(wall_time_ns());
      for (auto& v : c.velocity()) v = velocity_.load();
      commands_.write(c);
    }
  }

  std::unique_ptr<Participant> participant_;
  Writer<msg::JointCommand> commands_;
  Writer<msg::StopRequest> stop_writer_;
  Writer<msg::StopRequest> operator_writer_;
  Reader<msg::JointState> states_;
  Reader<msg::StopRequest> stops_;
  std::thread commander_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> streaming_{true};
  std::atomic<double> velocity_{0.0};
  msg::JointState state_;
  bool have_state_ = false;
  std::uint64_t states_received_ = 0;
  std::uint64_t first_seq_ = 0, last_seq_ = 0;
  std::chrono::steady_clock::time_point first_time_, last_time_;
  std::vector<msg::StopRequest> servo_stops_;
  std::size_t seen_stops_ = 0;
};

bool all_states(const msg::JointState& s, msg::DriveState d) {
  for (auto x : s.drive_state()) {
    if (x != d) return false;
  }
  return true;
}

TEST(JointServoEndToEnd, CommandsStatesFaultStopResetAndStale) {
  const int domain = dtr::testing::test_domain(1);
  const std::string bus = "udp://239.74.163.2:" + std::to_string(20000 + (getpid() * 13) % 20000);
  const std::string tag = "/tmp/dtr_js_e2e_" + std::to_string(getpid());
  // Timeouts that tolerate a loaded CI machine (a process descheduled for tens of ms must
  // not look like a lost drive); the rest is the default file. The timing itself is tested
  // in virtual time (joint_servo_master).
  const std::string cfg = testing::config_variant(
      "joint_servo.yaml", "e2e",
      {{"  timeout_s: 0.02", "  timeout_s: 0.25"},
       {"tpdo_timeout_cycles: 5", "tpdo_timeout_cycles: 250"},
       {"heartbeat_timeout_ms: 350", "heartbeat_timeout_ms: 3000"},
       {"master_timeout_ms: 20 ", "master_timeout_ms: 3000 "},
       {"transition_timeout_s: 0.5", "transition_timeout_s: 3.0"}});

  Process sim({kSim, "--bus", bus, "--fault-on-signal", "q2:fault", "--log-level", "info"}, tag + "_sim");
  // The operator's last request is a RESET from before this servo's start (what a restarted
  // servo finds on the transient-local dtr/safety/operator): it must not enable the drives.
  Peer peer(domain);
  peer.set_velocity(0.0);
  peer.send_reset();
  Process servo({kServo, "--config", cfg, "--bus", bus, "--domain", std::to_string(domain), "--qos", kQos},
                tag + "_servo");
  auto diag = [&] {
    return "servo " + std::string(servo.running() ? "running" : "exited") + ", stderr:\n" + servo.err() +
           "\nsim " + (sim.running() ? "running" : "exited") + ", stderr:\n" + sim.err();
  };

  // The servo starts stopped (published: STOP_INTERNAL) and, with fresh small commands, stays
  // stopped: no drive enabled until the operator's reset sent while it runs.
  msg::StopRequest start_stop;
  ASSERT_TRUE(peer.wait_servo_stop(true, start_stop, 15s, true)) << diag();
  EXPECT_NE(start_stop.detail().to_string().find("until the operator's reset"), std::string::npos)
      << start_stop.detail().to_string();
  ASSERT_TRUE(peer.wait_state([](const msg::JointState& s) { return all_states(s, msg::DRIVE_SWITCH_ON_DISABLED); },
                              15s))
      << diag();
  EXPECT_FALSE(peer.wait_state([](const msg::JointState& s) {
    for (auto st : s.drive_state()) if (st == msg::DRIVE_OPERATION_ENABLED) return true;
    return false;
  }, 2s)) << "enabled without a reset (the replayed one released it?)\n" << diag();

  // Commands in (zero first: the servo enables only on small targets), states out.
  ASSERT_TRUE(peer.reset_until_enabled(15s)) << diag();
  peer.set_velocity(0.1);
  ASSERT_TRUE(peer.wait_state(
      [](const msg::JointState& s) {
        for (double v : s.velocity()) {
          if (std::fabs(v - 0.1) > 0.005) return false;
        }
        return true;
      },
      5s))
      << diag();
  EXPECT_GT(peer.state().position()[0], 0.0);
  EXPECT_GT(peer.state().header().stamp_ns(), 0);
  EXPECT_EQ(peer.state().header().source().to_string(), "joint_servo");

  // A drive fault mid-motion: all drives quick-stopped, the stop request published.
  sim.signal(SIGUSR1);
  msg::StopRequest stop;
  ASSERT_TRUE(peer.wait_servo_stop(true, stop, 3s)) << diag();
  EXPECT_EQ(stop.reason(), msg::STOP_DRIVE_FAULT);
  EXPECT_NE(stop.detail().to_string().find("q2"), std::string::npos) << stop.detail().to_string();
  EXPECT_NE(stop.detail().to_string().find("0x2310"), std::string::npos) << stop.detail().to_string();
  ASSERT_TRUE(peer.wait_state(
      [](const msg::JointState& s) {
        for (std::size_t i = 0; i < 7; ++i) {
          const auto want = i == 4 ? msg::DRIVE_FAULT : msg::DRIVE_QUICK_STOP_ACTIVE;
          if (s.drive_state()[i] != want || std::fabs(s.velocity()[i]) > 1e-3) return false;
        }
        return s.error_code()[4] == 0x2310;
      },
      3s))
      << diag();

  // Fresh commands without a reset: nothing is enabled again.
  peer.set_velocity(0.0);
  EXPECT_FALSE(peer.wait_state(
      [](const msg::JointState& s) {
        for (auto d : s.drive_state()) {
          if (d == msg::DRIVE_OPERATION_ENABLED) return true;
        }
        return false;
      },
      1s));

  // The explicit reset: the fault is reset, every drive enabled, the stop cleared.
  peer.send_reset();
  ASSERT_TRUE(peer.wait_state([](const msg::JointState& s) { return all_states(s, msg::DRIVE_OPERATION_ENABLED); },
                              5s))
      << diag();
  msg::StopRequest cleared;
  ASSERT_TRUE(peer.wait_servo_stop(false, cleared, 2s)) << diag();
  EXPECT_EQ(peer.state().error_code()[4], 0);

  // The command stream stops: the deadline stops the drives, with the reason.
  peer.set_streaming(false);
  msg::StopRequest stale;
  ASSERT_TRUE(peer.wait_servo_stop(true, stale, 3s)) << diag();
  EXPECT_EQ(stale.reason(), msg::STOP_STALE_INPUT);
  ASSERT_TRUE(peer.wait_state([](const msg::JointState& s) { return all_states(s, msg::DRIVE_QUICK_STOP_ACTIVE); },
                              3s))
      << diag();
  // A reset without commands does not re-enable either.
  peer.send_reset();
  EXPECT_FALSE(peer.wait_state(
      [](const msg::JointState& s) { return s.drive_state()[0] == msg::DRIVE_OPERATION_ENABLED; }, 1s));
  // Published every cycle: the writer's sequence advances at the SYNC rate (best-effort
  // samples may be overwritten before we poll, so count sequence numbers, not samples).
  const double rate = peer.state_rate_hz();
  EXPECT_GT(rate, 100.0) << "joint states at " << rate << " Hz";
  EXPECT_LT(rate, 260.0) << "joint states at " << rate << " Hz";

  // Clean stop on SIGTERM: exit 0, the drives left disabled.
  servo.signal(SIGTERM);
  EXPECT_EQ(servo.wait_exit(10s), 0) << diag();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait_exit(10s), 0) << diag();
  EXPECT_NE(servo.out().find("frames/cycle"), std::string::npos) << servo.out();
  std::remove(cfg.c_str());
}

// The test on the CAN bus: every frame it hears (with its arrival time), and SDO uploads.
class CanProbe {
 public:
  explicit CanProbe(const std::string& bus)
      : transport_(canopen::open_transport(canopen::BusAddress::parse(bus))) {}
  struct Heard {
    std::chrono::steady_clock::time_point at;
    canopen::CanFrame frame;
  };
  void drain(canopen::SdoClient* client = nullptr) {
    canopen::CanFrame f;
    while (transport_->receive(f) == canopen::TransportStatus::kOk) {
      heard_.push_back({std::chrono::steady_clock::now(), f});
      if (client != nullptr) client->on_frame(f, now_ns(), queue_);
    }
    flush();
  }
  bool upload(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t& value) {
    canopen::SdoClient c(node, 100 * 1000000LL, 3);
    c.upload(index, sub, now_ns(), queue_);
    flush();
    const auto end = std::chrono::steady_clock::now() + 1s;
    while (std::chrono::steady_clock::now() < end) {
      drain(&c);
      c.step(now_ns(), queue_);
      flush();
      if (c.status() == canopen::SdoClient::Status::kDone) {
        value = c.value();
        return true;
      }
      if (c.status() == canopen::SdoClient::Status::kFailed) return false;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }
  const std::vector<Heard>& heard() const { return heard_; }

 private:
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void flush() {
    canopen::CanFrame f;
    while (queue_.pop(f)) transport_->send(f);
  }
  std::unique_ptr<canopen::CanTransport> transport_;
  canopen::FrameQueue queue_{16};
  std::vector<Heard> heard_;
};

TEST(JointServoEndToEnd, AServoKilledInMotionLeavesEveryDriveQuickStoppedByItself) {
  const int domain = dtr::testing::test_domain(2);
  const std::string bus = "udp://239.74.163.2:" + std::to_string(20000 + (getpid() * 13 + 7) % 20000);
  const std::string tag = "/tmp/dtr_js_e2e_kill_" + std::to_string(getpid());
  // Loose timeouts for a loaded machine (as above); the drives' consumer of the master
  // heartbeat 0x1016 at 500 ms.
  const std::string cfg = testing::config_variant(
      "joint_servo.yaml", "e2e_kill",
      {{"  timeout_s: 0.02", "  timeout_s: 0.25"},
       {"tpdo_timeout_cycles: 5", "tpdo_timeout_cycles: 250"},
       {"heartbeat_timeout_ms: 350", "heartbeat_timeout_ms: 3000"},
       {"master_timeout_ms: 20 ", "master_timeout_ms: 500 "},
       {"transition_timeout_s: 0.5", "transition_timeout_s: 3.0"}});
  Process sim({kSim, "--bus", bus, "--log-level", "info"}, tag + "_sim");
  Process servo({kServo, "--config", cfg, "--bus", bus, "--domain", std::to_string(domain), "--qos", kQos},
                tag + "_servo");
  // The test's participant on UDP only: a process SIGKILLed while it holds a lock of the
  // shared-memory transport leaves it locked, and the peer's next send through it threw
  // boost::interprocess "owner died" here now and then.
  // (loopback.xml is UDP-only since issue 20; the copy keeps this test's premise explicit.)
  std::string qos_text = testing::read_file(kQos);
  ASSERT_EQ(qos_text.find("<type>SHM</type>"), std::string::npos)
      << "loopback.xml uses the shared-memory transport again: give this test a UDP-only copy";
  const std::string udp_qos = tag + "_udp.xml";
  std::ofstream(udp_qos) << qos_text;
  Peer peer(domain, udp_qos);
  CanProbe probe(bus);
  auto diag = [&] { return "servo stderr:\n" + servo.err() + "\nsim stderr:\n" + sim.err(); };
  peer.set_velocity(0.0);
  // The servo starts stopped until the operator's reset.
  msg::StopRequest start_stop;
  ASSERT_TRUE(peer.wait_servo_stop(true, start_stop, 15s, true)) << diag();
  ASSERT_TRUE(peer.wait_state([](const msg::JointState& s) { return all_states(s, msg::DRIVE_SWITCH_ON_DISABLED); },
                              15s))
      << diag();
  ASSERT_TRUE(peer.reset_until_enabled(15s)) << diag();
  peer.set_velocity(0.15);
  ASSERT_TRUE(peer.wait_state(
      [](const msg::JointState& s) {
        for (double v : s.velocity()) {
          if (std::fabs(v - 0.15) > 0.005) return false;
        }
        return true;
      },
      5s))
      << diag();
  // The master heartbeat of the process, heard on the bus for 1 s: one per 4 ms cycle.
  probe.drain();
  const std::size_t heard_before = probe.heard().size();
  const auto hb_from = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - hb_from < 1s) {
    probe.drain();  // (continuously: the socket's buffer holds well under a second of frames)
    std::this_thread::sleep_for(1ms);
  }
  const double hb_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - hb_from).count();
  std::size_t hb = 0;
  double hb_gap_ms = 0.0;
  std::chrono::steady_clock::time_point hb_last{};
  for (std::size_t i = heard_before; i < probe.heard().size(); ++i) {
    if (probe.heard()[i].frame.id != 0x77F) continue;
    if (hb > 0) hb_gap_ms = std::max(hb_gap_ms, std::chrono::duration<double, std::milli>(probe.heard()[i].at - hb_last).count());
    hb_last = probe.heard()[i].at;
    ++hb;
  }
  std::printf("master heartbeat of dtr-joint-servo on the bus: %zu in %.3f s (%.1f Hz), longest gap %.1f ms\n", hb,
              hb_s, static_cast<double>(hb) / hb_s, hb_gap_ms);
  // Every cycle (250 Hz; 20 Hz with the former 50 ms). Not a timing test: this process is not
  // real-time here, so a loaded machine loses some cycles.
  EXPECT_GT(static_cast<double>(hb) / hb_s, 125.0) << "master.heartbeat_ms 4: every cycle";
  EXPECT_LT(static_cast<double>(hb) / hb_s, 260.0);
  const auto killed = std::chrono::steady_clock::now();
  servo.signal(SIGKILL);
  EXPECT_EQ(servo.wait_exit(5s), 128 + SIGKILL);
  // Each drive: EMCY 0x8130 (its consumer of the master heartbeat), then quick stop active at
  // rest (0x6007 = 3, 0x605A = 6), without any master.
  std::array<bool, 7> rest{};
  std::array<double, 7> rest_ms{};
  const auto end = killed + 5s;
  while (std::chrono::steady_clock::now() < end) {
    bool all = true;
    for (std::uint8_t node = 1; node <= 7; ++node) {
      if (rest[node - 1]) continue;
      std::uint32_t sw = 0, v = 0;
      if (probe.upload(node, canopen::od::kStatusword, 0, sw) && probe.upload(node, canopen::od::kVelocityActual, 0, v) &&
          canopen::state_from_statusword(static_cast<std::uint16_t>(sw)) == canopen::Cia402State::kQuickStopActive &&
          static_cast<std::int32_t>(v) == 0) {
        rest[node - 1] = true;
        rest_ms[node - 1] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - killed).count();
      }
      all = all && rest[node - 1];
    }
    if (all) break;
    std::this_thread::sleep_for(5ms);
  }
  probe.drain();
  for (std::uint8_t node = 1; node <= 7; ++node) {
    EXPECT_TRUE(rest[node - 1]) << "node " << int(node) << " not at rest in quick stop active\n" << diag();
    double emcy_ms = -1;
    for (const CanProbe::Heard& h : probe.heard()) {
      std::uint8_t n = 0;
      canopen::Emcy e;
      if (h.at >= killed && canopen::decode_emcy(h.frame, n, e) && n == node && e.error_code == 0x8130) {
        emcy_ms = std::chrono::duration<double, std::milli>(h.at - killed).count();
        break;
      }
    }
    EXPECT_GE(emcy_ms, 0.0) << "no EMCY 0x8130 from node " << int(node);
    EXPECT_LT(emcy_ms, 500.0 + 50.0 + 250.0) << "consumer 500 ms after the last heartbeat (<= 50 ms before the kill), "
                                                 "+ scheduling";
    std::printf("servo killed: node %d EMCY 0x8130 after %.0f ms, seen at rest in quick stop after %.0f ms\n", node,
                emcy_ms, rest_ms[node - 1]);
  }
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait_exit(10s), 0) << diag();
  std::remove(cfg.c_str());
}

}  // namespace
}  // namespace dtr::joint_servo
