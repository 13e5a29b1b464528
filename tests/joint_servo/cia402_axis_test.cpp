// One CiA 402 drive as the master sees it (Cia402Axis): TPDOs to process data (implausible
// contents and wrong lengths dropped), the state machine one transition per cycle with the
// transition watch (a refused enable is a stop naming drive, controlword and state; a refused
// quick stop escalates to disable voltage), and the motor side (targets in drive units, RPDO
// values, the joint state in SI units).
#include <gtest/gtest.h>

#include "dtr/canopen/pdo.hpp"
#include "dtr/joint_servo/cia402_axis.hpp"
#include "recording_sink.hpp"
#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::Cia402Goal;
using canopen::Cia402State;
using testing::RecordingSink;

constexpr std::int64_t kMs = 1000000;
constexpr std::size_t kQ2 = 4;

struct AxisBench {
  JointServoConfig cfg = testing::default_servo_config();
  Cia402Axis axis{cfg.axes[kQ2], cfg.transition_timeout_s};
  RecordingSink sink;

  // TPDO n of q2 with these object values (the others 0).
  CanFrame tpdo(std::size_t n, std::uint16_t statusword, std::int64_t position, std::int64_t velocity) const {
    std::int64_t values[canopen::kMaxPdoEntries] = {};
    const auto& objects = cfg.tpdos[n];
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (objects[k] == PdoObject::kStatusword) values[k] = statusword;
      if (objects[k] == PdoObject::kPositionActual) values[k] = position;
      if (objects[k] == PdoObject::kVelocityActual) values[k] = velocity;
    }
    return canopen::pack_pdo(canopen::tpdo_cob_id(static_cast<int>(n), cfg.axes[kQ2].node_id),
                             cfg.tpdo_mapping(n), values);
  }
  void feed(std::uint16_t statusword, std::int64_t position = 0, std::int64_t velocity = 0) {
    for (std::size_t n = 0; n < cfg.tpdos.size(); ++n) {
      axis.on_tpdo(static_cast<int>(n), tpdo(n, statusword, position, velocity), cfg.tpdos[n], cfg.tpdo_mapping(n),
                   sink);
    }
  }
};

const std::uint16_t kSwSwitchOnDisabled = canopen::statusword_for(Cia402State::kSwitchOnDisabled);
const std::uint16_t kSwReadyToSwitchOn = canopen::statusword_for(Cia402State::kReadyToSwitchOn);
const std::uint16_t kSwOperationEnabled = canopen::statusword_for(Cia402State::kOperationEnabled);

TEST(Cia402Axis, TpdosBecomeProcessDataAndACompleteSetIsTakenOnce) {
  AxisBench b;
  EXPECT_FALSE(b.axis.have_status());
  EXPECT_FALSE(b.axis.take_tpdo_set(b.cfg.tpdos.size()));
  b.feed(kSwOperationEnabled, 123456, -20000);
  EXPECT_TRUE(b.axis.have_status());
  EXPECT_EQ(b.axis.state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(b.axis.position(), 123456);
  EXPECT_EQ(b.axis.velocity(), -20000);
  EXPECT_DOUBLE_EQ(b.axis.velocity_si(), -20000.0 / b.cfg.axes[kQ2].velocity_counts_per_unit);
  EXPECT_TRUE(b.axis.take_tpdo_set(b.cfg.tpdos.size()));
  EXPECT_FALSE(b.axis.take_tpdo_set(b.cfg.tpdos.size())) << "taken: forgotten until the next SYNC";
  EXPECT_TRUE(b.sink.logs.empty());
}

TEST(Cia402Axis, ImplausibleTpdosAreDroppedCountedAndNamed) {
  AxisBench b;
  b.feed(kSwSwitchOnDisabled, 1, 0);
  // 0x0001 is no CiA 402 state; 10 x max_velocity is no measurement.
  b.axis.on_tpdo(0, b.tpdo(0, 0x0001, 99, 0), b.cfg.tpdos[0], b.cfg.tpdo_mapping(0), b.sink);
  const auto too_fast = static_cast<std::int64_t>(11.0 * b.cfg.axes[kQ2].max_velocity *
                                                  b.cfg.axes[kQ2].velocity_counts_per_unit);
  for (std::size_t n = 0; n < b.cfg.tpdos.size(); ++n) {
    b.axis.on_tpdo(static_cast<int>(n), b.tpdo(n, kSwSwitchOnDisabled, 99, too_fast), b.cfg.tpdos[n],
                   b.cfg.tpdo_mapping(n), b.sink);
  }
  EXPECT_EQ(b.sink.counters().implausible_tpdos, 2u);
  EXPECT_TRUE(b.sink.logged("q2 (bus 0, node 5): TPDO1 with an implausible statusword (1): dropped"));
  EXPECT_TRUE(b.sink.logged("with an implausible velocity"));
  EXPECT_EQ(b.axis.state(), Cia402State::kSwitchOnDisabled);
  // A TPDO of the wrong length is ignored (not counted as implausible).
  CanFrame short_frame = b.tpdo(0, kSwOperationEnabled, 5, 0);
  short_frame.dlc = 1;
  b.axis.on_tpdo(0, short_frame, b.cfg.tpdos[0], b.cfg.tpdo_mapping(0), b.sink);
  EXPECT_TRUE(b.sink.logged("TPDO1 of 1 bytes"));
  EXPECT_EQ(b.axis.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(b.sink.counters().implausible_tpdos, 2u);
}

TEST(Cia402Axis, DrivesOneTransitionPerCycleAndDisablesVoltageWhenNotReady) {
  AxisBench b;
  b.axis.drive(Cia402Goal::kEnabled, /*ready=*/true, /*offline=*/false, 0, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwDisableVoltage) << "no status yet";
  b.feed(kSwSwitchOnDisabled);
  b.axis.drive(Cia402Goal::kEnabled, false, false, 0, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwDisableVoltage) << "not booted";
  b.axis.drive(Cia402Goal::kEnabled, true, false, 0, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwShutdown);
  b.feed(kSwReadyToSwitchOn);
  b.axis.drive(Cia402Goal::kEnabled, true, false, 4 * kMs, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwSwitchOn);
  EXPECT_TRUE(b.sink.stops.empty());
}

TEST(Cia402Axis, ARefusedEnableIsAStopNamingDriveControlwordAndState) {
  AxisBench b;
  b.feed(kSwSwitchOnDisabled);
  const auto timeout = static_cast<std::int64_t>(b.cfg.transition_timeout_s * 1e9);
  b.axis.drive(Cia402Goal::kEnabled, true, false, 0, b.sink);
  b.axis.drive(Cia402Goal::kEnabled, true, false, timeout, b.sink);
  EXPECT_TRUE(b.sink.stops.empty()) << "not yet past the timeout";
  b.axis.drive(Cia402Goal::kEnabled, true, false, timeout + 4 * kMs, b.sink);
  ASSERT_EQ(b.sink.stops.size(), 1u);
  EXPECT_EQ(b.sink.stops[0].reason, msg::STOP_DRIVE_FAULT);
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04X", kSwSwitchOnDisabled);
  EXPECT_EQ(b.sink.stops[0].text,
            "q2 (bus 0, node 5) refused 'shutdown' in state 'switch on disabled' (statusword 0x" +
                std::string(hex) + ") for 0.5 s");
  // Offline: no watch.
  AxisBench c;
  c.feed(kSwSwitchOnDisabled);
  c.axis.drive(Cia402Goal::kEnabled, true, true, 0, c.sink);
  c.axis.drive(Cia402Goal::kEnabled, true, true, 10 * timeout, c.sink);
  EXPECT_TRUE(c.sink.stops.empty());
}

TEST(Cia402Axis, ARefusedQuickStopEscalatesToDisableVoltageUntilTheWatchIsCleared) {
  AxisBench b;
  b.feed(kSwOperationEnabled);
  const auto timeout = static_cast<std::int64_t>(b.cfg.transition_timeout_s * 1e9);
  b.axis.drive(Cia402Goal::kQuickStop, true, false, 0, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwQuickStop);
  b.axis.drive(Cia402Goal::kQuickStop, true, false, timeout + 1, b.sink);
  EXPECT_TRUE(b.axis.escalated());
  EXPECT_EQ(b.axis.controlword(), canopen::kCwQuickStop) << "the escalation acts from the next cycle";
  EXPECT_TRUE(b.sink.logged("q2 (bus 0, node 5) did not reach quick stop from 'operation enabled': disable voltage"));
  b.axis.drive(Cia402Goal::kQuickStop, true, false, timeout + 2, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwDisableVoltage);
  EXPECT_TRUE(b.sink.stops.empty());
  b.axis.clear_watch();
  EXPECT_FALSE(b.axis.escalated());
  b.axis.drive(Cia402Goal::kQuickStop, true, false, timeout + 3, b.sink);
  EXPECT_EQ(b.axis.controlword(), canopen::kCwQuickStop);
}

TEST(Cia402Axis, CommandsBecomeTargetsInDriveUnitsAndRpdoValues) {
  AxisBench b;
  const AxisConfig& q2 = b.cfg.axes[kQ2];
  b.axis.set_command(0.5, DriveMode::kCsv);
  EXPECT_EQ(b.axis.target_velocity(), static_cast<std::int64_t>(0.5 * q2.velocity_counts_per_unit));
  EXPECT_EQ(b.axis.target_torque(), 0);
  b.axis.set_command(15.0, DriveMode::kCst);  // per mille of the rated torque
  EXPECT_EQ(b.axis.target_velocity(), 0);
  EXPECT_EQ(b.axis.target_torque(), std::llround(1000.0 * 15.0 / q2.rated_torque));
  const std::vector<PdoObject> objects = {PdoObject::kControlword, PdoObject::kTargetTorque};
  std::int64_t values[canopen::kMaxPdoEntries] = {};
  b.feed(kSwSwitchOnDisabled);
  b.axis.drive(Cia402Goal::kEnabled, true, false, 0, b.sink);
  b.axis.rpdo_values(objects, values);
  EXPECT_EQ(values[0], canopen::kCwShutdown);
  EXPECT_EQ(values[1], b.axis.target_torque());
}

TEST(Cia402Axis, JointStateInSiUnitsAndOfflineWithoutStatus) {
  AxisBench b;
  const AxisConfig& q2 = b.cfg.axes[kQ2];
  msg::JointState m;
  b.axis.fill_joint_state(m, kQ2, true, 0);
  EXPECT_EQ(m.drive_state()[kQ2], msg::DRIVE_OFFLINE) << "no status yet";
  b.feed(kSwOperationEnabled, -200000, 100000);
  b.axis.fill_joint_state(m, kQ2, true, 0);
  EXPECT_EQ(m.drive_state()[kQ2], msg::DRIVE_OPERATION_ENABLED);
  EXPECT_DOUBLE_EQ(m.position()[kQ2], -200000.0 / q2.position_counts_per_unit);
  EXPECT_DOUBLE_EQ(m.velocity()[kQ2], 100000.0 / q2.velocity_counts_per_unit);
  EXPECT_EQ(m.statusword()[kQ2], kSwOperationEnabled);
  b.axis.fill_joint_state(m, kQ2, true, 0x7310);
  EXPECT_EQ(m.error_code()[kQ2], 0x7310) << "the EMCY code when there is one";
  b.axis.fill_joint_state(m, kQ2, false, 0);
  EXPECT_EQ(m.drive_state()[kQ2], msg::DRIVE_OFFLINE);
  b.axis.forget_status(true);
  EXPECT_FALSE(b.axis.have_status());
  EXPECT_EQ(b.axis.state(), Cia402State::kUnknown);
}

}  // namespace
}  // namespace dtr::joint_servo
