// The drives' own reactions, set by the servo at boot and honoured by the emulated drives
// (issue 15, item 3): 0x6007 abort connection, 0x605A quick stop, 0x605E fault reaction and
// the ramps 0x6085 / 0x6084 from the configuration per axis, each read back; a drive that
// refuses a value, lacks the object or stores another value fails the boot with a message
// naming axis, node, object and values; a drive with two RPDOs and two TPDOs is a normal
// drive; a dead master leaves every drive quick-stopped on its configured ramp (stop time
// v / deceleration, virtual time); a faulted drive ramps down on its fault reaction ramp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "dtr/canopen/heartbeat.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/canopen/sdo.hpp"
#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::Cia402State;
namespace od = canopen::od;
using testing::Harness;

bool has_event(const Harness& h, ServoEvent::Level level, const char* part) {
  for (const ServoEvent& e : h.events) {
    if (e.level == level && std::strstr(e.text, part) != nullptr) return true;
  }
  return false;
}

int count_events(const Harness& h, ServoEvent::Level level) {
  int n = 0;
  for (const ServoEvent& e : h.events) n += e.level == level ? 1 : 0;
  return n;
}

std::int64_t object(const sim_drives::SimDrive& d, std::uint16_t index, std::uint8_t sub = 0) {
  std::int64_t v = -1;
  EXPECT_TRUE(d.read_object(index, sub, v)) << std::hex << index;
  return v;
}

TEST(DriveReactions, BootWritesEachReactionAndReadsItBack) {
  Harness h;
  h.record = true;
  ASSERT_TRUE(h.run_until([&] { return h.booted(); }, 3.0)) << h.master.boot_error();
  const JointServoConfig& c = h.cfg;
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(kAxisNames[i]);
    const sim_drives::SimDrive& d = h.drives.drive(i);
    const AxisConfig& a = c.axes[i];
    EXPECT_EQ(object(d, od::kAbortConnectionOption), 3) << "quick stop on a lost master";
    EXPECT_EQ(object(d, od::kQuickStopOption), 6);
    EXPECT_EQ(object(d, od::kFaultReactionOption), 1) << "slow-down ramp";
    EXPECT_EQ(object(d, od::kQuickStopDeceleration), std::llround(a.quick_stop_deceleration * a.velocity_counts_per_unit));
    EXPECT_EQ(object(d, od::kProfileDeceleration), std::llround(a.slow_down_deceleration * a.velocity_counts_per_unit));
    EXPECT_EQ(object(d, od::kConsumerHeartbeat, 1), (127 << 16) | 20) << "5 master heartbeats of 4 ms";
  }
  // Shipped values, by hand: wheel 40 rad/s^2 x 100000 = 4,000,000; q1 3 m/s^2 x 4,000,000.
  EXPECT_EQ(object(h.drives.drive(0), od::kQuickStopDeceleration), 4000000);
  EXPECT_EQ(object(h.drives.drive(3), od::kQuickStopDeceleration), 12000000);
  // Every download the master sent to q2 is followed by the upload of the same object.
  int writes = 0, verified = 0;
  bool pending = false;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  for (const CanFrame& f : h.master_frames) {
    canopen::SdoMessage m;
    if (f.id != canopen::kSdoRequestCobBase + 5 || !canopen::decode_sdo_request(f, 5, m)) continue;
    if (m.kind == canopen::SdoMessage::Kind::kDownloadExpedited) {
      EXPECT_FALSE(pending) << "a write before the previous one was read back";
      ++writes;
      pending = true;
      index = m.index;
      sub = m.subindex;
    } else if (m.kind == canopen::SdoMessage::Kind::kUploadRequest && pending) {
      EXPECT_EQ(m.index, index);
      EXPECT_EQ(m.subindex, sub);
      ++verified;
      pending = false;
    }
  }
  EXPECT_GT(writes, 20);
  EXPECT_EQ(verified, writes);
}

TEST(DriveReactions, ADriveThatStoresAnotherValueFailsTheBootNamingItAll) {
  auto drives = testing::default_drive_configs();
  drives[4].max_deceleration = 4.0;  // q2 clamps its ramps to 4 rad/s^2 without a word
  Harness h(testing::default_servo_config(), drives);
  h.run(1.0);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("q2 (bus 0, node 5)"), std::string::npos) << e;
  EXPECT_NE(e.find("quick stop deceleration (0x6085)"), std::string::npos) << e;
  EXPECT_NE(e.find("wrote 1600000"), std::string::npos) << e;  // 8 rad/s^2 x 200000
  EXPECT_NE(e.find("read back 800000"), std::string::npos) << e;
  EXPECT_NE(e.find("did not take the value"), std::string::npos) << e;
}

TEST(DriveReactions, ADriveWithoutTheObjectFailsTheBoot) {
  auto drives = testing::default_drive_configs();
  drives[2].missing_objects = {od::kAbortConnectionOption};
  Harness h(testing::default_servo_config(), drives);
  h.run(1.0);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("wheel_3 (bus 0, node 3)"), std::string::npos) << e;
  EXPECT_NE(e.find("abort connection option code (0x6007)"), std::string::npos) << e;
  EXPECT_NE(e.find("0x06020000 object does not exist"), std::string::npos) << e;
  EXPECT_NE(e.find("the drive must implement it"), std::string::npos) << e;
}

TEST(DriveReactions, ADriveThatRefusesTheValueFailsTheBoot) {
  auto cfg = testing::default_servo_config();
  cfg.fault_reaction_option = 7;  // not validated here on purpose: the drive refuses it
  Harness h(cfg);
  h.run(1.0);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("wheel_1 (bus 0, node 1)"), std::string::npos) << e;
  EXPECT_NE(e.find("fault reaction option code (0x605E)"), std::string::npos) << e;
  EXPECT_NE(e.find("0x06090030"), std::string::npos) << e;
}

TEST(DriveReactions, ADriveWithTwoRpdosAndTwoTpdosIsANormalDrive) {
  auto drives = testing::default_drive_configs();
  for (auto& d : drives) d.rpdo_count = d.tpdo_count = 2;
  Harness h(testing::default_servo_config(), drives);
  ASSERT_TRUE(h.boot_and_enable(0.0)) << h.master.boot_error();
  h.velocity.fill(0.3);
  h.velocity[3] = 0.1;
  h.run(0.5);
  EXPECT_TRUE(h.master.following());
  EXPECT_NEAR(h.drive("q2").velocity(), 0.3, 1e-3);
  EXPECT_NEAR(h.master.joint_state().velocity()[4], 0.3, 1e-3);
  EXPECT_TRUE(has_event(h, ServoEvent::Level::kInfo, "q2 (bus 0, node 5): RPDO3 disable skipped"));
  EXPECT_TRUE(has_event(h, ServoEvent::Level::kInfo, "TPDO4 disable skipped: the drive has no 0x1803:01 (abort 0x06020000)"));
  EXPECT_EQ(count_events(h, ServoEvent::Level::kError), 0);
  ASSERT_EQ(h.stops.size(), 1u);  // the CLEAR_OWN of the enable after the start's reset
  EXPECT_EQ(h.stops[0].command, msg::STOP_CMD_CLEAR_OWN);
}

TEST(DriveReactions, APdoTheConfigurationMapsMustExist) {
  auto drives = testing::default_drive_configs();
  drives[6].tpdo_count = 1;  // the configuration maps two TPDOs
  Harness h(testing::default_servo_config(), drives);
  h.run(1.0);
  ASSERT_EQ(h.master.boot_status(), BootStatus::kFailed);
  const std::string e = h.master.boot_error();
  EXPECT_NE(e.find("q4 (bus 0, node 7): TPDO2 disable: SDO write of 0x1801:01 aborted by the drive: 0x06020000"),
            std::string::npos) << e;
  EXPECT_NE(e.find("the configuration maps pdo.tpdos[1] but the drive has no TPDO2"), std::string::npos) << e;
}

// Decelerations other than the drives' defaults (sim_drives.yaml: 40, 3, 8, 8, 6), so that
// the ramps measured are the ones the servo wrote.
JointServoConfig config_with_ramps() {
  JointServoConfig c = testing::default_servo_config();
  const double qs[7] = {25.0, 30.0, 20.0, 2.0, 5.0, 6.0, 4.0};
  const double sd[7] = {10.0, 12.0, 8.0, 1.0, 2.0, 3.0, 2.5};
  for (std::size_t i = 0; i < 7; ++i) {
    c.axes[i].quick_stop_deceleration = qs[i];
    c.axes[i].slow_down_deceleration = sd[i];
  }
  c.validate("<test>");
  return c;
}

TEST(DriveReactions, ADeadMasterLeavesEveryDriveQuickStoppedOnItsConfiguredRamp) {
  const JointServoConfig cfg = config_with_ramps();
  Harness h(cfg);
  ASSERT_TRUE(h.boot_and_enable(0.0));
  const double v[7] = {2.0, -1.5, 1.0, 0.15, 0.5, -0.6, 0.4};
  for (std::size_t i = 0; i < 7; ++i) h.velocity[i] = v[i];
  std::int64_t last_heartbeat = -1;
  h.on_cycle_frames = [&](const std::vector<CanFrame>& frames) {
    for (const CanFrame& f : frames) {
      if (f.id == 0x700u + cfg.master_node_id) last_heartbeat = h.t;
    }
  };
  h.run(0.6);
  ASSERT_TRUE(h.master.following());
  for (std::size_t i = 0; i < 7; ++i) ASSERT_NEAR(h.drives.drive(i).velocity(), v[i], 1e-4) << i;
  // The master dies: no heartbeat, no SYNC, no RPDO from now on. Only the drives run.
  const std::int64_t dead_from = last_heartbeat;
  std::array<std::int64_t, 7> rest_at{};
  rest_at.fill(-1);
  std::array<double, 7> v_at_reaction{};
  std::array<double, 7> v_before{};
  for (int ms = 0; ms < 2000; ++ms) {
    for (std::size_t i = 0; i < 7; ++i) v_before[i] = h.drives.drive(i).velocity();
    h.t += Harness::kMs;
    h.drives.step(h.t);  // (a step integrates the millisecond that ends at h.t)
    h.drives.out().clear();
    for (std::size_t i = 0; i < 7; ++i) {
      const sim_drives::SimDrive& d = h.drives.drive(i);
      if (d.master_lost_at_ns() == h.t) v_at_reaction[i] = v_before[i];
      if (rest_at[i] < 0 && d.master_lost_at_ns() >= 0 && std::fabs(d.velocity()) < 1e-6) rest_at[i] = h.t;
    }
  }
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(kAxisNames[i]);
    const sim_drives::SimDrive& d = h.drives.drive(i);
    ASSERT_GE(d.master_lost_at_ns(), 0) << "the drive noticed the dead master";
    const double detect_ms = static_cast<double>(d.master_lost_at_ns() - dead_from) / 1e6;
    EXPECT_GT(detect_ms, cfg.master_timeout_ms);
    EXPECT_LE(detect_ms, cfg.master_timeout_ms + 2.0) << "0x1016: the consumer time";
    ASSERT_GE(rest_at[i], 0) << "at rest";
    const double stop_ms = static_cast<double>(rest_at[i] - (d.master_lost_at_ns() - Harness::kMs)) / 1e6;
    const double expected_ms = 1e3 * std::fabs(v_at_reaction[i]) / cfg.axes[i].quick_stop_deceleration;
    EXPECT_NEAR(stop_ms, expected_ms, 2.0) << "v / quick stop deceleration (0x6085)";
    EXPECT_EQ(d.state(), Cia402State::kQuickStopActive) << "0x6007 = 3, 0x605A = 6: quick stop, held";
    EXPECT_EQ(d.error_code(), 0x8130);
    std::printf("dead master: %-7s v %5.2f -> rest %6.1f ms after the drive noticed (v/decel %6.1f ms), "
                "%6.1f ms after the last heartbeat\n",
                kAxisNames[i], v_at_reaction[i], stop_ms, expected_ms,
                static_cast<double>(rest_at[i] - dead_from) / 1e6);
  }
}

TEST(DriveReactions, AFaultedDriveRampsDownOnItsFaultReactionRamp) {
  for (const std::int16_t option : {od::kFaultSlowDown, od::kFaultQuickStop}) {
    SCOPED_TRACE(option);
    JointServoConfig cfg = config_with_ramps();
    cfg.fault_reaction_option = option;
    Harness h(cfg);
    ASSERT_TRUE(h.boot_and_enable(0.0));
    h.velocity.fill(0.5);
    h.velocity[3] = 0.1;
    h.run(0.5);
    ASSERT_TRUE(h.master.following());
    sim_drives::SimDrive& q2 = h.drive("q2");
    const double v0 = q2.velocity();
    ASSERT_NEAR(v0, 0.5, 1e-4);
    q2.inject_fault(h.t, h.drives.out());
    const std::int64_t t0 = h.t;
    ASSERT_EQ(q2.state(), Cia402State::kFaultReactionActive);
    ASSERT_TRUE(h.run_until([&] { return std::fabs(q2.velocity()) < 1e-6; }, 2.0));
    const double stop_ms = static_cast<double>(h.t - t0) / 1e6;
    const double decel = option == od::kFaultSlowDown ? cfg.axes[4].slow_down_deceleration
                                                       : cfg.axes[4].quick_stop_deceleration;
    EXPECT_NEAR(stop_ms, 1e3 * v0 / decel, 2.0) << (option == 1 ? "0x6084" : "0x6085");
    h.run(0.01);
    EXPECT_EQ(q2.state(), Cia402State::kFault);
    EXPECT_TRUE(h.master.stopped());
    EXPECT_EQ(h.master.stop_reason(), msg::STOP_DRIVE_FAULT);
    std::printf("fault reaction %d: q2 v %.2f -> rest in %.1f ms (v/decel %.1f ms)\n", option, v0, stop_ms,
                1e3 * v0 / decel);
  }
}

}  // namespace
}  // namespace dtr::joint_servo
