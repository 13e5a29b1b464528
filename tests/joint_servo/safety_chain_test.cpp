// Issue 15, the servo's side of the safety chain, in virtual time against the emulated drives:
//  - the master heartbeat goes out every cycle, from the cycle, whatever the wake-up jitter,
//    and a drive that hears nothing (cut cable) stops by itself within its consumer time;
//  - feedback frozen while the axis moves (a frozen encoder / feedback buffer whose TPDOs go
//    on) stops the robot naming the axis, and nothing else does (motion, standing still);
//  - the shutdown quick-stops every axis to rest before it disables any;
//  - a restarted servo stays stopped (drives not enabled) until the operator's reset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::Cia402State;
using testing::Harness;

constexpr std::uint32_t kMasterHeartbeatId = 0x700u + 127u;

bool contains(const char* text, const char* part) { return std::strstr(text, part) != nullptr; }

// ---- the master heartbeat --------------------------------------------------------------

TEST(MasterHeartbeat, OneEveryCycleWhateverTheWakeUpJitter) {
  const JointServoConfig cfg = testing::default_servo_config();
  ASSERT_EQ(cfg.master_heartbeat_ms, 4) << "the shipped period: one cycle";
  ServoMaster m(cfg);
  const std::int64_t cycle = static_cast<std::int64_t>(1e9 / cfg.cycle_hz);
  // A periodic loop wakes at its nominal time or later, never earlier: 0..1.9 ms late,
  // pseudo-random (the first wake-up late, the next ones earlier: a schedule anchored on the
  // first wake-up would skip heartbeats).
  std::uint32_t x = 12345;
  int cycles_without = 0, cycles_with_two = 0;
  for (int k = 0; k < 2500; ++k) {
    x = x * 1664525u + 1013904223u;
    const std::int64_t late = k == 0 ? 1900000 : static_cast<std::int64_t>((x >> 8) % 1900000u);
    const std::int64_t t = k * cycle + late;
    m.step(t, Harness::kWall0 + t);
    int n = 0;
    CanFrame f;
    while (m.tx(0).pop(f)) n += f.id == kMasterHeartbeatId ? 1 : 0;
    if (n == 0) ++cycles_without;
    if (n > 1) ++cycles_with_two;
  }
  EXPECT_EQ(cycles_without, 0) << "a cycle without the master heartbeat";
  EXPECT_EQ(cycles_with_two, 0);
  EXPECT_EQ(m.counters().master_heartbeats, 2500u);
}

TEST(MasterHeartbeat, ServoRunsAtTheConfiguredRateOnTheBus) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  std::vector<std::int64_t> at;
  h.on_cycle_frames = [&](const std::vector<CanFrame>& frames) {
    for (const CanFrame& f : frames) {
      if (f.id == kMasterHeartbeatId) at.push_back(h.t);
    }
  };
  h.run(1.0);
  ASSERT_GE(at.size(), 249u);
  EXPECT_LE(at.size(), 251u);
  std::int64_t gap = 0;
  for (std::size_t i = 1; i < at.size(); ++i) gap = std::max(gap, at[i] - at[i - 1]);
  EXPECT_EQ(gap, 4 * Harness::kMs) << "every 4 ms cycle";
  // Every drive watches it with the configured consumer time (0x1016:01 = node 127, 20 ms).
  for (std::size_t i = 0; i < 7; ++i) {
    std::int64_t v = -1;
    ASSERT_TRUE(h.drives.drive(i).read_object(0x1016, 1, v));
    EXPECT_EQ(v, (127 << 16) | h.cfg.master_timeout_ms);
  }
  EXPECT_EQ(h.cfg.master_timeout_ms, 20);
}

TEST(MasterHeartbeat, ASilentDriveStopsByItselfWithinItsConsumerTime) {
  // A cut cable: the drive hears nothing, its own consumer of the master heartbeat must trip
  // (0x6007 = 3: quick stop); the master stops the six others (missing TPDOs).
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.3);
  h.velocity[0] = 2.0;
  h.velocity[3] = 0.1;
  h.run(0.5);
  ASSERT_TRUE(h.master.following());
  sim_drives::SimDrive& w1 = h.drive("wheel_1");
  ASSERT_NEAR(w1.velocity(), 2.0, 1e-3);
  w1.set_silent(true);
  const std::int64_t t0 = h.t;
  ASSERT_TRUE(h.run_until([&] { return w1.master_lost_at_ns() >= 0; }, 1.0));
  const double detect_ms = static_cast<double>(w1.master_lost_at_ns() - t0) / 1e6;
  // The last heartbeat it heard was at most one cycle before the cut.
  EXPECT_GT(detect_ms, h.cfg.master_timeout_ms - 4.0);
  EXPECT_LE(detect_ms, h.cfg.master_timeout_ms + 1.0);
  EXPECT_EQ(w1.state(), Cia402State::kQuickStopActive);
  ASSERT_TRUE(h.run_until([&] { return std::fabs(w1.velocity()) < 1e-6; }, 1.0));
  const double rest_ms = static_cast<double>(h.t - t0) / 1e6;
  // consumer time + v / 0x6085 (2 rad/s at 40 rad/s^2 = 50 ms) + the 1 ms step.
  EXPECT_LE(rest_ms, h.cfg.master_timeout_ms + 50.0 + 2.0);
  std::printf("silent wheel_1 at 2 rad/s: its consumer tripped %.1f ms after the cut, at rest %.1f ms after it\n",
              detect_ms, rest_ms);
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_PEER_LOST);
}

// ---- stale feedback --------------------------------------------------------------------

TEST(StaleFeedback, FrozenFeedbackOfAMovingAxisStopsNamingTheAxis) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.3);
  h.velocity[3] = 0.1;
  h.run(0.5);
  ASSERT_TRUE(h.master.following());
  h.drive("q2").set_feedback_frozen(true);  // TPDOs and statusword go on
  const std::int64_t t0 = h.t;
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.5));
  const double detect_ms = static_cast<double>(h.t - t0) / 1e6;
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_SENSOR_FAULT);
  const std::string d = h.master.stop_detail();
  EXPECT_TRUE(contains(d.c_str(), "q2 (bus 0, node 5)")) << d;
  EXPECT_TRUE(contains(d.c_str(), "feedback frozen")) << d;
  // stale_feedback_cycles (5) unchanged sets after the first frozen one, each a cycle.
  EXPECT_LE(detect_ms, (h.cfg.stale_feedback_cycles + 2) * 4.0) << d;
  ASSERT_FALSE(h.stops.empty());
  EXPECT_EQ(h.stops.back().reason, msg::STOP_SENSOR_FAULT);
  EXPECT_EQ(h.master.counters().stale_feedback, 1u);
  h.run(0.1);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(h.master.axis_state(i), Cia402State::kQuickStopActive) << i;
}

TEST(StaleFeedback, FrozenAtRestThenCommandedStops) {
  // Frozen while standing still is no fault (nothing moves); commanded to move, the axis
  // moves but its feedback does not: the commanded velocity tells.
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.run(0.3);
  for (std::size_t i = 0; i < 7; ++i) h.drives.drive(i).set_feedback_frozen(true);
  h.run(1.0);
  EXPECT_FALSE(h.master.stopped()) << h.master.stop_detail();
  h.velocity.fill(0.2);
  h.velocity[3] = 0.05;
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.5));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_SENSOR_FAULT);
  EXPECT_TRUE(contains(h.master.stop_detail(), "wheel_1")) << h.master.stop_detail();
}

TEST(StaleFeedback, NoStopWhileMovingOrResting) {
  // Motion of every kind the lesson has (accelerating, constant, reversing, slow, resting):
  // live feedback never looks frozen.
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  for (int ms = 0; ms < 6000 && !h.master.stopped(); ++ms) {
    const double s = ms * 1e-3;
    for (std::size_t i = 0; i < 7; ++i) {
      const double amp = h.cfg.axes[i].max_velocity * 0.3;
      // a sine, a plateau (constant velocity: velocity actual settles bit-for-bit), rest
      double v = amp * std::sin(2.0 * M_PI * 0.5 * s + static_cast<double>(i));
      if (s > 2.0 && s < 3.0) v = 0.025;            // just above stale_feedback_velocity
      if (s >= 3.0 && s < 4.0) v = amp;             // a plateau
      if (s >= 4.0 && s < 4.5) v = 0.0;             // rest
      h.velocity[i] = v;
    }
    h.tick();
  }
  EXPECT_FALSE(h.master.stopped()) << h.master.stop_detail();
  EXPECT_EQ(h.master.counters().stale_feedback, 0u);
}

// ---- shutdown ----------------------------------------------------------------------------

TEST(Shutdown, QuickStopsEveryAxisToRestBeforeDisablingAny) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity = {2.0, -1.5, 1.0, 0.15, 0.5, -0.6, 0.4};
  h.run(0.5);
  ASSERT_TRUE(h.master.following());
  std::array<double, 7> v0{};
  for (std::size_t i = 0; i < 7; ++i) v0[i] = h.drives.drive(i).velocity();
  h.master.request_shutdown();  // SIGTERM
  const std::int64_t t0 = h.t;
  std::array<bool, 7> saw_quick_stop{};
  std::array<double, 7> v_at_disable{};
  std::array<std::int64_t, 7> disabled_at{};
  disabled_at.fill(-1);
  while (!h.master.shutdown_complete() && h.t - t0 < 3000 * Harness::kMs) {
    h.tick();
    for (std::size_t i = 0; i < 7; ++i) {
      const sim_drives::SimDrive& d = h.drives.drive(i);
      if (d.state() == Cia402State::kQuickStopActive) saw_quick_stop[i] = true;
      if (disabled_at[i] < 0 && d.state() == Cia402State::kSwitchOnDisabled) {
        disabled_at[i] = h.t;
        v_at_disable[i] = d.velocity();
      }
    }
  }
  ASSERT_TRUE(h.master.shutdown_complete());
  // Bounded: the longest ramp from max_velocity (wheels 15 / 40 = 375 ms) + 0.2 s, the
  // disable and the SDO writes.
  EXPECT_LT(h.t - t0, 1000 * Harness::kMs);
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(kAxisNames[i]);
    EXPECT_TRUE(saw_quick_stop[i]) << "quick stop first";
    ASSERT_GE(disabled_at[i], 0);
    EXPECT_LT(std::fabs(v_at_disable[i]), 0.006) << "disabled while moving (it would coast)";
    // Not disabled before its own ramp could end.
    EXPECT_GE(static_cast<double>(disabled_at[i] - t0) / 1e9,
              std::fabs(v0[i]) / h.cfg.axes[i].quick_stop_deceleration);
    EXPECT_EQ(h.drives.drive(i).nmt_state(), canopen::NmtState::kPreOperational);
  }
  std::printf("shutdown at speed: every axis at rest, disabled %.0f ms after SIGTERM (wheel_1 at 2 rad/s)\n",
              static_cast<double>(disabled_at[0] - t0) / 1e6);
}

TEST(Shutdown, WhileStoppedDisablesOnceAtRest) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.5);
  h.velocity[3] = 0.1;
  h.run(0.5);
  h.streaming = false;  // the command deadline stops it: quick stop in progress
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.2));
  h.master.request_shutdown();
  ASSERT_TRUE(h.run_until([&] { return h.master.shutdown_complete(); }, 2.0));
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(h.drives.drive(i).state(), Cia402State::kSwitchOnDisabled) << i;
    EXPECT_NEAR(h.drives.drive(i).velocity(), 0.0, 1e-6) << i;
  }
}

// ---- restart -----------------------------------------------------------------------------

// A second master on the harness's drives: the restarted servo process.
struct Restarted {
  Harness& h;
  ServoMaster m;
  std::int64_t next_cycle;
  std::vector<StopEvent> stops;
  explicit Restarted(Harness& harness) : h(harness), m(harness.cfg), next_cycle(harness.t) {}
  void exchange() {
    for (int guard = 0; guard < 1000; ++guard) {
      bool any = false;
      CanFrame f;
      while (m.tx(0).pop(f)) {
        any = true;
        h.drives.on_frame(f, h.t);
        m.on_frame(0, f, h.t);
      }
      while (h.drives.out().pop(f)) {
        any = true;
        m.on_frame(0, f, h.t);
      }
      if (!any) break;
    }
    StopEvent s;
    while (m.pop_stop_event(s)) stops.push_back(s);
    ServoEvent e;
    while (m.pop_event(e)) {
    }
  }
  void tick(double v) {
    h.t += Harness::kMs;
    h.drives.step(h.t);
    exchange();
    m.on_command(h.make_command(v), h.t);  // the controller's stream goes on
    if (h.t >= next_cycle) {
      next_cycle += h.cycle_ns;
      m.step(h.t, Harness::kWall0 + h.t);
      exchange();
    }
  }
};

TEST(Restart, ARestartedServoStaysStoppedUntilTheOperatorsReset) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.3);
  h.velocity[3] = 0.1;
  h.run(0.5);
  ASSERT_TRUE(h.master.following());
  // The servo is killed: the old master sends nothing more (its object is simply not stepped).
  // The drives stop by themselves; a new servo process starts and boots them again, while the
  // controller streams fresh, small commands (what would re-enable a servo that is not
  // latched).
  auto r = std::make_unique<Restarted>(h);
  for (int ms = 0; ms < 3000; ++ms) {
    r->tick(0.0);
    for (std::size_t i = 0; i < 7; ++i) {
      ASSERT_NE(h.drives.drive(i).state(), Cia402State::kOperationEnabled)
          << kAxisNames[i] << " enabled " << ms << " ms after the restart, without a reset";
    }
  }
  ASSERT_EQ(r->m.boot_status(), BootStatus::kReady) << r->m.boot_error();
  EXPECT_TRUE(r->m.stopped());
  EXPECT_FALSE(r->m.following());
  ASSERT_FALSE(r->stops.empty());
  EXPECT_EQ(r->stops.front().command, msg::STOP_CMD_STOP) << "the restart is published: the controller holds";
  EXPECT_TRUE(contains(r->stops.front().detail, "until the operator's reset")) << r->stops.front().detail;
  // A reset from anyone else does not release it.
  r->m.on_stop_request(h.stop_command("coach", msg::STOP_CMD_RESET, "reset"), h.t);
  for (int ms = 0; ms < 500; ++ms) r->tick(0.0);
  EXPECT_FALSE(r->m.following());
  // The operator's reset: enabled on the fresh small commands, the stop cleared on DDS.
  r->m.on_stop_request(h.stop_command("operator", msg::STOP_CMD_RESET, "reset"), h.t);
  for (int ms = 0; ms < 1000 && !r->m.following(); ++ms) r->tick(0.0);
  EXPECT_TRUE(r->m.following());
  EXPECT_EQ(r->stops.back().command, msg::STOP_CMD_CLEAR_OWN);
  EXPECT_EQ(r->m.counters().resets, 1u);
}

}  // namespace
}  // namespace dtr::joint_servo
