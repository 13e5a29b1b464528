// The servo's watchdogs (Supervisor), one at a time with a recording sink: a lost heartbeat,
// a drive leaving operational, missing TPDO sets, frozen feedback of a moving axis, a drive
// in fault (reported once, with its EMCY), the command deadline and the freshness a
// re-enable needs; each stop names the axis and the figure; the checks allocate nothing.
#include <gtest/gtest.h>

#include <string>

#include "dtr/canopen/emcy.hpp"
#include "dtr/canopen/pdo.hpp"
#include "dtr/joint_servo/supervisor.hpp"
#include "dtr/testing/malloc_counter.hpp"
#include "recording_sink.hpp"
#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::Cia402State;
using canopen::NmtState;
using testing::RecordingSink;

constexpr std::int64_t kMs = 1000000;
constexpr std::size_t kQ2 = 4;

struct SupervisorBench {
  JointServoConfig cfg = testing::default_servo_config();
  Supervisor sup{cfg};
  Cia402Axis drive{cfg.axes[kQ2], cfg.transition_timeout_s};
  RecordingSink sink;

  void feed(Cia402State state, std::int64_t position, std::int64_t velocity) {
    for (std::size_t n = 0; n < cfg.tpdos.size(); ++n) {
      std::int64_t values[canopen::kMaxPdoEntries] = {};
      const auto& objects = cfg.tpdos[n];
      for (std::size_t k = 0; k < objects.size(); ++k) {
        if (objects[k] == PdoObject::kStatusword) values[k] = canopen::statusword_for(state);
        if (objects[k] == PdoObject::kPositionActual) values[k] = position;
        if (objects[k] == PdoObject::kVelocityActual) values[k] = velocity;
      }
      const CanFrame f = canopen::pack_pdo(canopen::tpdo_cob_id(static_cast<int>(n), cfg.axes[kQ2].node_id),
                                           cfg.tpdo_mapping(n), values);
      drive.on_tpdo(static_cast<int>(n), f, objects, cfg.tpdo_mapping(n), sink);
    }
  }
};

TEST(Supervisor, ALostHeartbeatMarksTheAxisOfflineAndStopsOnce) {
  SupervisorBench b;
  const std::int64_t timeout = static_cast<std::int64_t>(b.cfg.heartbeat_timeout_ms) * kMs;
  b.sup.mark_alive(kQ2, 1000 * kMs);
  b.sup.check_axis(kQ2, b.drive, 1000 * kMs + timeout, b.sink);
  EXPECT_TRUE(b.sink.stops.empty());
  EXPECT_FALSE(b.sup.offline(kQ2));
  b.sup.check_axis(kQ2, b.drive, 1000 * kMs + timeout + 1, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_PEER_LOST);
  EXPECT_EQ(b.sink.stops[0].text, "q2 (bus 0, node 5): heartbeat lost (none for 350 ms)");
  EXPECT_TRUE(b.sup.offline(kQ2));
  EXPECT_TRUE(b.sup.needs_boot(kQ2));
  EXPECT_EQ(b.sink.counters().heartbeats_lost, 1u);
  b.sup.check_axis(kQ2, b.drive, 2000 * kMs + timeout, b.sink);
  EXPECT_EQ(b.sink.stops.size(), 1u) << "lost once";
}

TEST(Supervisor, LeavingOperationalIsADriveFaultExceptAtShutdown) {
  SupervisorBench b;
  EXPECT_EQ(b.sup.on_heartbeat(kQ2, NmtState::kOperational, 0), NmtState::kBootUp);
  const NmtState before = b.sup.on_heartbeat(kQ2, NmtState::kPreOperational, 100 * kMs);
  EXPECT_EQ(before, NmtState::kOperational);
  b.sup.check_nmt(kQ2, NmtState::kOperational, NmtState::kOperational, false, 100 * kMs, b.sink);
  EXPECT_TRUE(b.sink.stops.empty());
  b.sup.check_nmt(kQ2, before, NmtState::kPreOperational, /*shutting_down=*/true, 100 * kMs, b.sink);
  EXPECT_TRUE(b.sink.stops.empty());
  EXPECT_TRUE(b.sup.needs_boot(kQ2));
  b.sup.set_needs_boot(kQ2, false);
  b.sup.check_nmt(kQ2, before, NmtState::kPreOperational, false, 100 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_DRIVE_FAULT);
  EXPECT_EQ(b.sink.stops[0].text, "q2 (bus 0, node 5) left operational (heartbeat: pre-operational)");
  EXPECT_TRUE(b.sup.needs_boot(kQ2));
}

TEST(Supervisor, MissingTpdoSetsPastTheLimitLoseTheAxis) {
  SupervisorBench b;
  const int limit = b.cfg.tpdo_timeout_cycles;
  for (int k = 0; k < limit; ++k) b.sup.on_tpdo_set(kQ2, false, b.drive, false, 0.0, false, k * 4 * kMs, b.sink);
  EXPECT_TRUE(b.sink.stops.empty());
  b.sup.on_tpdo_set(kQ2, true, b.drive, false, 0.0, false, 0, b.sink);  // one complete set: count again
  EXPECT_EQ(b.sup.missed_cycles(kQ2), 0);
  for (int k = 0; k <= limit; ++k) b.sup.on_tpdo_set(kQ2, false, b.drive, false, 0.0, false, k * 4 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_PEER_LOST);
  EXPECT_EQ(b.sink.stops[0].text, "q2 (bus 0, node 5): no TPDO for " + std::to_string(limit + 1) + " SYNC cycles");
  EXPECT_TRUE(b.sup.offline(kQ2));
  EXPECT_EQ(b.sink.counters().tpdo_missed, static_cast<std::uint64_t>(2 * limit + 1));
  // At shutdown the drives go pre-operational on our request: counted, no stop.
  SupervisorBench c;
  for (int k = 0; k <= 2 * limit; ++k) c.sup.on_tpdo_set(kQ2, false, c.drive, false, 0.0, true, 0, c.sink);
  EXPECT_TRUE(c.sink.stops.empty());
  EXPECT_FALSE(c.sup.offline(kQ2));
}

TEST(Supervisor, FrozenFeedbackOfAFollowingMovingAxisStops) {
  SupervisorBench b;
  b.feed(Cia402State::kOperationEnabled, 5000, 0);
  const int cycles = b.cfg.stale_feedback_cycles;
  // The first set gives the reference, then `cycles` unchanged sets while commanded 0.5 rad/s.
  for (int k = 0; k < cycles; ++k) b.sup.on_tpdo_set(kQ2, true, b.drive, true, 0.5, false, k * 4 * kMs, b.sink);
  EXPECT_TRUE(b.sink.stops.empty());
  b.sup.on_tpdo_set(kQ2, true, b.drive, true, 0.5, false, cycles * 4 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_SENSOR_FAULT);
  EXPECT_EQ(b.sink.stops[0].text, "q2 (bus 0, node 5): feedback frozen (position, velocity unchanged " +
                                      std::to_string(cycles) + " cycles; commanded 0.50, measured 0.00)");
  EXPECT_EQ(b.sink.counters().stale_feedback, 1u);

  // Not following, at rest, or moving: no stop.
  SupervisorBench c;
  c.feed(Cia402State::kOperationEnabled, 5000, 0);
  for (int k = 0; k < 3 * cycles; ++k) c.sup.on_tpdo_set(kQ2, true, c.drive, false, 0.5, false, 0, c.sink);
  for (int k = 0; k < 3 * cycles; ++k) c.sup.on_tpdo_set(kQ2, true, c.drive, true, 0.0, false, 0, c.sink);
  for (int k = 0; k < 3 * cycles; ++k) {
    c.feed(Cia402State::kOperationEnabled, 5000 + 100 * k, 100000);
    c.sup.on_tpdo_set(kQ2, true, c.drive, true, 0.5, false, 0, c.sink);
  }
  EXPECT_TRUE(c.sink.stops.empty());
}

TEST(Supervisor, ADriveInFaultStopsOnceWithItsEmcy) {
  SupervisorBench b;
  b.sup.mark_alive(kQ2, 0);
  canopen::Emcy e;
  e.error_code = 0x7310;
  b.sup.on_emcy(kQ2, canopen::encode_emcy(b.cfg.axes[kQ2].node_id, e), b.sink);
  EXPECT_EQ(b.sup.emcy_code(kQ2), 0x7310);
  EXPECT_EQ(b.sink.counters().emcy, 1u);
  EXPECT_TRUE(b.sink.logged("q2 (bus 0, node 5): EMCY "));
  b.feed(Cia402State::kFault, 0, 0);
  b.sup.check_axis(kQ2, b.drive, kMs, b.sink);
  b.sup.check_axis(kQ2, b.drive, 2 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_DRIVE_FAULT);
  EXPECT_EQ(b.sink.stops[0].text, "q2 (bus 0, node 5) in fault: EMCY " + std::string(b.sup.emcy_text(kQ2)));
  // A fault reset in progress is no new fault; after the enable clears the report it is.
  b.drive.prepare_enable();
  b.sup.clear_fault_report(kQ2);
  b.sup.check_axis(kQ2, b.drive, 3 * kMs, b.sink);
  EXPECT_EQ(b.sink.stops.size(), 1u);
  b.drive.clear_watch();
  b.sup.check_axis(kQ2, b.drive, 4 * kMs, b.sink);
  EXPECT_EQ(b.sink.stops.size(), 2u);
  // EMCY error reset: the statusword names the fault.
  e.error_code = 0;
  b.sup.on_emcy(kQ2, canopen::encode_emcy(b.cfg.axes[kQ2].node_id, e), b.sink);
  EXPECT_TRUE(b.sink.logged("EMCY error reset"));
  b.sup.clear_fault_report(kQ2);
  b.sup.check_axis(kQ2, b.drive, 5 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 3u);
  EXPECT_NE(b.sink.stops[2].text.find("in fault (statusword 0x"), std::string::npos) << b.sink.stops[2].text;
}

TEST(Supervisor, TheCommandDeadlineAndAFreshStream) {
  SupervisorBench b;
  const auto timeout = static_cast<std::int64_t>(b.cfg.command_timeout_s * 1e9);
  const auto fresh = static_cast<std::int64_t>(b.cfg.resume_fresh_s * 1e9);
  b.sup.check_command(false, 0, b.sink);
  EXPECT_TRUE(b.sink.stops.empty()) << "not enabling: no deadline";
  b.sup.check_command(true, 0, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_STALE_INPUT);
  EXPECT_NE(b.sink.stops[0].text.find("no joint command for 0 ms"), std::string::npos) << b.sink.stops[0].text;
  std::int64_t t = 10 * kMs;
  for (; t < 10 * kMs + fresh; t += kMs) {
    b.sup.on_command(t);
    EXPECT_FALSE(b.sup.stream_fresh(t));
  }
  b.sup.on_command(t);
  EXPECT_TRUE(b.sup.stream_fresh(t));
  b.sup.check_command(true, t + timeout, b.sink);
  EXPECT_EQ(b.sink.stops.size(), 1u);
  EXPECT_FALSE(b.sup.stream_fresh(t + timeout + 1));
  b.sup.check_command(true, t + timeout + 1, b.sink);
  EXPECT_EQ(b.sink.stops.size(), 2u);
  // After a gap the stream starts over; a stop flag breaks it.
  t += timeout + 1;
  b.sup.on_command(t);
  EXPECT_FALSE(b.sup.stream_fresh(t + kMs));
  b.sup.drop_command();
  EXPECT_FALSE(b.sup.stream_fresh(t + fresh));
}

class CountingSink final : public ServoSink {
 public:
  void stop(msg::StopReason, std::int64_t, const char*) noexcept override { ++stops; }
  void log(ServoEvent::Level, const char*) noexcept override { ++logs; }
  int stops = 0, logs = 0;
};

TEST(Supervisor, TheChecksAllocateNothing) {
  SupervisorBench b;
  CountingSink sink;
  b.feed(Cia402State::kFault, 5000, 0);
  canopen::Emcy e;
  e.error_code = 0x7310;
  const CanFrame emcy = canopen::encode_emcy(b.cfg.axes[kQ2].node_id, e);
  dtr::testing::MallocCounter counter;
  for (int k = 0; k < 100; ++k) {
    const std::int64_t t = k * 4 * kMs;
    b.sup.on_heartbeat(kQ2, NmtState::kOperational, t);
    b.sup.on_emcy(kQ2, emcy, sink);
    b.sup.on_command(t);
    b.sup.on_tpdo_set(kQ2, k % 2 == 0, b.drive, true, 0.5, false, t, sink);
    b.sup.check_axis(kQ2, b.drive, t + 1000 * kMs, sink);
    b.sup.check_command(true, t + 1000 * kMs, sink);
    b.sup.clear_fault_report(kQ2);
    b.sup.set_offline(kQ2, false);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(sink.stops, 100);
  EXPECT_GT(sink.logs, 0);
}

}  // namespace
}  // namespace dtr::joint_servo
