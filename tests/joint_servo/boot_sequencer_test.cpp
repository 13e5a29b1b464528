// The boot of one drive (BootSequencer) against an emulated drive in virtual time: NMT reset,
// boot-up, the SDO plan with every write read back, NMT start, operational; the deadlines
// (no boot-up message, no operational after the start) and a drive that answers other values
// fail with a text naming the object and the values; a drive that boots by itself is
// configured again.
#include <gtest/gtest.h>

#include <string>

#include "dtr/canopen/heartbeat.hpp"
#include "dtr/canopen/nmt.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/joint_servo/boot_sequencer.hpp"
#include "recording_sink.hpp"
#include "servo_harness.hpp"

namespace dtr::joint_servo {
namespace {

using canopen::CanFrame;
using canopen::NmtState;
using testing::RecordingSink;
using Result = BootSequencer::Result;

constexpr std::int64_t kMs = 1000000;
constexpr std::size_t kQ2 = 4;

struct BootBench {
  explicit BootBench(std::vector<sim_drives::SimDriveConfig> d = testing::default_drive_configs(),
                     JointServoConfig c = testing::default_servo_config())
      : cfg(std::move(c)), drives(d), boot(cfg, cfg.axes[kQ2]) {}

  JointServoConfig cfg;
  sim_drives::SimDriveBus drives;
  BootSequencer boot;
  RecordingSink sink;
  canopen::FrameQueue out{256};
  std::int64_t t = 0;
  std::vector<Result> results;
  int nmt_starts = 0;

  std::uint8_t node() const { return cfg.axes[kQ2].node_id; }
  void note(Result r) {
    if (r != Result::kNone) results.push_back(r);
  }
  void exchange() {
    for (int guard = 0; guard < 100; ++guard) {
      bool any = false;
      CanFrame f;
      while (out.pop(f)) {
        any = true;
        canopen::NmtCommand c{};
        std::uint8_t n = 0;
        if (canopen::decode_nmt(f, c, n) && c == canopen::NmtCommand::kStart && n == node()) ++nmt_starts;
        drives.on_frame(f, t);
      }
      while (drives.out().pop(f)) {
        any = true;
        if (f.id == 0x580u + node()) note(boot.on_sdo_response(f, t, out, sink));
        std::uint8_t n = 0;
        NmtState s{};
        if (f.id == 0x700u + node() && canopen::decode_heartbeat(f, n, s)) {
          if (s == NmtState::kBootUp) boot.on_boot_up(t, out, sink);
          else if (boot.starting() && s == NmtState::kOperational) boot.on_operational(sink);
        }
      }
      if (!any) break;
    }
  }
  void run(double seconds) {
    const std::int64_t end = t + static_cast<std::int64_t>(seconds * 1e9);
    while (t < end && results.empty()) {
      t += kMs;
      drives.step(t);
      exchange();
      if (t % (4 * kMs) == 0) note(boot.step(t, false, out, sink));
      exchange();
    }
  }
};

TEST(BootSequencer, ResetConfigureStartOperational) {
  BootBench b;
  EXPECT_TRUE(b.boot.awaiting_boot_up());
  b.boot.start(b.t, b.out, b.sink);
  EXPECT_EQ(b.boot.state(), BootSequencer::State::kWaitBootUp);
  b.run(2.0);
  b.run(0.5);
  ASSERT_TRUE(b.boot.ready()) << b.boot.failure();
  EXPECT_TRUE(b.results.empty());
  EXPECT_EQ(b.boot.plan_step(), b.boot.plan().size());
  EXPECT_EQ(b.nmt_starts, 1);
  EXPECT_TRUE(b.sink.logged("q2 (bus 0, node 5): boot-up, configuring"));
  EXPECT_TRUE(b.sink.logged("q2 (bus 0, node 5): operational"));
  EXPECT_TRUE(b.sink.stops.empty());
  std::int64_t v = 0;
  ASSERT_TRUE(b.drives.drive(kQ2).read_object(canopen::od::kModesOfOperation, 0, v));
  EXPECT_EQ(v, canopen::od::kModeCsv);
  EXPECT_EQ(b.drives.drive(kQ2).heartbeat_ms(), b.cfg.heartbeat_ms);
}

TEST(BootSequencer, NoBootUpMessageFailsAfterTheTimeout) {
  auto cfg = testing::default_servo_config();
  cfg.bootup_timeout_s = 0.3;
  BootBench b(testing::default_drive_configs(), cfg);
  b.drives.drive(kQ2).set_silent(true);
  b.boot.start(b.t, b.out, b.sink);
  b.run(0.29);
  EXPECT_TRUE(b.results.empty());
  b.run(0.1);
  ASSERT_EQ(b.results.size(), 1u);
  EXPECT_EQ(b.results[0], Result::kFailed);
  EXPECT_TRUE(b.boot.failed());
  EXPECT_EQ(std::string(b.boot.failure()),
            "no boot-up message within 0.3 s after NMT reset (drive off, wrong node id or bus?)");
}

TEST(BootSequencer, AnotherProductCodeFailsNamingTheObjectAndBothValues) {
  auto drives = testing::default_drive_configs();
  drives[kQ2].product_code = 0x1234;
  BootBench b(drives);
  b.boot.start(b.t, b.out, b.sink);
  b.run(1.0);
  ASSERT_EQ(b.results.size(), 1u);
  EXPECT_EQ(b.results[0], Result::kFailed);
  const std::string e = b.boot.failure();
  EXPECT_NE(e.find("product code"), std::string::npos) << e;
  EXPECT_NE(e.find("is 0x00001234, the configuration expects 0x00000402"), std::string::npos) << e;
  EXPECT_EQ(b.nmt_starts, 0);
}

TEST(BootSequencer, NoOperationalAfterTheStartFails) {
  BootBench b;
  b.boot.start(b.t, b.out, b.sink);
  // Boot-up and configuration, but the drive goes silent once started.
  while (!b.boot.starting() && b.t < 2000 * kMs) b.run(0.001);
  ASSERT_TRUE(b.boot.starting()) << b.boot.failure();
  b.drives.drive(kQ2).set_silent(true);
  b.run(3 * b.cfg.heartbeat_ms * 1e-3 + 0.2);
  ASSERT_EQ(b.results.size(), 1u);
  EXPECT_EQ(std::string(b.boot.failure()), "no heartbeat in state operational and no TPDO after NMT start");
}

TEST(BootSequencer, TpdosAfterTheStartMeanOperational) {
  BootBench b;
  b.boot.start(b.t, b.out, b.sink);
  while (!b.boot.starting() && b.t < 2000 * kMs) b.run(0.001);
  ASSERT_TRUE(b.boot.starting());
  EXPECT_EQ(b.boot.step(b.t, /*have_status=*/true, b.out, b.sink), Result::kOperational);
  EXPECT_TRUE(b.boot.ready());
}

TEST(BootSequencer, ADriveThatBootsByItselfIsConfiguredAgainQuietly) {
  BootBench b;
  b.boot.start(b.t, b.out, b.sink);
  b.run(2.5);
  ASSERT_TRUE(b.boot.ready());
  const std::size_t logs = b.sink.logs.size();
  b.sink.logs.reserve(logs + 64);
  b.drives.drive(kQ2).power_cycle(b.t);
  while (b.boot.ready() && b.t < 3000 * kMs) b.run(0.001);
  EXPECT_FALSE(b.boot.ready()) << "its boot-up restarts the plan";
  while (!b.boot.ready() && b.t < 5000 * kMs) b.run(0.001);
  ASSERT_TRUE(b.boot.ready()) << b.boot.failure();
  bool configuring_logged = false;
  for (std::size_t i = logs; i < b.sink.logs.size(); ++i) {
    configuring_logged = configuring_logged || b.sink.logs[i].text.find("boot-up, configuring") != std::string::npos;
  }
  EXPECT_FALSE(configuring_logged) << "a reboot is the master's to report";
  EXPECT_EQ(b.nmt_starts, 2) << "configured and started again";
}

}  // namespace
}  // namespace dtr::joint_servo
