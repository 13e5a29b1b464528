// The servo core against emulated drives in virtual time: boot and its errors, the CiA 402
// enable sequence one transition at a time, commands to RPDOs and TPDOs to joint states,
// and every stop path (drive fault mid-motion, refused transitions, a drive gone silent,
// lost frames, command deadline, stop requests, bus-off) with the reset rules.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dtr/canopen/bus_error.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/canopen/pdo.hpp"
#include "dtr/canopen/sync.hpp"
#include "dtr/testing/malloc_counter.hpp"
#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::Cia402State;
using testing::Harness;

bool contains(const char* text, const char* part) { return std::strstr(text, part) != nullptr; }

const StopEvent* last_active_stop(const Harness& h) {
  for (auto it = h.stops.rbegin(); it != h.stops.rend(); ++it) {
    if (it->command == msg::STOP_CMD_STOP) return &*it;
  }
  return nullptr;
}

TEST(ServoMaster, BootsConfiguresAndStaysDisabledWithoutCommands) {
  Harness h;
  ASSERT_TRUE(h.run_until([&] { return h.booted(); }, 3.0)) << h.master.boot_error();
  h.run(0.2);
  EXPECT_TRUE(h.master.sync_active());
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_TRUE(h.master.axis_online(i));
    EXPECT_EQ(h.master.axis_state(i), Cia402State::kSwitchOnDisabled) << i;
  }
  // The boot configured every drive as the configuration says.
  for (std::size_t i = 0; i < 7; ++i) {
    const auto& d = h.drives.drive(i);
    std::int64_t v = 0;
    ASSERT_TRUE(d.read_object(canopen::od::kModesOfOperation, 0, v));
    EXPECT_EQ(v, canopen::od::kModeCsv);
    EXPECT_EQ(d.heartbeat_ms(), 100);
    ASSERT_TRUE(d.read_object(0x1A00, 0, v));
    EXPECT_EQ(v, 2);
    ASSERT_TRUE(d.read_object(0x1A00, 1, v));
    EXPECT_EQ(v, 0x60410010);
    ASSERT_TRUE(d.read_object(0x1A01, 2, v));
    EXPECT_EQ(v, 0x60770010);
    ASSERT_TRUE(d.read_object(0x1600, 2, v));
    EXPECT_EQ(v, 0x60FF0020);
    ASSERT_TRUE(d.read_object(0x1016, 1, v));
    EXPECT_EQ(v, (127 << 16) | 20);
    ASSERT_TRUE(d.read_object(0x1802, 1, v));
    EXPECT_NE(v & canopen::kPdoCobInvalid, 0) << "unused TPDO3 disabled";
    EXPECT_EQ(d.nmt_state(), canopen::NmtState::kOperational);
  }
  EXPECT_GT(h.drives.drive(0).syncs(), 40u);
  // It starts stopped until the operator's reset (published, so the controller holds too).
  ASSERT_EQ(h.stops.size(), 2u);  // at the start, and again once booted
  EXPECT_EQ(h.stops[1].command, msg::STOP_CMD_STOP);
  EXPECT_EQ(h.stops[1].reason, msg::STOP_INTERNAL);
  EXPECT_EQ(h.stops[0].command, msg::STOP_CMD_STOP);
  EXPECT_EQ(h.stops[0].reason, msg::STOP_INTERNAL);
  EXPECT_NE(std::string(h.stops[0].detail).find("until the operator's reset"), std::string::npos);
  EXPECT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.counters().stops, 0u);
  EXPECT_EQ(h.master.joint_state().drive_state()[3], msg::DRIVE_SWITCH_ON_DISABLED);
}

TEST(ServoMaster, WrongProductCodeFailsTheBootNamingDriveAndValues) {
  auto drives = testing::default_drive_configs();
  drives[4].product_code = 0x1234;
  Harness h(testing::default_servo_config(), drives);
  h.run(0.5);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("q2 (bus 0, node 5)"), std::string::npos) << e;
  EXPECT_NE(e.find("product code"), std::string::npos) << e;
  EXPECT_NE(e.find("0x00001234"), std::string::npos) << e;
  EXPECT_NE(e.find("0x00000402"), std::string::npos) << e;
}

TEST(ServoMaster, ADriveThatNeverBootsFailsTheBootAfterTheTimeout) {
  auto cfg = testing::default_servo_config();
  cfg.bootup_timeout_s = 0.3;
  Harness h(cfg);
  h.drive("wheel_3").set_silent(true);
  h.run(0.5);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("wheel_3"), std::string::npos) << e;
  EXPECT_NE(e.find("no boot-up message"), std::string::npos) << e;
}

TEST(ServoMaster, AnSdoAbortDuringConfigurationFailsTheBootWithTheAbortReason) {
  auto cfg = testing::default_servo_config();
  cfg.quick_stop_option = 9;  // not validated here on purpose: the drive refuses the value
  Harness h(cfg);
  h.run(0.5);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("wheel_1 (bus 0, node 1)"), std::string::npos) << e;
  EXPECT_NE(e.find("0x605A"), std::string::npos) << e;
  EXPECT_NE(e.find("0x06090030 invalid value for parameter"), std::string::npos) << e;
}

TEST(ServoMaster, EnableSequenceIsOneTransitionPerCycle) {
  Harness h;
  ASSERT_TRUE(h.boot_and_reset());
  std::vector<Cia402State> states;
  std::vector<std::uint16_t> controlwords;
  h.on_cycle_frames = [&](const std::vector<CanFrame>& frames) {
    for (const CanFrame& f : frames) {
      if (f.id == canopen::rpdo_cob_id(0, 5)) controlwords.push_back(canopen::get_u16(f.data.data()));
    }
  };
  h.stream(0.0);
  for (int i = 0; i < 200 && !h.master.following(); ++i) {
    h.run(0.004);
    states.push_back(h.master.axis_state(4));
  }
  ASSERT_TRUE(h.master.following());
  // Distinct successive states seen by the master for q2.
  std::vector<Cia402State> distinct;
  for (Cia402State s : states) {
    if (distinct.empty() || distinct.back() != s) distinct.push_back(s);
  }
  const std::vector<Cia402State> expected = {Cia402State::kSwitchOnDisabled, Cia402State::kReadyToSwitchOn,
                                             Cia402State::kSwitchedOn, Cia402State::kOperationEnabled};
  EXPECT_EQ(distinct, expected);
  // Controlwords: disable voltage while waiting, then 0x06, 0x07, 0x0F, each once per step.
  std::vector<std::uint16_t> cw;
  for (std::uint16_t c : controlwords) {
    if (cw.empty() || cw.back() != c) cw.push_back(c);
  }
  const std::vector<std::uint16_t> expected_cw = {0x0000, 0x0006, 0x0007, 0x000F};
  EXPECT_EQ(cw, expected_cw);
}

TEST(ServoMaster, CommandsGoOutAsRpdosAndTpdosComeBackAsJointStates) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  std::vector<CanFrame> cycle;
  h.on_cycle_frames = [&](const std::vector<CanFrame>& f) { cycle = f; };
  h.velocity = {1.0, -1.0, 0.5, 0.1, 0.2, -0.3, 0.4};
  h.run(0.5);
  ASSERT_TRUE(h.master.following());
  // One RPDO per drive, then one SYNC, in that order, then the master heartbeat (every cycle).
  ASSERT_EQ(cycle.size(), 9u);
  EXPECT_EQ(cycle[8].id, 0x700u + 127u);
  for (std::size_t i = 0; i < 7; ++i) {
    const CanFrame& f = cycle[i];
    EXPECT_EQ(f.id, canopen::rpdo_cob_id(0, static_cast<std::uint8_t>(i + 1)));
    ASSERT_EQ(f.dlc, 6);
    EXPECT_EQ(canopen::get_u16(f.data.data()), 0x000F);
    const std::int32_t target = static_cast<std::int32_t>(canopen::get_u32(&f.data[2]));
    EXPECT_EQ(target, std::lround(h.velocity[i] * h.cfg.axes[i].velocity_counts_per_unit)) << i;
  }
  EXPECT_EQ(cycle[7].id, canopen::kSyncCobId);
  EXPECT_EQ(cycle[7].dlc, 0);
  // The drives follow (first order, 20 ms) and the state reports it in SI units.
  const msg::JointState& s = h.master.joint_state();
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(s.velocity()[i], h.velocity[i], 1e-4) << i;
    EXPECT_EQ(s.drive_state()[i], msg::DRIVE_OPERATION_ENABLED);
    EXPECT_NEAR(s.position()[i], h.drive(kAxisNames[i]).position(), 2.0 * std::fabs(h.velocity[i]) * 0.004 + 1e-5);
  }
  EXPECT_GT(s.position()[0], 0.3);
  // Effort: damping * velocity at steady state, per mille of the rated torque.
  EXPECT_NEAR(s.effort()[0], 0.2 * 1.0, 0.03);
  EXPECT_EQ(s.header().stamp_ns() > Harness::kWall0, true);
}

// issue 18: implausible TPDO contents are not trusted. A statusword that is no CiA 402 state
// or an actual velocity far beyond the axis's maximum (a foreign or corrupt frame with the
// drive's COB-ID) is counted and dropped: the drive's state and the joint state are the real
// TPDOs', and nothing stops.
TEST(ServoMaster, ATpdoWithImpossibleContentsIsDroppedAndCounted) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.0);
  h.velocity[0] = 0.5;
  h.run(0.3);
  ASSERT_TRUE(h.master.following());
  const std::size_t stops = h.stops.size();
  const double v0 = h.master.joint_state().velocity()[0];
  // TPDO1 (statusword, position) with statusword 0x0001: no CiA 402 state.
  std::int64_t sw[2] = {0x0001, 12345};
  h.master.on_frame(0, canopen::pack_pdo(canopen::tpdo_cob_id(0, 1), h.cfg.tpdo_mapping(0), sw), h.t);
  // TPDO2 (velocity, torque) with a velocity of 2^31 - 1 counts.
  std::int64_t vel[2] = {0x7FFFFFFF, 0};
  h.master.on_frame(0, canopen::pack_pdo(canopen::tpdo_cob_id(1, 1), h.cfg.tpdo_mapping(1), vel), h.t);
  EXPECT_EQ(h.master.counters().implausible_tpdos, 2u);
  EXPECT_EQ(h.master.axis_state(0), canopen::Cia402State::kOperationEnabled);
  h.run(0.05);
  EXPECT_TRUE(h.master.following());
  EXPECT_EQ(h.stops.size(), stops);
  EXPECT_NEAR(h.master.joint_state().velocity()[0], v0, 1e-3);
  // A plausible one (the drive's real statusword) is taken as before.
  EXPECT_EQ(h.master.counters().implausible_tpdos, 2u);
}

TEST(ServoMaster, CommandsAboveTheLimitAreClamped) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.0);
  h.velocity[3] = 5.0;  // q1 limit 0.2 m/s
  h.run(0.4);
  EXPECT_NEAR(h.master.joint_state().velocity()[3], 0.2, 1e-3);
  EXPECT_GT(h.master.counters().clamped_targets, 0u);
}

TEST(ServoMaster, FaultMidMotionQuickStopsEveryDriveInTheSameCycle) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.5);
  h.velocity[3] = 0.1;
  h.run(0.3);
  ASSERT_TRUE(h.master.following());
  ASSERT_GT(h.drive("q2").velocity(), 0.4);

  std::vector<std::vector<CanFrame>> cycles;
  h.on_cycle_frames = [&](const std::vector<CanFrame>& f) { cycles.push_back(f); };
  h.drive("q2").inject_fault(h.t, h.drives.out());  // EMCY 0x2310, fault reaction, fault
  h.run(0.05);
  ASSERT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_DRIVE_FAULT);
  const StopEvent* s = last_active_stop(h);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->reason, msg::STOP_DRIVE_FAULT);
  EXPECT_TRUE(contains(s->detail, "q2")) << s->detail;
  EXPECT_TRUE(contains(s->detail, "0x2310 continuous over-current")) << s->detail;
  // The first cycle after the stop carries quick stop (0x02) for all seven drives, zero target.
  bool found = false;
  for (const auto& frames : cycles) {
    int quick = 0;
    for (const CanFrame& f : frames) {
      if ((f.id & 0x780) == 0x200 && canopen::get_u16(f.data.data()) == canopen::kCwQuickStop) {
        ++quick;
        EXPECT_EQ(canopen::get_u32(&f.data[2]), 0u);
      }
    }
    if (quick > 0) {
      EXPECT_EQ(quick, 6) << "all drives but the faulted one in the same cycle";
      found = true;
      break;
    }
  }
  EXPECT_TRUE(found);
  h.run(0.5);
  for (std::size_t i = 0; i < 7; ++i) {
    const Cia402State st = h.master.axis_state(i);
    if (i == 4) {
      EXPECT_EQ(st, Cia402State::kFault);
    } else {
      EXPECT_EQ(st, Cia402State::kQuickStopActive) << i;
    }
    EXPECT_NEAR(h.drives.drive(i).velocity(), 0.0, 1e-6) << i;
  }
  EXPECT_EQ(h.master.joint_state().error_code()[4], 0x2310);
  EXPECT_EQ(h.master.joint_state().drive_state()[4], msg::DRIVE_FAULT);
}

TEST(ServoMaster, NoReEnableUntilResetAndFreshCommands) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drive("wheel_1").inject_fault(h.t, h.drives.out());
  h.run(0.2);
  ASSERT_TRUE(h.master.stopped());
  // Fresh commands alone: stays stopped.
  h.run(1.0);
  EXPECT_TRUE(h.master.stopped());
  EXPECT_FALSE(h.master.following());
  // A reset without commands: stays stopped.
  h.streaming = false;
  h.run(0.1);
  h.reset();
  h.run(0.5);
  EXPECT_TRUE(h.master.stopped());
  // Commands resume, but too fast for a re-enable: still stopped.
  h.stream(1.0);
  h.run(0.5);
  EXPECT_TRUE(h.master.stopped());
  // Near-zero commands: re-enabled (fault reset, then 2, 3, 4), the stop is cleared on DDS.
  h.velocity.fill(0.0);
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
  EXPECT_EQ(h.master.joint_state().error_code()[0], 0);  // EMCY error reset
  ASSERT_FALSE(h.stops.empty());
  EXPECT_EQ(h.stops.back().command, msg::STOP_CMD_CLEAR_OWN);
  EXPECT_EQ(h.master.counters().resets, 2u);  // the start's and this one
}

// Only the operator may reset (docs/safety.md): a reset from any other component is refused,
// counted and reported, and the servo stays stopped; the operator's then re-enables.
TEST(ServoMaster, AResetFromAnotherSourceThanTheOperatorIsRefused) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drive("q4").inject_fault(h.t, h.drives.out());
  h.run(0.2);
  ASSERT_TRUE(h.master.stopped());
  h.velocity.fill(0.0);
  for (const char* who : {"admittance", "coach", "launcher", "monitor", ""}) {
    h.master.on_stop_request(h.stop_command(who, msg::STOP_CMD_RESET, "reset"), h.t);
  }
  h.run(0.5);
  EXPECT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.counters().resets_refused, 5u);
  EXPECT_EQ(h.master.counters().resets, 1u);  // + the start's
  bool reported = false;
  for (const auto& e : h.events) reported = reported || contains(e.text, "only the operator may reset");
  EXPECT_TRUE(reported);
  h.reset();
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
  EXPECT_EQ(h.master.counters().resets, 2u);  // + the start's
}

// The reset acknowledges the stops that came before it: a stop request arriving after it,
// while the servo still waits to re-enable, needs a new reset.
TEST(ServoMaster, AStopRequestAfterTheResetNeedsANewReset) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.master.on_stop_request(h.stop_request("admittance", true, "force limit", msg::STOP_FORCE_LIMIT), h.t);
  h.run(0.05);
  ASSERT_TRUE(h.master.stopped());
  h.velocity.fill(0.0);
  h.reset();
  h.master.on_stop_request(h.stop_request("ft_sensor", true, "status", msg::STOP_SENSOR_FAULT), h.t);
  h.master.on_stop_request(h.stop_request("admittance", false, "cleared"), h.t);
  h.master.on_stop_request(h.stop_request("ft_sensor", false, "cleared"), h.t);
  h.run(1.0);
  EXPECT_TRUE(h.master.stopped());
  EXPECT_FALSE(h.master.following());
  h.reset();
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
  EXPECT_EQ(h.master.counters().resets, 3u);  // + the start's
}

// Safety inputs act on arrival: the stamp of a stop request is never read, so a sender whose
// clock is ahead (clock skew between boards) stops the drives in the same cycle, and a reset
// from a sender whose clock is behind still resets (what counts is that it came after the stop).
TEST(ServoMaster, StopRequestsActOnArrivalWhateverTheirStamp) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  msg::StopRequest future = h.stop_request("admittance", true, "clock ahead", msg::STOP_FORCE_LIMIT);
  future.header().stamp_ns(Harness::kWall0 + h.t + 3'600'000'000'000LL);  // one hour ahead
  h.master.on_stop_request(future, h.t);
  EXPECT_TRUE(h.master.stopped());  // at once, before the next cycle
  EXPECT_FALSE(h.master.following());
  h.run(0.2);
  EXPECT_NE(h.master.axis_state(0), Cia402State::kOperationEnabled);
  msg::StopRequest clear = h.stop_request("admittance", false, "cleared");
  clear.header().stamp_ns(Harness::kWall0 + h.t + 3'600'000'000'000LL);
  h.master.on_stop_request(clear, h.t);
  msg::StopRequest reset = h.stop_command("operator", msg::STOP_CMD_RESET, "reset");
  reset.header().stamp_ns(Harness::kWall0 - 3'600'000'000'000LL);  // one hour behind
  h.velocity.fill(0.0);
  h.master.on_stop_request(reset, h.t);
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
  EXPECT_EQ(h.master.counters().resets, 2u);  // + the start's
  EXPECT_EQ(h.master.counters().resets_refused, 0u);
}

TEST(ServoMaster, PersistentFaultRefusesTheFaultResetAndStopsAgain) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drive("q3").inject_fault(h.t, h.drives.out(), 0x4310, true);
  h.run(0.3);
  ASSERT_TRUE(h.master.stopped());
  h.reset();
  // Re-enable starts (fault reset), the drive refuses it: stopped again after the timeout.
  ASSERT_TRUE(h.run_until([&] { return !h.master.stopped(); }, 0.5));
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 1.5));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_DRIVE_FAULT);
  EXPECT_TRUE(contains(h.master.stop_detail(), "q3")) << h.master.stop_detail();
  EXPECT_TRUE(contains(h.master.stop_detail(), "refused 'fault reset'") ||
              contains(h.master.stop_detail(), "excess drive temperature"))
      << h.master.stop_detail();
  EXPECT_FALSE(h.master.following());
}

struct RefusalCase {
  canopen::Cia402Command command;
  const char* name;
  Cia402State stuck_in;
};

class Refusal : public ::testing::TestWithParam<RefusalCase> {};

TEST_P(Refusal, ARefusedTransitionStopsWithTheDriveAndState) {
  const RefusalCase c = GetParam();
  Harness h;
  h.drive("wheel_2").refuse(c.command);
  ASSERT_TRUE(h.boot_and_reset());
  h.stream(0.0);
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped() && h.master.stop_reason() == msg::STOP_DRIVE_FAULT; }, 2.0));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_DRIVE_FAULT);
  const std::string d = h.master.stop_detail();
  EXPECT_NE(d.find("wheel_2"), std::string::npos) << d;
  EXPECT_NE(d.find(std::string("refused '") + c.name + "'"), std::string::npos) << d;
  EXPECT_NE(d.find(canopen::cia402_state_name(c.stuck_in)), std::string::npos) << d;
  EXPECT_FALSE(h.master.following());
  // The others were brought back to a safe state, none is enabled.
  h.run(0.3);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NE(h.master.axis_state(i), Cia402State::kOperationEnabled);
}

INSTANTIATE_TEST_SUITE_P(
    EveryEnableStep, Refusal,
    ::testing::Values(RefusalCase{canopen::Cia402Command::kShutdown, "shutdown", Cia402State::kSwitchOnDisabled},
                      RefusalCase{canopen::Cia402Command::kSwitchOn, "switch on", Cia402State::kReadyToSwitchOn},
                      RefusalCase{canopen::Cia402Command::kEnableOperation, "enable operation",
                                  Cia402State::kSwitchedOn}));

TEST(ServoMaster, ARefusedQuickStopIsEscalatedToDisableVoltage) {
  Harness h;
  h.drive("q1").refuse(canopen::Cia402Command::kQuickStop);
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.master.on_stop_request(h.stop_request("coach", true, "lesson aborted"), h.t);
  h.run(1.0);
  ASSERT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.axis_state(3), Cia402State::kSwitchOnDisabled);  // disable voltage
  EXPECT_EQ(h.master.axis_state(0), Cia402State::kQuickStopActive);
  bool escalated = false;
  for (const auto& e : h.events) escalated = escalated || contains(e.text, "did not reach quick stop");
  EXPECT_TRUE(escalated);
}

TEST(ServoMaster, ADriveGoneSilentIsLostAndReconfiguredAfterTheReset) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.3);
  h.run(0.2);
  h.drive("q3").set_silent(true);
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.5));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_PEER_LOST);
  EXPECT_TRUE(contains(h.master.stop_detail(), "q3")) << h.master.stop_detail();
  // Missing TPDOs (5 cycles = 20 ms) are seen before the heartbeat timeout (350 ms).
  EXPECT_TRUE(contains(h.master.stop_detail(), "no TPDO")) << h.master.stop_detail();
  h.run(0.5);
  EXPECT_EQ(h.master.joint_state().drive_state()[5], msg::DRIVE_OFFLINE);
  // The silent drive's own consumer (master heartbeat lost) quick-stopped it (0x6007 = 3); the
  // others were stopped by the master.
  EXPECT_EQ(h.drive("q3").state(), Cia402State::kQuickStopActive);
  EXPECT_NEAR(h.drive("q3").velocity(), 0.0, 1e-6);
  EXPECT_EQ(h.drive("q3").error_code(), 0x8130);
  h.velocity.fill(0.0);
  h.drive("q3").set_silent(false);
  h.reset();
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 3.0));
  EXPECT_EQ(h.master.counters().resets, 2u);  // + the start's
  EXPECT_TRUE(h.master.axis_online(5));
}

TEST(ServoMaster, LostHeartbeatAloneStopsTheDrives) {
  // TPDOs flow but the heartbeat stops (a drive whose producer time was reset to 0).
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drives.on_frame(canopen::CanFrame::make(0x605, {0x2B, 0x17, 0x10, 0x00, 0, 0, 0, 0}), h.t);
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 1.0));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_PEER_LOST);
  EXPECT_TRUE(contains(h.master.stop_detail(), "heartbeat lost")) << h.master.stop_detail();
  EXPECT_TRUE(contains(h.master.stop_detail(), "q2")) << h.master.stop_detail();
  EXPECT_EQ(h.master.counters().heartbeats_lost, 1u);
}

TEST(ServoMaster, OccasionalLostFramesAreToleratedAndCounted) {
  Harness h(testing::default_servo_config(), testing::default_drive_configs(), 42);
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drives.set_loss(0.01, 0.01);
  h.velocity.fill(0.2);
  h.run(3.0);
  EXPECT_TRUE(h.master.following()) << h.master.stop_detail();
  EXPECT_GT(h.drives.lost_frames(), 10u);
  EXPECT_GT(h.master.counters().tpdo_missed, 0u);
}

TEST(ServoMaster, SustainedFrameLossStops) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drives.set_loss(0.0, 0.9);
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 1.0));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_PEER_LOST);
}

TEST(ServoMaster, MissedCommandDeadlineStops) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.4);
  h.run(0.2);
  const std::int64_t t0 = h.t;
  h.streaming = false;
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.2));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_STALE_INPUT);
  EXPECT_LE(h.t - t0, static_cast<std::int64_t>((0.02 + 0.004 + 0.001) * 1e9));
  const StopEvent* s = last_active_stop(h);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->reason, msg::STOP_STALE_INPUT);
  h.run(0.5);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(h.drives.drive(i).velocity(), 0.0, 1e-6);
}

TEST(ServoMaster, StopRequestsAndTheCommandStopFlag) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  // Our own stop requests are ignored.
  h.master.on_stop_request(h.stop_request("joint_servo", true, "echo"), h.t);
  h.run(0.05);
  EXPECT_FALSE(h.master.stopped());
  // Another component's request stops, with its reason, and is not re-published by us.
  const std::size_t published = h.stops.size();
  h.master.on_stop_request(h.stop_request("admittance", true, "force limit", msg::STOP_FORCE_LIMIT), h.t);
  h.run(0.05);
  ASSERT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_FORCE_LIMIT);
  EXPECT_EQ(h.stops.size(), published);
  // Reset while the admittance still asserts its stop: no re-enable.
  h.reset();
  h.run(0.5);
  EXPECT_TRUE(h.master.stopped());
  // The admittance clears its request: re-enabled (the reset is still valid).
  h.master.on_stop_request(h.stop_request("admittance", false, "cleared"), h.t);
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
  // The stop flag of a joint command.
  msg::JointCommand c = h.make_command(0.0);
  c.stop(true);
  h.master.on_command(c, h.t);
  h.run(0.02);
  EXPECT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_OPERATOR);
}

TEST(ServoMaster, InvalidCommandsStop) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  msg::JointCommand c = h.make_command(0.0);
  c.mode(msg::MODE_TORQUE);
  h.master.on_command(c, h.t);
  h.run(0.01);
  ASSERT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_INVALID_INPUT);
  EXPECT_TRUE(contains(h.master.stop_detail(), "csv")) << h.master.stop_detail();
}

TEST(ServoMaster, BusOffStopsAndAsksForRecovery) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.master.on_frame(0, canopen::make_error_frame(canopen::kErrBusOff), h.t);
  // Off the bus, the controller hears nobody.
  for (std::size_t i = 0; i < 7; ++i) h.drives.drive(i).set_silent(true);
  h.run(0.01);
  ASSERT_TRUE(h.master.stopped());
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_BUS_FAULT);
  EXPECT_TRUE(contains(h.master.stop_detail(), "bus-off")) << h.master.stop_detail();
  h.run(0.2);
  EXPECT_TRUE(h.master.take_bus_recovery_request(0));
  EXPECT_FALSE(h.master.take_bus_recovery_request(0));
  // Error-passive is reported, not a stop.
  Harness h2;
  ASSERT_TRUE(h2.boot_and_enable(0.0));
  h2.master.on_frame(0, canopen::make_error_frame(canopen::kErrController, canopen::kCtrlTxPassive), h2.t);
  h2.run(0.05);
  EXPECT_FALSE(h2.master.stopped());
  EXPECT_EQ(h2.master.counters().error_passive, 1u);
}

TEST(ServoMaster, ARebootedDriveIsReconfiguredAndTheServoStops) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.drive("wheel_3").power_cycle(h.t);
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.5));
  EXPECT_EQ(h.master.stop_reason(), msg::STOP_DRIVE_FAULT);
  h.run(0.5);
  EXPECT_TRUE(h.master.axis_online(2));  // reconfigured in the background
  std::int64_t mode = 0;
  h.drive("wheel_3").read_object(canopen::od::kModesOfOperation, 0, mode);
  EXPECT_EQ(mode, canopen::od::kModeCsv);
  h.reset();
  ASSERT_TRUE(h.run_until([&] { return h.master.following(); }, 1.0));
}

TEST(ServoMaster, ZeroVelocityStopModeHoldsTheDrivesEnabled) {
  auto cfg = testing::default_servo_config();
  cfg.stop_mode = StopMode::kZeroVelocity;
  Harness h(cfg);
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.3);
  h.run(0.3);
  h.streaming = false;
  ASSERT_TRUE(h.run_until([&] { return h.master.stopped(); }, 0.2));
  h.run(0.5);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(h.master.axis_state(i), Cia402State::kOperationEnabled);
    EXPECT_NEAR(h.drives.drive(i).velocity(), 0.0, 1e-4);
  }
}

TEST(ServoMaster, ShutdownLeavesTheDrivesDisabledAndPreOperational) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.master.request_shutdown();
  ASSERT_TRUE(h.run_until([&] { return h.master.shutdown_complete(); }, 2.0));
  h.run(0.5);
  for (std::size_t i = 0; i < 7; ++i) {
    const auto& d = h.drives.drive(i);
    EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled) << i;
    EXPECT_EQ(d.nmt_state(), canopen::NmtState::kPreOperational) << i;
    std::int64_t consumer = -1;
    d.read_object(0x1016, 1, consumer);
    EXPECT_EQ(consumer, 0) << "the drives no longer watch our heartbeat";
  }
}

TEST(ServoMaster, TwoBusesAreAConfiguration) {
  auto cfg = testing::default_servo_config();
  cfg.buses.push_back("udp://239.74.163.2:43114");
  for (std::size_t i = 3; i < 7; ++i) cfg.axes[i].bus = 1;
  cfg.validate("<test>");
  ServoMaster m(cfg);
  m.step(0, Harness::kWall0);
  // NMT resets go to the right bus.
  int resets0 = 0, resets1 = 0;
  CanFrame f;
  while (m.tx(0).pop(f)) resets0 += f.id == 0 ? 1 : 0;
  while (m.tx(1).pop(f)) resets1 += f.id == 0 ? 1 : 0;
  EXPECT_EQ(resets0, 3);
  EXPECT_EQ(resets1, 4);
}

TEST(ServoMaster, RunPhaseAllocatesNothing) {
  Harness h;
  ASSERT_TRUE(h.boot_and_enable(0.0));
  h.velocity.fill(0.1);
  h.run(0.2);
  // One full cycle by hand, with everything a cycle sees: commands, TPDOs, heartbeats, EMCY,
  // error frames, stop requests.
  msg::JointCommand c = h.make_command(0.1);
  msg::StopRequest r = h.stop_request("coach", false, "nothing");
  std::vector<CanFrame> inbound;
  for (int i = 0; i < 5; ++i) {
    h.drives.step(h.t);
    CanFrame f;
    while (h.drives.out().pop(f)) inbound.push_back(f);
    h.drives.on_frame(canopen::encode_sync(), h.t);
    while (h.drives.out().pop(f)) inbound.push_back(f);
  }
  inbound.push_back(canopen::make_error_frame(canopen::kErrController, canopen::kCtrlRxWarning));
  ASSERT_FALSE(inbound.empty());
  std::vector<CanFrame> drained;
  drained.reserve(4096);
  dtr::testing::MallocCounter counter;
  for (int k = 0; k < 50; ++k) {
    h.t += 4 * Harness::kMs;
    c.header().stamp_ns(Harness::kWall0 + h.t);
    h.master.on_command(c, h.t);
    h.master.on_stop_request(r, h.t);
    for (const CanFrame& f : inbound) h.master.on_frame(0, f, h.t);
    h.master.step(h.t, Harness::kWall0 + h.t);
    CanFrame f;
    while (h.master.tx(0).pop(f)) drained.push_back(f);
    StopEvent s;
    while (h.master.pop_stop_event(s)) {
    }
    ServoEvent e;
    while (h.master.pop_event(e)) {
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(drained.size(), 50u * 8u);
}

TEST(ServoMaster, DeterministicForTheSameInputs) {
  auto run = [] {
    Harness h(testing::default_servo_config(), testing::default_drive_configs(), 7);
    h.record = true;
    h.drives.set_loss(0.02, 0.02);
    h.boot_and_enable(0.0);
    h.velocity.fill(0.2);
    h.run(0.5);
    h.drive("q1").inject_fault(h.t, h.drives.out());
    h.run(0.3);
    return h.master_frames;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

}  // namespace
}  // namespace dtr::joint_servo
