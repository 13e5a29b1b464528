// config/joint_servo.yaml loads and validates strictly; the bus load of a configuration is
// computed (hand-worked numbers in the comments) and refused above the ceiling; two buses
// are a configuration.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include "dtr/common/config.hpp"
#include "dtr/joint_servo/boot_plan.hpp"
#include "dtr/joint_servo/bus_plan.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"

namespace dtr::joint_servo {
namespace {

const std::string kPath = std::string(DTR_CONFIG_DIR) + "/joint_servo.yaml";

std::string text() {
  std::ifstream in(kPath);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string t = text();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

std::string error_of(const std::string& yaml) {
  try {
    JointServoConfig::from_string(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(JointServoConfig, DefaultFileLoads) {
  const JointServoConfig c = JointServoConfig::load(kPath);
  EXPECT_EQ(c.cycle_hz, 250.0);
  EXPECT_EQ(c.buses.size(), 1u);
  EXPECT_EQ(c.buses[0], "udp://239.74.163.2:43113");
  EXPECT_EQ(c.mode, DriveMode::kCsv);
  EXPECT_EQ(c.device_type, 0x00020192u);
  ASSERT_EQ(c.rpdos.size(), 1u);
  ASSERT_EQ(c.tpdos.size(), 2u);
  EXPECT_EQ(c.rpdo_mapping(0).bytes(), 6);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(c.axes[i].name, kAxisNames[i]);
    EXPECT_EQ(c.axes[i].node_id, i + 1);
  }
  EXPECT_EQ(c.axes[3].max_velocity, 0.2);  // q1, the URDF limit
}

TEST(JointServoConfig, ErrorsNameTheKeyAndTheAllowedValues) {
  std::string e = error_of(replaced("{name: wheel_2,", "{name: wheel_9,"));
  EXPECT_NE(e.find("axes[1].name"), std::string::npos) << e;
  EXPECT_NE(e.find("'wheel_2'"), std::string::npos) << e;
  e = error_of(replaced("{name: q1, bus: 0, node_id: 4,", "{name: q1, bus: 0, node_id: 3,"));
  EXPECT_NE(e.find("axes[3].node_id"), std::string::npos) << e;
  EXPECT_NE(e.find("unique"), std::string::npos) << e;
  e = error_of(replaced("{name: q1, bus: 0,", "{name: q1, bus: 1,"));
  EXPECT_NE(e.find("axes[3].bus"), std::string::npos) << e;
  e = error_of(replaced("cycle_hz: 250", "cycle_hz: 250\nspeed: 3"));
  EXPECT_NE(e.find("speed"), std::string::npos) << e;
  e = error_of(replaced("  mode: csv", "  mode: csp"));
  EXPECT_NE(e.find("drives.mode"), std::string::npos) << e;
  e = error_of(replaced("[controlword, target_velocity]", "[controlword, target_speed]"));
  EXPECT_NE(e.find("target_speed"), std::string::npos) << e;
  e = error_of(replaced("[controlword, target_velocity]", "[target_velocity]"));
  EXPECT_NE(e.find("controlword"), std::string::npos) << e;
  e = error_of(replaced("[statusword, position_actual]", "[position_actual]"));
  EXPECT_NE(e.find("statusword"), std::string::npos) << e;
  e = error_of(replaced("    - objects: [velocity_actual, torque_actual]",
                        "    - objects: [velocity_actual, torque_actual]\n    - objects: [statusword, error_code, position_actual, velocity_actual]"));
  EXPECT_NE(e.find("pdo.tpdos[2].objects"), std::string::npos) << e;
  e = error_of(replaced("heartbeat_timeout_ms: 350", "heartbeat_timeout_ms: 90"));
  EXPECT_NE(e.find("drives.heartbeat_timeout_ms"), std::string::npos) << e;
  e = error_of(replaced("  timeout_s: 0.02", "  timeout_s: 0.001"));
  EXPECT_NE(e.find("commands.timeout_s"), std::string::npos) << e;
  e = error_of(replaced("  - udp://239.74.163.2:43113", "  - tcp://localhost"));
  EXPECT_NE(e.find("buses[0]"), std::string::npos) << e;
  e = error_of(replaced("device_type: 0x00020192", "device_type: 0x00020191"));
  EXPECT_NE(e.find("0x0192"), std::string::npos) << e;
}

TEST(JointServoConfig, BusLoadOfTheDefaultConfiguration) {
  const JointServoConfig c = JointServoConfig::load(kPath);
  const canopen::BusLoadCalculator load = c.bus_load(0);
  // SYNC 55 + 7 drives x (RPDO 6 bytes + 2 TPDOs of 6 bytes) x 115 bits = 2470 bits/cycle.
  EXPECT_EQ(load.frames_per_cycle(), 22);
  EXPECT_EQ(load.bits_per_cycle(), 2470);
  // 2470 x 250 + 7 x 65 / 0.1 + 65 / 0.004 = 617,500 + 4,550 + 16,250 = 638,300 bit/s (the
  // master heartbeat every cycle).
  EXPECT_NEAR(load.load(), 0.6383, 1e-9);
  const auto lines = check_bus_load(c, kPath);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("22 frames/cycle"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("load 63.8 %"), std::string::npos) << lines[0];
}

TEST(JointServoConfig, ALoadAboveTheCeilingIsRefused) {
  JointServoConfig c = JointServoConfig::load(kPath);
  c.cycle_hz = 1000;
  // 2470 x 1000 + 4550 + 16250 = 2,490,800 bit/s = 249.1 %.
  try {
    check_bus_load(c, kPath);
    FAIL() << "accepted a 247 % bus load";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bus 0"), std::string::npos) << m;
    EXPECT_NE(m.find("249.1 %"), std::string::npos) << m;
    EXPECT_NE(m.find("ceiling of 70 %"), std::string::npos) << m;
  }
}

TEST(JointServoConfig, TwoBusesAreAConfigurationNotACodeChange) {
  JointServoConfig c = JointServoConfig::load(kPath);
  c.buses.push_back("udp://239.74.163.2:43114");
  for (std::size_t i = 3; i < 7; ++i) c.axes[i].bus = 1;
  c.cycle_hz = 400;
  c.validate("<test>");
  // Bus 0 (3 wheels): 55 + 9 x 115 = 1090 bits; x 400 = 436,000 + 3 x 650 + 16,250 = 454,200.
  EXPECT_EQ(c.bus_load(0).bits_per_cycle(), 1090);
  EXPECT_NEAR(c.bus_load(0).load(), 0.4542, 1e-9);
  // Bus 1 (q1..q4): 55 + 12 x 115 = 1435 bits; x 400 = 574,000 + 4 x 650 + 16,250 = 592,850.
  EXPECT_EQ(c.bus_load(1).bits_per_cycle(), 1435);
  EXPECT_NEAR(c.bus_load(1).load(), 0.59285, 1e-9);
  // The 4 ms heartbeat at 2.5 ms cycles: gaps of 2.5 and 5 ms, the longest 5 ms.
  EXPECT_DOUBLE_EQ(c.master_heartbeat_period_ms(), 5.0);
  EXPECT_EQ(check_bus_load(c, "<test>").size(), 2u);
  // 400 Hz on one bus would be 2470 x 400 + 20,800 = 1,008,800 = 100.9 %: refused.
  JointServoConfig one = JointServoConfig::load(kPath);
  one.cycle_hz = 400;
  EXPECT_THROW(check_bus_load(one, "<test>"), std::runtime_error);
}

TEST(JointServoConfig, BusOverridesFromTheCommandLine) {
  JointServoConfig c = JointServoConfig::load(kPath);
  apply_bus_overrides(c, {"udp://239.74.163.2:5000"}, kPath);
  EXPECT_EQ(c.buses[0], "udp://239.74.163.2:5000");
  EXPECT_THROW(apply_bus_overrides(c, {"udp://239.74.163.2:5000", "socketcan://can1"}, kPath), std::runtime_error);
  EXPECT_ANY_THROW(apply_bus_overrides(c, {"serial://ttyS0"}, kPath));
}

TEST(BootPlan, ConfiguresIdentityModePdosAndHeartbeatInOrder) {
  const JointServoConfig c = JointServoConfig::load(kPath);
  const auto plan = build_boot_plan(c, c.axes[4]);  // q2, node 5
  ASSERT_GT(plan.size(), 20u);
  EXPECT_EQ(plan[0].op, BootStep::Op::kCheck);
  EXPECT_EQ(plan[0].index, 0x1000);
  EXPECT_EQ(plan.back().index, 0x1017) << "heartbeat producer last: monitoring starts configured";
  // RPDO1: disable, sync type 1, count 0, entries, count 2, enable with COB-ID 0x205.
  std::vector<std::pair<int, std::uint32_t>> rpdo;
  for (const BootStep& s : plan) {
    if (s.index == 0x1400 || s.index == 0x1600) rpdo.push_back({s.index * 256 + s.subindex, s.value});
  }
  const std::vector<std::pair<int, std::uint32_t>> expected = {
      {0x140001, 0x80000205}, {0x140002, 1},          {0x160000, 0},
      {0x160001, 0x60400010}, {0x160002, 0x60FF0020}, {0x160000, 2},
      {0x140001, 0x205}};
  EXPECT_EQ(rpdo, expected);
  int disabled_unused = 0;
  for (const BootStep& s : plan) {
    if ((s.index == 0x1401 || s.index == 0x1403 || s.index == 0x1802 || s.index == 0x1803) && s.subindex == 1) {
      EXPECT_NE(s.value & 0x80000000u, 0u);
      ++disabled_unused;
    }
  }
  EXPECT_EQ(disabled_unused, 4);
  for (const BootStep& s : plan) {
    // The unused PDOs may be absent from the drive; the used ones may not.
    const bool comm = (s.index >= 0x1400 && s.index <= 0x1403) || (s.index >= 0x1800 && s.index <= 0x1803);
    const bool used = s.index == 0x1400 || s.index == 0x1800 || s.index == 0x1801;
    if (comm && s.subindex == 1) {
      EXPECT_EQ(s.skip_if_absent, !used) << std::hex << s.index;
      EXPECT_EQ(s.compare_mask, 0xBFFFFFFFu) << "bit 30 of a COB-ID is the drive's";
    } else {
      EXPECT_FALSE(s.skip_if_absent) << std::hex << s.index;
    }
  }
}

TEST(BootPlan, WritesTheDriveReactionsFromTheConfiguration) {
  const JointServoConfig c = JointServoConfig::load(kPath);
  const AxisConfig& q2 = c.axes[4];
  const auto plan = build_boot_plan(c, q2);
  auto find = [&](std::uint16_t index) -> const BootStep* {
    for (const BootStep& s : plan) {
      if (s.index == index && s.op == BootStep::Op::kWrite) return &s;
    }
    return nullptr;
  };
  // index, value, size
  const std::tuple<std::uint16_t, std::uint32_t, std::uint8_t> expected[] = {
      {0x6007, 3, 2},              // abort connection: quick stop
      {0x605A, 6, 2},              // quick stop: quick-stop ramp, stay in quick stop active
      {0x605E, 1, 2},              // fault reaction: slow-down ramp
      {0x6085, 8 * 200000, 4},     // 8 rad/s^2 x 200000 velocity units per rad/s
      {0x6084, 8 * 200000, 4}};
  for (const auto& [index, value, size] : expected) {
    const BootStep* s = find(index);
    ASSERT_NE(s, nullptr) << std::hex << index;
    EXPECT_EQ(s->value, value) << std::hex << index;
    EXPECT_EQ(s->size, size) << std::hex << index;
    EXPECT_EQ(s->subindex, 0);
    EXPECT_FALSE(s->skip_if_absent);
    EXPECT_NE(std::string(s->if_absent).find("must implement"), std::string::npos);
  }
  EXPECT_EQ(q2.acceleration_units(0.0000026), 1u) << "rounded";
  EXPECT_EQ(c.axes[3].acceleration_units(3.0), 12000000u) << "q1: 3 m/s^2 x 4,000,000";
}

TEST(JointServoConfig, TheDriveReactionsAreRampsOrRefused) {
  const JointServoConfig c = JointServoConfig::load(kPath);
  EXPECT_EQ(c.abort_connection_option, 3);
  EXPECT_EQ(c.fault_reaction_option, 1);
  EXPECT_EQ(c.quick_stop_option, 6);
  EXPECT_EQ(c.axes[0].quick_stop_deceleration, 40.0);
  EXPECT_EQ(c.axes[3].slow_down_deceleration, 3.0);
  std::string e = error_of(replaced("abort_connection_option: 3", "abort_connection_option: 0"));
  EXPECT_NE(e.find("drives.abort_connection_option"), std::string::npos) << e;
  EXPECT_NE(e.find("3 (quick stop) or 1"), std::string::npos) << e;
  e = error_of(replaced("abort_connection_option: 3", "abort_connection_option: 2"));
  EXPECT_NE(e.find("coast"), std::string::npos) << e;
  e = error_of(replaced("fault_reaction_option: 1", "fault_reaction_option: 0"));
  EXPECT_NE(e.find("drives.fault_reaction_option"), std::string::npos) << e;
  e = error_of(replaced("quick_stop_option: 6", "quick_stop_option: 0"));
  EXPECT_NE(e.find("drives.quick_stop_option"), std::string::npos) << e;
  EXPECT_TRUE(error_of(replaced("quick_stop_option: 6", "quick_stop_option: 2")).empty());
  EXPECT_TRUE(error_of(replaced("fault_reaction_option: 1", "fault_reaction_option: 2")).empty());
  EXPECT_TRUE(error_of(replaced("abort_connection_option: 3", "abort_connection_option: 1")).empty());
  e = error_of(replaced("max_torque: 150.0, quick_stop_deceleration: 8.0", "max_torque: 150.0, quick_stop_deceleration: 0"));
  EXPECT_NE(e.find("axes[4].quick_stop_deceleration"), std::string::npos) << e;
  EXPECT_NE(e.find("0x6085"), std::string::npos) << e;
  e = error_of(replaced("slow_down_deceleration: 8.0}", "slow_down_deceleration: 30000.0}"));  // > 2^32 units
  EXPECT_NE(e.find("axes[4].slow_down_deceleration"), std::string::npos) << e;
  e = error_of(replaced("master_timeout_ms: 20 ", "master_timeout_ms: 0 "));
  EXPECT_NE(e.find("drives.master_timeout_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("dead master"), std::string::npos) << e;
  // Fewer than 3 heartbeat periods: one lost heartbeat frame would stop the robot.
  e = error_of(replaced("master_timeout_ms: 20 ", "master_timeout_ms: 11 "));
  EXPECT_NE(e.find("drives.master_timeout_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 3 master heartbeat periods (3 x 4.0"), std::string::npos) << e;
  EXPECT_TRUE(error_of(replaced("master_timeout_ms: 20 ", "master_timeout_ms: 12 ")).empty());
  // A heartbeat period between cycles counts as the next whole cycle: 5 ms -> 8 ms, 3 x 8 = 24.
  e = error_of(replaced("  heartbeat_ms: 4 ", "  heartbeat_ms: 5 "));
  EXPECT_NE(e.find("3 x 8.0"), std::string::npos) << e;
  // The stale-feedback check: a window in which an encoder may legitimately not tick is refused.
  e = error_of(replaced("stale_feedback_velocity: 0.02", "stale_feedback_velocity: 0.001"));
  EXPECT_NE(e.find("drives.stale_feedback_velocity"), std::string::npos) << e;
  EXPECT_NE(e.find("wheel_1"), std::string::npos) << e;
  e = error_of(replaced("stale_feedback_cycles: 5", "stale_feedback_cycles: 1"));
  EXPECT_NE(e.find("drives.stale_feedback_cycles"), std::string::npos) << e;
  e = error_of(replaced("  heartbeat_ms: 4 ", "  heartbeat_ms: 0 "));
  EXPECT_NE(e.find("master.heartbeat_ms"), std::string::npos) << e;
  e = error_of(replaced(", slow_down_deceleration: 6.0}", "}"));
  EXPECT_NE(e.find("slow_down_deceleration"), std::string::npos) << e;
}

}  // namespace
}  // namespace dtr::joint_servo
