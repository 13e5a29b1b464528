// The emulated CiA 402 drive over real CANopen frames: NMT and boot-up, every power state
// machine transition driven by controlwords (SDO and synchronous RPDO), the PDO mapping
// rules of CiA 301, the heartbeat consumer, fault injection, and the simulator's API.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dtr/canopen/emcy.hpp"
#include "dtr/canopen/heartbeat.hpp"
#include "dtr/canopen/nmt.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/canopen/pdo.hpp"
#include "dtr/canopen/sdo.hpp"
#include "dtr/canopen/sync.hpp"
#include "dtr/sim_drives/sim_drive.hpp"
#include "dtr/sim_drives/sim_drive_bus.hpp"

namespace dtr::sim_drives {
namespace {

using namespace dtr::canopen;
using S = Cia402State;

constexpr std::uint8_t kNode = 4;
constexpr std::int64_t kMs = 1000000;

struct Bench {
  SimDrive drive;
  FrameQueue out{256};
  std::vector<CanFrame> seen;  // everything the drive sent
  std::int64_t t = 0;

  static SimDriveConfig config() {
    SimDriveConfig c;
    c.node_id = kNode;
    c.velocity_counts_per_unit = 1000;
    c.position_counts_per_unit = 1000;
    return c;
  }
  explicit Bench(SimDriveConfig c = config()) : drive(c) { advance(20); }

  void collect() {
    CanFrame f;
    while (out.pop(f)) seen.push_back(f);
  }
  void advance(int ms) {
    for (int i = 0; i < ms; ++i) {
      t += kMs;
      drive.step(t, out);
      collect();
    }
  }
  void send(const CanFrame& f) {
    drive.on_frame(f, t, out);
    collect();
  }
  // SDO round trip: the answer (or an abort).
  SdoMessage sdo(const CanFrame& request) {
    seen.clear();
    send(request);
    SdoMessage m;
    for (const CanFrame& f : seen) {
      if (decode_sdo_response(f, kNode, m)) return m;
    }
    ADD_FAILURE() << "no SDO answer";
    return m;
  }
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    const SdoMessage m = sdo(sdo_download_expedited(kNode, index, sub, value, size));
    return m.kind == SdoMessage::Kind::kAbort ? m.abort_code : 0;
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) {
    return sdo(sdo_upload_request(kNode, index, sub)).value;
  }
  S state_over_sdo() { return state_from_statusword(static_cast<std::uint16_t>(read(od::kStatusword, 0))); }
  void controlword(std::uint16_t cw) { ASSERT_EQ(write(od::kControlword, 0, cw, 2), 0u); }
};

TEST(SimDrive, BootUpNmtAndHeartbeat) {
  Bench b;
  ASSERT_FALSE(b.seen.empty());
  EXPECT_EQ(b.seen.front(), encode_heartbeat(kNode, NmtState::kBootUp));
  EXPECT_EQ(b.drive.nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(b.drive.state(), S::kSwitchOnDisabled);  // transitions 0 and 1 by itself
  ASSERT_EQ(b.write(od::kProducerHeartbeat, 0, 10, 2), 0u);
  b.seen.clear();
  b.advance(35);
  int beats = 0;
  for (const CanFrame& f : b.seen) beats += f == encode_heartbeat(kNode, NmtState::kPreOperational) ? 1 : 0;
  EXPECT_EQ(beats, 4);  // at 0 (restart), 10, 20, 30 ms
  b.send(encode_nmt(NmtCommand::kStart, 0));  // all nodes
  EXPECT_EQ(b.drive.nmt_state(), NmtState::kOperational);
  b.send(encode_nmt(NmtCommand::kStop, kNode));
  EXPECT_EQ(b.drive.nmt_state(), NmtState::kStopped);
  b.seen.clear();
  b.send(sdo_upload_request(kNode, od::kDeviceType, 0));
  EXPECT_TRUE(b.seen.empty()) << "no SDO in stopped";
  b.send(encode_nmt(NmtCommand::kEnterPreOperational, kNode));
  EXPECT_EQ(b.read(od::kDeviceType, 0), 0x00020192u);
  b.send(encode_nmt(NmtCommand::kResetNode, kNode));
  b.seen.clear();
  b.advance(10);
  ASSERT_FALSE(b.seen.empty());
  EXPECT_EQ(b.seen.front(), encode_heartbeat(kNode, NmtState::kBootUp));
  EXPECT_EQ(b.drive.heartbeat_ms(), 0) << "reset node restores the defaults";
  b.send(encode_nmt(NmtCommand::kResetNode, kNode + 1));
  EXPECT_EQ(b.drive.nmt_state(), NmtState::kPreOperational) << "another node's reset";
}

TEST(SimDrive, EveryPowerStateTransitionByControlword) {
  Bench b;
  ASSERT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCsv, 1), 0u);
  struct Step {
    std::uint16_t cw;
    S expected;
    const char* transition;
  };
  const Step steps[] = {
      {kCwShutdown, S::kReadyToSwitchOn, "2"},     {kCwSwitchOn, S::kSwitchedOn, "3"},
      {kCwEnableOperation, S::kOperationEnabled, "4"}, {kCwDisableOperation, S::kSwitchedOn, "5"},
      {kCwShutdown, S::kReadyToSwitchOn, "6"},     {kCwDisableVoltage, S::kSwitchOnDisabled, "7"},
      {kCwShutdown, S::kReadyToSwitchOn, "2"},     {kCwEnableOperation, S::kOperationEnabled, "3+4"},
      {kCwShutdown, S::kReadyToSwitchOn, "8"},     {kCwSwitchOn, S::kSwitchedOn, "3"},
      {kCwEnableOperation, S::kOperationEnabled, "4"}, {kCwDisableVoltage, S::kSwitchOnDisabled, "9"},
      {kCwShutdown, S::kReadyToSwitchOn, "2"},     {kCwSwitchOn, S::kSwitchedOn, "3"},
      {kCwQuickStop, S::kSwitchOnDisabled, "10"},  {kCwShutdown, S::kReadyToSwitchOn, "2"},
      {kCwQuickStop, S::kSwitchOnDisabled, "7 (quick stop)"},
  };
  for (const Step& s : steps) {
    b.controlword(s.cw);
    EXPECT_EQ(b.state_over_sdo(), s.expected) << "transition " << s.transition;
  }
  // 11 then 12 by itself: quick stop option 2 ramps down, then switch on disabled.
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  b.controlword(kCwEnableOperation);
  b.controlword(kCwQuickStop);
  EXPECT_EQ(b.state_over_sdo(), S::kQuickStopActive) << "11";
  b.advance(5);
  EXPECT_EQ(b.state_over_sdo(), S::kSwitchOnDisabled) << "12 after the ramp (option 2)";
  // Option 6: stay in quick stop; 16 back to enabled; 12 by disable voltage.
  ASSERT_EQ(b.write(od::kQuickStopOption, 0, 6, 2), 0u);
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  b.controlword(kCwEnableOperation);
  b.controlword(kCwQuickStop);
  b.advance(20);
  EXPECT_EQ(b.state_over_sdo(), S::kQuickStopActive) << "option 6 holds";
  b.controlword(kCwEnableOperation);
  EXPECT_EQ(b.state_over_sdo(), S::kOperationEnabled) << "16";
  b.controlword(kCwQuickStop);
  b.controlword(kCwDisableVoltage);
  EXPECT_EQ(b.state_over_sdo(), S::kSwitchOnDisabled) << "12 by disable voltage";
  // 13, 14: a fault goes through fault reaction active to fault, with an EMCY.
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  b.controlword(kCwEnableOperation);
  b.seen.clear();
  b.drive.inject_fault(b.t, b.out, 0x3210);
  b.collect();
  std::uint8_t node = 0;
  Emcy e;
  bool emcy = false;
  for (const CanFrame& f : b.seen) emcy = emcy || (decode_emcy(f, node, e) && e.error_code == 0x3210);
  EXPECT_TRUE(emcy);
  EXPECT_EQ(e.error_register, kErrRegGeneric | kErrRegVoltage);
  EXPECT_EQ(b.state_over_sdo(), S::kFaultReactionActive) << "13";
  b.advance(2);
  EXPECT_EQ(b.state_over_sdo(), S::kFault) << "14";
  EXPECT_EQ(b.read(od::kErrorCode, 0), 0x3210u);
  // 15 on the rising edge of bit 7 only, with an EMCY error reset.
  b.controlword(kCwFaultReset | kCwShutdown);
  EXPECT_EQ(b.state_over_sdo(), S::kSwitchOnDisabled) << "15";
  EXPECT_EQ(b.read(od::kErrorCode, 0), 0u);
  // Commands that have no transition from a state leave it alone.
  b.controlword(kCwEnableOperation);
  EXPECT_EQ(b.state_over_sdo(), S::kSwitchOnDisabled);
}

TEST(SimDrive, SynchronousRpdoAppliesOnSyncAndTpdoFollowsIt) {
  Bench b;
  // TPDO1: statusword + velocity actual, every SYNC; RPDO1: controlword + target, synchronous.
  ASSERT_EQ(b.write(0x1800, 1, 0x80000000u | 0x184, 4), 0u);
  ASSERT_EQ(b.write(0x1800, 2, 1, 1), 0u);
  ASSERT_EQ(b.write(0x1A00, 0, 0, 1), 0u);
  ASSERT_EQ(b.write(0x1A00, 1, 0x60410010, 4), 0u);
  ASSERT_EQ(b.write(0x1A00, 2, 0x606C0020, 4), 0u);
  ASSERT_EQ(b.write(0x1A00, 0, 2, 1), 0u);
  ASSERT_EQ(b.write(0x1800, 1, 0x184, 4), 0u);
  ASSERT_EQ(b.write(0x1400, 1, 0x80000000u | 0x204, 4), 0u);
  ASSERT_EQ(b.write(0x1400, 2, 1, 1), 0u);
  ASSERT_EQ(b.write(0x1600, 0, 0, 1), 0u);
  ASSERT_EQ(b.write(0x1600, 1, 0x60400010, 4), 0u);
  ASSERT_EQ(b.write(0x1600, 2, 0x60FF0020, 4), 0u);
  ASSERT_EQ(b.write(0x1600, 0, 2, 1), 0u);
  ASSERT_EQ(b.write(0x1400, 1, 0x204, 4), 0u);
  ASSERT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCsv, 1), 0u);
  b.send(encode_nmt(NmtCommand::kStart, kNode));
  PdoMapping rx;
  rx.add({0x6040, 0, 16, false});
  rx.add({0x60FF, 0, 32, true});
  auto rpdo = [&](std::uint16_t cw, std::int32_t target) {
    const std::int64_t v[] = {cw, target};
    b.send(pack_pdo(0x204, rx, v));
  };
  rpdo(kCwShutdown, 0);
  EXPECT_EQ(b.drive.state(), S::kSwitchOnDisabled) << "not before the SYNC";
  b.seen.clear();
  b.send(encode_sync());
  EXPECT_EQ(b.drive.state(), S::kReadyToSwitchOn);
  ASSERT_EQ(b.seen.size(), 1u);
  EXPECT_EQ(b.seen[0].id, 0x184u);
  EXPECT_EQ(state_from_statusword(get_u16(b.seen[0].data.data())), S::kReadyToSwitchOn)
      << "the TPDO after the SYNC reports the new state";
  rpdo(kCwSwitchOn, 0);
  b.send(encode_sync());
  rpdo(kCwEnableOperation, 500);  // 0.5 units/s
  b.send(encode_sync());
  EXPECT_EQ(b.drive.state(), S::kOperationEnabled);
  b.advance(200);
  EXPECT_NEAR(b.drive.velocity(), 0.5, 1e-4);
  b.seen.clear();
  b.send(encode_sync());
  ASSERT_EQ(b.seen.size(), 1u);
  EXPECT_NEAR(static_cast<std::int32_t>(get_u32(&b.seen[0].data[2])), 500, 1);
  // A short RPDO is a length error: EMCY 0x8210, not applied.
  b.seen.clear();
  b.send(CanFrame::make(0x204, {0x02, 0x00}));
  std::uint8_t node = 0;
  Emcy e;
  ASSERT_FALSE(b.seen.empty());
  ASSERT_TRUE(decode_emcy(b.seen[0], node, e));
  EXPECT_EQ(e.error_code, 0x8210);
  b.send(encode_sync());
  EXPECT_EQ(b.drive.state(), S::kOperationEnabled);
}

TEST(SimDrive, PdoMappingRulesOfCia301) {
  Bench b;
  EXPECT_EQ(b.write(0x1A00, 1, 0x60640020, 4), kSdoAbortIncompatible) << "TPDO1 is valid";
  ASSERT_EQ(b.write(0x1800, 1, 0x80000184u, 4), 0u);
  EXPECT_EQ(b.write(0x1A00, 1, 0x60640020, 4), kSdoAbortIncompatible) << "sub 0 is not 0";
  ASSERT_EQ(b.write(0x1A00, 0, 0, 1), 0u);
  ASSERT_EQ(b.write(0x1A00, 1, 0x60640020, 4), 0u);
  ASSERT_EQ(b.write(0x1A00, 2, 0x606C0020, 4), 0u);
  ASSERT_EQ(b.write(0x1A00, 3, 0x60410010, 4), 0u);
  EXPECT_EQ(b.write(0x1A00, 0, 3, 1), kSdoAbortPdoLength) << "80 bits";
  ASSERT_EQ(b.write(0x1A00, 3, 0x10000020, 4), 0u);
  EXPECT_EQ(b.write(0x1A00, 0, 3, 1), kSdoAbortNotMappable) << "device type is not mappable";
  ASSERT_EQ(b.write(0x1A00, 3, 0x60640010, 4), 0u);
  EXPECT_EQ(b.write(0x1A00, 0, 3, 1), kSdoAbortNotMappable) << "wrong length";
  EXPECT_EQ(b.write(0x1A00, 0, 2, 1), 0u);
  ASSERT_EQ(b.write(0x1400, 1, 0x80000204u, 4), 0u);
  ASSERT_EQ(b.write(0x1600, 0, 0, 1), 0u);
  ASSERT_EQ(b.write(0x1600, 1, 0x60410010, 4), 0u);
  EXPECT_EQ(b.write(0x1600, 0, 1, 1), kSdoAbortNotMappable) << "the statusword is read only";
  EXPECT_EQ(b.write(0x1800, 2, 245, 1), kSdoAbortValueRange) << "reserved transmission type";
  EXPECT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCsp, 1), kSdoAbortValueRange);
  EXPECT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCst, 1), 0u);
  EXPECT_EQ(b.read(od::kModesOfOperationDisplay, 0), static_cast<std::uint32_t>(od::kModeCst));
  EXPECT_EQ(b.write(od::kProducerHeartbeat, 0, 5, 4), kSdoAbortLength) << "u16 written as 4 bytes";
  EXPECT_EQ(b.write(0x1018, 7, 0, 4), kSdoAbortNoSubindex);
  EXPECT_EQ(b.write(0x2000, 0, 0, 4), kSdoAbortNoObject);
}

TEST(SimDrive, HeartbeatConsumerFaultsWhenTheMasterGoesQuiet) {
  Bench b;
  ASSERT_EQ(b.write(od::kConsumerHeartbeat, 1, (127u << 16) | 50u, 4), 0u);
  b.advance(200);
  EXPECT_EQ(b.drive.state(), S::kSwitchOnDisabled) << "monitoring starts at the first heartbeat";
  b.send(encode_heartbeat(127, NmtState::kOperational));
  b.advance(40);
  b.send(encode_heartbeat(127, NmtState::kOperational));
  b.advance(40);
  EXPECT_EQ(b.drive.state(), S::kSwitchOnDisabled);
  b.seen.clear();
  b.advance(30);
  EXPECT_TRUE(b.drive.state() == S::kFault || b.drive.state() == S::kFaultReactionActive);
  EXPECT_EQ(b.drive.error_code(), 0x8130);
}

TEST(SimDrive, RefusedCommandsPersistentFaultsAndSilence) {
  Bench b;
  b.drive.refuse(Cia402Command::kSwitchOn);
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  EXPECT_EQ(b.state_over_sdo(), S::kReadyToSwitchOn);
  EXPECT_EQ(b.drive.refused_commands(), 1u);
  b.drive.refuse(Cia402Command::kSwitchOn, false);
  b.drive.inject_fault(b.t, b.out, 0x7121, true);
  b.advance(300);
  b.controlword(0);
  b.controlword(kCwFaultReset);
  EXPECT_EQ(b.state_over_sdo(), S::kFault) << "persistent: reset refused";
  b.drive.clear_fault();
  b.controlword(0);
  b.controlword(kCwFaultReset);
  EXPECT_EQ(b.state_over_sdo(), S::kSwitchOnDisabled);
  b.drive.set_silent(true);
  b.seen.clear();
  b.send(sdo_upload_request(kNode, od::kDeviceType, 0));
  b.advance(100);
  EXPECT_TRUE(b.seen.empty());
}

TEST(SimDrive, ExternalDynamicsForTheSimulator) {
  Bench b;
  b.drive.set_external_dynamics(true);
  ASSERT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCsv, 1), 0u);
  ASSERT_EQ(b.write(od::kTargetVelocity, 0, 1500, 4), 0u);  // 1.5 units/s
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  EXPECT_EQ(b.drive.commanded_velocity(), 0.0);
  b.controlword(kCwEnableOperation);
  b.advance(1);
  EXPECT_DOUBLE_EQ(b.drive.commanded_velocity(), 1.5);
  b.drive.set_feedback(0.25, 1.2, 3.0);
  EXPECT_EQ(static_cast<std::int32_t>(b.read(od::kPositionActual, 0)), 250);
  EXPECT_EQ(static_cast<std::int32_t>(b.read(od::kVelocityActual, 0)), 1200);
  EXPECT_EQ(static_cast<std::int16_t>(b.read(od::kTorqueActual, 0)), 300);  // 3 / 10 N m rated
  b.advance(10);
  EXPECT_DOUBLE_EQ(b.drive.position(), 0.25) << "the internal model is off";
  b.controlword(kCwQuickStop);
  b.advance(10);
  EXPECT_LT(b.drive.commanded_velocity(), 1.2) << "the drive ramps its command down";
}

// ---- the drive's own reactions (0x6007, 0x605A, 0x605E, 0x6084, 0x6085) -----------------

// Bench drive in CSV, operation enabled at `v` units/s (velocity units: 1000 per unit).
void enable_at(Bench& b, double v) {
  ASSERT_EQ(b.write(od::kModesOfOperation, 0, od::kModeCsv, 1), 0u);
  ASSERT_EQ(b.write(od::kTargetVelocity, 0, static_cast<std::uint32_t>(static_cast<std::int32_t>(v * 1000)), 4), 0u);
  b.controlword(kCwShutdown);
  b.controlword(kCwSwitchOn);
  b.controlword(kCwEnableOperation);
  b.advance(300);  // 15 time constants: at the target
  ASSERT_NEAR(b.drive.velocity(), v, 1e-6);
}

// Milliseconds from now until |velocity| < 1e-6 (the drive ramps on its own).
int ms_to_rest(Bench& b, int limit_ms = 5000) {
  for (int ms = 0; ms < limit_ms; ++ms) {
    if (std::fabs(b.drive.velocity()) < 1e-6) return ms;
    b.advance(1);
  }
  return -1;
}

TEST(SimDrive, ReactionObjectsHaveDefaultsAndRefuseValuesOutOfRange) {
  SimDriveConfig c = Bench::config();
  c.quick_stop_deceleration = 40.0;
  c.max_acceleration = 20.0;
  Bench b(c);
  EXPECT_EQ(static_cast<std::int16_t>(b.read(od::kAbortConnectionOption, 0)), 1) << "CiA 402 default: fault";
  EXPECT_EQ(static_cast<std::int16_t>(b.read(od::kFaultReactionOption, 0)), 2);
  EXPECT_EQ(b.read(od::kQuickStopDeceleration, 0), 40000u) << "40 units/s^2 x 1000";
  EXPECT_EQ(b.read(od::kProfileDeceleration, 0), 20000u);
  EXPECT_EQ(b.write(od::kAbortConnectionOption, 0, 4, 2), kSdoAbortValueRange);
  EXPECT_EQ(b.write(od::kFaultReactionOption, 0, 5, 2), kSdoAbortValueRange);
  EXPECT_EQ(b.write(od::kQuickStopDeceleration, 0, 0, 4), kSdoAbortValueRange) << "no ramp at all";
  EXPECT_EQ(b.write(od::kQuickStopDeceleration, 0, 5, 2), kSdoAbortLength) << "UNSIGNED32";
  EXPECT_EQ(b.write(od::kAbortConnectionOption, 0, 3, 2), 0u);
  EXPECT_EQ(b.read(od::kAbortConnectionOption, 0), 3u);
}

TEST(SimDrive, ADriveCanClampTheRampsSilentlyOrLackAnObject) {
  SimDriveConfig c = Bench::config();
  c.max_deceleration = 10.0;
  c.missing_objects = {od::kAbortConnectionOption};
  Bench b(c);
  EXPECT_EQ(b.write(od::kQuickStopDeceleration, 0, 25000, 4), 0u) << "accepted...";
  EXPECT_EQ(b.read(od::kQuickStopDeceleration, 0), 10000u) << "...but stored clamped";
  EXPECT_EQ(b.write(od::kAbortConnectionOption, 0, 3, 2), kSdoAbortNoObject);
  const SdoMessage m = b.sdo(sdo_upload_request(kNode, od::kAbortConnectionOption, 0));
  EXPECT_EQ(m.kind, SdoMessage::Kind::kAbort);
  EXPECT_EQ(m.abort_code, kSdoAbortNoObject);
}

TEST(SimDrive, ADriveWithTwoPdosEachHasNoThirdOrFourth) {
  SimDriveConfig c = Bench::config();
  c.rpdo_count = 2;
  c.tpdo_count = 2;
  Bench b(c);
  EXPECT_EQ(b.write(0x1401, 1, 0x80000000u | 0x304, 4), 0u);
  EXPECT_EQ(b.write(0x1801, 1, 0x80000000u | 0x284, 4), 0u);
  EXPECT_EQ(b.write(0x1402, 1, 0x80000000u | 0x404, 4), kSdoAbortNoObject) << "RPDO3";
  EXPECT_EQ(b.write(0x1602, 0, 0, 1), kSdoAbortNoObject);
  EXPECT_EQ(b.write(0x1803, 1, 0x80000000u | 0x484, 4), kSdoAbortNoObject) << "TPDO4";
  std::int64_t v = 0;
  EXPECT_FALSE(b.drive.read_object(0x1A02, 0, v));
  EXPECT_TRUE(b.drive.read_object(0x1A01, 0, v));
}

TEST(SimDrive, QuickStopRampsWithTheObjectsOf605AAnd6085) {
  Bench b;  // 1000 velocity units per unit
  ASSERT_EQ(b.write(od::kQuickStopDeceleration, 0, 4000, 4), 0u);  // 4 units/s^2
  ASSERT_EQ(b.write(od::kProfileDeceleration, 0, 1000, 4), 0u);    // 1 unit/s^2
  ASSERT_EQ(b.write(od::kQuickStopOption, 0, 6, 2), 0u);
  enable_at(b, 0.8);
  b.controlword(kCwQuickStop);
  EXPECT_NEAR(ms_to_rest(b), 200, 2) << "0.8 / 4 = 200 ms on the quick-stop ramp";
  EXPECT_EQ(b.drive.state(), S::kQuickStopActive) << "option 6 holds";
  // Option 5: the slow-down ramp 0x6084.
  b.controlword(kCwDisableVoltage);
  ASSERT_EQ(b.write(od::kQuickStopOption, 0, 5, 2), 0u);
  enable_at(b, 0.8);
  b.controlword(kCwQuickStop);
  EXPECT_NEAR(ms_to_rest(b), 800, 2) << "0.8 / 1 = 800 ms on the slow-down ramp";
  // Option 0: disable the drive function at once (switch on disabled, the axis unpowered).
  b.controlword(kCwDisableVoltage);
  ASSERT_EQ(b.write(od::kQuickStopOption, 0, 0, 2), 0u);
  enable_at(b, 0.8);
  b.controlword(kCwQuickStop);
  b.advance(1);
  EXPECT_EQ(b.drive.state(), S::kSwitchOnDisabled);
  EXPECT_FALSE(b.drive.power_enabled());
}

TEST(SimDrive, FaultReactionRampsPer605E) {
  SimDriveConfig c = Bench::config();
  c.fault_reaction_max_s = 5.0;
  Bench b(c);
  ASSERT_EQ(b.write(od::kQuickStopDeceleration, 0, 4000, 4), 0u);
  ASSERT_EQ(b.write(od::kProfileDeceleration, 0, 2000, 4), 0u);
  ASSERT_EQ(b.write(od::kFaultReactionOption, 0, 1, 2), 0u);  // slow-down ramp
  enable_at(b, 0.6);
  b.drive.inject_fault(b.t, b.out, 0x2310);
  EXPECT_EQ(b.drive.state(), S::kFaultReactionActive);
  EXPECT_NEAR(ms_to_rest(b), 300, 2) << "0.6 / 2 = 300 ms on the slow-down ramp";
  b.advance(1);
  EXPECT_EQ(b.drive.state(), S::kFault);
  // 2: the quick-stop ramp.
  b.controlword(0);
  b.controlword(kCwFaultReset);
  ASSERT_EQ(b.write(od::kFaultReactionOption, 0, 2, 2), 0u);
  enable_at(b, 0.6);
  b.drive.inject_fault(b.t, b.out, 0x2310);
  EXPECT_NEAR(ms_to_rest(b), 150, 2) << "0.6 / 4";
  // 0: no ramp, the power stage off at once.
  b.advance(1);
  b.controlword(0);
  b.controlword(kCwFaultReset);
  ASSERT_EQ(b.write(od::kFaultReactionOption, 0, 0, 2), 0u);
  enable_at(b, 0.6);
  b.drive.inject_fault(b.t, b.out, 0x2310);
  b.advance(1);
  EXPECT_EQ(b.drive.state(), S::kFault);
}

TEST(SimDrive, ALostMasterGetsTheReactionOf6007) {
  struct Case {
    std::int16_t option;
    S during;     // right after the heartbeat consumer event
    S after;      // at rest
    int rest_ms;  // -1: keeps moving
  };
  // 0.8 units/s; quick-stop ramp 4 units/s^2 (200 ms), fault reaction 605E = 2 (the same ramp).
  const Case cases[] = {{0, S::kOperationEnabled, S::kOperationEnabled, -1},
                        {1, S::kFaultReactionActive, S::kFault, 200},
                        {2, S::kSwitchOnDisabled, S::kSwitchOnDisabled, -2},
                        {3, S::kQuickStopActive, S::kQuickStopActive, 200}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.option);
    SimDriveConfig c = Bench::config();
    c.fault_reaction_max_s = 5.0;
    Bench b(c);
    ASSERT_EQ(b.write(od::kQuickStopDeceleration, 0, 4000, 4), 0u);
    ASSERT_EQ(b.write(od::kQuickStopOption, 0, 6, 2), 0u);
    ASSERT_EQ(b.write(od::kAbortConnectionOption, 0, static_cast<std::uint16_t>(k.option), 2), 0u);
    ASSERT_EQ(b.write(od::kConsumerHeartbeat, 1, (127u << 16) | 50u, 4), 0u);
    enable_at(b, 0.8);  // (the consumer starts at the first heartbeat)
    b.send(encode_heartbeat(127, NmtState::kOperational));
    for (int i = 0; i < 10; ++i) {  // the master is alive...
      b.advance(40);
      b.send(encode_heartbeat(127, NmtState::kOperational));
    }
    EXPECT_EQ(b.drive.state(), S::kOperationEnabled);
    b.seen.clear();
    const std::int64_t last = b.t;  // ...and then it is gone
    while (b.drive.master_lost_at_ns() < 0 && b.t < last + 200 * kMs) b.advance(1);
    EXPECT_NEAR(static_cast<double>(b.drive.master_lost_at_ns() - last) / kMs, 51.0, 1.0) << "50 ms consumer time";
    EXPECT_EQ(b.drive.state(), k.during);
    std::uint8_t node = 0;
    Emcy e;
    bool emcy = false;
    for (const CanFrame& f : b.seen) emcy = emcy || (decode_emcy(f, node, e) && e.error_code == 0x8130);
    EXPECT_TRUE(emcy) << "CiA 301: EMCY 0x8130 heartbeat error";
    EXPECT_EQ(b.drive.error_code(), 0x8130);
    if (k.rest_ms >= 0) {
      EXPECT_NEAR(ms_to_rest(b), k.rest_ms, 2);
    } else if (k.rest_ms == -1) {
      b.advance(300);
      EXPECT_NEAR(b.drive.velocity(), 0.8, 1e-6) << "0: no action, the last target stays";
    } else {
      EXPECT_FALSE(b.drive.power_enabled()) << "2: disable voltage, the axis is unpowered";
    }
    b.advance(2);
    EXPECT_EQ(b.drive.state(), k.after);
  }
}

TEST(SimDriveBus, LossIsSeededAndRoutedToEveryDrive) {
  std::vector<SimDriveConfig> cfgs(3, Bench::config());
  for (int i = 0; i < 3; ++i) cfgs[static_cast<std::size_t>(i)].node_id = static_cast<std::uint8_t>(i + 1);
  auto run = [&](std::uint64_t seed) {
    SimDriveBus bus(cfgs, seed);
    bus.set_loss(0.2, 0.2);
    std::int64_t t = 0;
    for (int i = 0; i < 100; ++i) {
      t += kMs;
      bus.step(t);
      bus.on_frame(sdo_upload_request(static_cast<std::uint8_t>(1 + i % 3), od::kDeviceType, 0), t);
      bus.out().clear();
    }
    return bus.lost_frames();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_GT(run(5), 10u);
  SimDriveBus bus(cfgs);
  bus.step(0);
  bus.step(20 * kMs);
  EXPECT_EQ(bus.out().size(), 3u) << "three boot-up messages";
  ASSERT_NE(bus.find("drive"), nullptr);
}

}  // namespace
}  // namespace dtr::sim_drives
