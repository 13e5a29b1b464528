// dtr-joint-servo as a process: --help, and every start-up error exits non-zero with one
// line on stderr naming the cause (bad bus address, bus load over the ceiling, drives that
// do not answer, a drive that is not what the configuration says). dtr-sim-drives likewise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "process.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr::joint_servo {
namespace {

using testing::Process;

const std::string kServo = std::string(DTR_BIN_DIR) + "/dtr-joint-servo";
const std::string kSim = std::string(DTR_BIN_DIR) + "/dtr-sim-drives";
const std::string kQos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";

std::string port_bus(int offset) {
  return "udp://239.74.163.2:" + std::to_string(20000 + (getpid() * 7 + offset) % 20000);
}
std::string domain() { return std::to_string(dtr::testing::test_domain()); }
std::string log(const char* name) { return "/tmp/dtr_js_cli_" + std::to_string(getpid()) + "_" + name; }

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(JointServoCli, HelpExitsZeroAndNamesTheOptions) {
  Process p({kServo, "--help"}, log("help"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 0);
  const std::string out = p.out();
  for (const char* opt : {"--bus", "--config", "--domain", "--qos", "--log-level", "socketcan://"}) {
    EXPECT_NE(out.find(opt), std::string::npos) << opt;
  }
  Process s({kSim, "--help"}, log("simhelp"));
  EXPECT_EQ(s.wait_exit(std::chrono::seconds(10)), 0);
  EXPECT_NE(s.out().find("--fault"), std::string::npos);
}

TEST(JointServoCli, BadBusAddress) {
  Process p({kServo, "--bus", "tcp://robot:1", "--domain", domain(), "--qos", kQos}, log("badbus"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 1);
  const std::string err = p.err();
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("dtr-joint-servo: error:"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown scheme"), std::string::npos) << err;
}

TEST(JointServoCli, BusLoadAboveTheCeilingIsRefused) {
  const std::string cfg = testing::config_variant("joint_servo.yaml", "cli_1khz", {{"cycle_hz: 250", "cycle_hz: 1000"}});
  Process p({kServo, "--config", cfg, "--bus", port_bus(1), "--domain", domain(), "--qos", kQos, "--log-level", "off"},
            log("load"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 1);
  const std::string err = p.err();
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("249.1 %"), std::string::npos) << err;
  EXPECT_NE(err.find("ceiling"), std::string::npos) << err;
  // The load is printed on stdout before the refusal.
  EXPECT_NE(p.out().find("22 frames/cycle"), std::string::npos) << p.out();
  std::remove(cfg.c_str());
}

TEST(JointServoCli, NoDrivesOnTheBus) {
  const std::string cfg = testing::config_variant("joint_servo.yaml", "cli_nodrive",
                                                  {{"bootup_timeout_s: 2.0", "bootup_timeout_s: 0.3"}});
  Process p({kServo, "--config", cfg, "--bus", port_bus(2), "--domain", domain(), "--qos", kQos, "--log-level", "off"},
            log("nodrive"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(20)), 1);
  const std::string err = p.err();
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("no boot-up message within 0.3 s"), std::string::npos) << err;
  EXPECT_NE(err.find("(bus 0, node"), std::string::npos) << err;
  std::remove(cfg.c_str());
}

TEST(JointServoCli, ADriveThatIsNotWhatTheConfigurationSays) {
  const std::string bus = port_bus(3);
  const std::string sim_cfg = testing::config_variant("sim_drives.yaml", "cli_wrongid",
                                                      {{"product_code: 0x00000402", "product_code: 0x00000403"}});
  Process sim({kSim, "--config", sim_cfg, "--bus", bus, "--log-level", "warn"}, log("wrongid_sim"));
  Process p({kServo, "--bus", bus, "--domain", domain(), "--qos", kQos, "--log-level", "off"}, log("wrongid"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(20)), 1);
  const std::string err = p.err();
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("product code (0x1018:02) is 0x00000403, the configuration expects 0x00000402"),
            std::string::npos)
      << err;
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait_exit(std::chrono::seconds(5)), 0) << sim.err();
  std::remove(sim_cfg.c_str());
}

TEST(JointServoCli, DrivesWithTwoRpdosAndTwoTpdosBoot) {
  // A drive with fewer than the four predefined PDOs is a normal drive: disabling a PDO it
  // does not have (abort 0x06020000) is skipped, at info.
  const std::string bus = port_bus(5);
  const std::string sim_cfg = testing::config_variant("sim_drives.yaml", "cli_twopdos",
                                                      {{"rpdo_count: 4", "rpdo_count: 2"}, {"tpdo_count: 4", "tpdo_count: 2"}});
  Process sim({kSim, "--config", sim_cfg, "--bus", bus, "--log-level", "warn"}, log("twopdos_sim"));
  Process p({kServo, "--bus", bus, "--domain", domain(), "--qos", kQos, "--log-level", "info"}, log("twopdos"));
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  auto all = [&] { return p.out() + p.err(); };
  while (all().find("configured and operational") == std::string::npos && p.running() &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string text = all();
  EXPECT_NE(text.find("the 7 drives are configured and operational"), std::string::npos) << text;
  EXPECT_NE(text.find("RPDO3 disable skipped: the drive has no 0x1402:01 (abort 0x06020000)"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("boot failed"), std::string::npos) << text;
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 0) << p.err();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait_exit(std::chrono::seconds(5)), 0) << sim.err();
  std::remove(sim_cfg.c_str());
}

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(JointServoCli, BootsAnIndependentlyWrittenCia402PeerWithTwoPdos) {
  // tests/joint_servo/cia402_peer.py: seven CiA 402 drives written in Python on python-can,
  // sharing no code with the servo or dtr-sim-drives, with two RPDOs and two TPDOs each and a
  // TPDO COB-ID that reads back with bit 30 set.
  if (std::system("/usr/bin/python3 -c 'import can, msgpack' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Debian python3-can / python3-msgpack not installed in /usr/bin/python3";
  }
  const std::string bus = port_bus(6);
  const std::string port = bus.substr(bus.rfind(':') + 1);
  const std::string dump = log("peer") + ".json";
  // The Python peer answers 3500 TPDOs per second: loose run-time supervision, the boot is
  // what is tested.
  const std::string cfg = testing::config_variant(
      "joint_servo.yaml", "cli_peer",
      {{"tpdo_timeout_cycles: 5", "tpdo_timeout_cycles: 1000"},
       {"heartbeat_timeout_ms: 350", "heartbeat_timeout_ms: 5000"},
       {"sdo_timeout_s: 0.05", "sdo_timeout_s: 0.5"}});
  Process peer({"/usr/bin/python3", std::string(DTR_SOURCE_DIR) + "/tests/joint_servo/cia402_peer.py", port, dump},
               log("peer"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its socket is bound
  Process p({kServo, "--config", cfg, "--bus", bus, "--domain", domain(), "--qos", kQos, "--log-level", "info"},
            log("peer_servo"));
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto all = [&] { return p.out() + p.err(); };
  while (all().find("configured and operational") == std::string::npos && p.running() &&
         std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string text = all();
  EXPECT_NE(text.find("the 7 drives are configured and operational"), std::string::npos) << text << peer.err();
  EXPECT_EQ(count_of(text, "RPDO3 disable skipped: the drive has no 0x1402:01 (abort 0x06020000)"), 7) << text;
  EXPECT_EQ(count_of(text, "TPDO4 disable skipped: the drive has no 0x1803:01 (abort 0x06020000)"), 7) << text;
  EXPECT_NE(text.find("device name 'P402'"), std::string::npos) << text;
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 0) << p.err();
  peer.signal(SIGTERM);
  ASSERT_EQ(peer.wait_exit(std::chrono::seconds(10)), 0) << peer.err();
  // What the servo left in the peer's dictionaries.
  std::ifstream in(dump);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string od = ss.str();
  EXPECT_EQ(count_of(od, "\"0x6007:00\": 3,"), 7) << od;  // quick stop on a lost master
  EXPECT_EQ(count_of(od, "\"0x605A:00\": 6,"), 7);
  EXPECT_EQ(count_of(od, "\"0x605E:00\": 1,"), 7);
  EXPECT_EQ(count_of(od, "\"0x6060:00\": 9,"), 7);
  EXPECT_EQ(count_of(od, "\"0x6085:00\": 4000000,"), 3) << "wheels: 40 rad/s^2 x 100000";
  EXPECT_EQ(count_of(od, "\"0x6085:00\": 12000000,"), 1) << "q1: 3 m/s^2 x 4000000";
  EXPECT_EQ(count_of(od, "\"0x6085:00\": 1600000,"), 2) << "q2, q3: 8 rad/s^2 x 200000";
  EXPECT_EQ(count_of(od, "\"0x6085:00\": 1200000,"), 1) << "q4: 6 rad/s^2 x 200000";
  EXPECT_EQ(count_of(od, "\"0x1A01:00\": 2,"), 7) << "TPDO2 mapped (velocity, torque)";
  EXPECT_NE(od.find("\"0x1800:01\": 1073742209,"), std::string::npos)
      << "node 1 TPDO1 0x181 enabled, bit 30 (no RTR) set by the drive: passed the read back";
  EXPECT_EQ(count_of(od, "\"0x1016:01\": 0,"), 7) << "the shutdown stopped the drives' consumer";
  std::remove(cfg.c_str());
  std::remove(dump.c_str());
}

TEST(SimDrivesCli, BadFaultSpecIsAClearError) {
  Process p({kSim, "--bus", port_bus(4), "--fault", "q9:fault"}, log("badfault"));
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 1);
  EXPECT_NE(p.err().find("no drive named 'q9'"), std::string::npos) << p.err();
  Process k({kSim, "--bus", port_bus(4), "--fault", "q1:explode"}, log("badkind"));
  EXPECT_EQ(k.wait_exit(std::chrono::seconds(10)), 1);
  EXPECT_NE(k.err().find("unknown kind 'explode'"), std::string::npos) << k.err();
}

}  // namespace
}  // namespace dtr::joint_servo
