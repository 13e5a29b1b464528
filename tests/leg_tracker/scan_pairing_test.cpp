// ScanPairing: dtr-leg-tracker steps when every streaming sensor delivered, when the first
// pending scan waited the pairing timeout, or idle at 1.5 periods without scans; the step
// time is the latest mid-scan time.
#include "dtr/leg_tracker/scan_pairing.hpp"

#include <gtest/gtest.h>

namespace dtr::leg_tracker {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ScanPairing, StepsWhenEveryStreamingSensorDelivered) {
  ScanPairing p(2, 0.010, 40.0);
  p.start(0);
  const std::uint8_t both[] = {1, 1};
  p.on_scan(0, 1 * kMs);
  EXPECT_TRUE(p.pending(0));
  EXPECT_FALSE(p.pending(1));
  EXPECT_FALSE(p.due(2 * kMs, both));
  p.on_scan(1, 3 * kMs);
  EXPECT_TRUE(p.due(3 * kMs, both));
  p.stepped(3 * kMs);
  EXPECT_FALSE(p.pending(0));
  EXPECT_FALSE(p.pending(1));
  EXPECT_FALSE(p.due(4 * kMs, both));
}

TEST(ScanPairing, ASensorNotStreamingIsNotWaitedFor) {
  ScanPairing p(2, 0.010, 40.0);
  p.start(0);
  const std::uint8_t one[] = {1, 0};
  p.on_scan(0, 1 * kMs);
  EXPECT_TRUE(p.due(1 * kMs, one));
}

TEST(ScanPairing, TheFirstPendingScanWaitsThePairingTimeout) {
  ScanPairing p(2, 0.010, 40.0);
  p.start(0);
  const std::uint8_t both[] = {1, 1};
  p.on_scan(0, 5 * kMs);
  p.on_scan(0, 8 * kMs);  // a newer scan of the same sensor keeps the wait
  EXPECT_EQ(p.deadline(), 15 * kMs);
  EXPECT_FALSE(p.due(14 * kMs, both));
  EXPECT_TRUE(p.due(15 * kMs, both));
}

TEST(ScanPairing, IdleStepAtOneAndAHalfPeriodsWithoutScans) {
  ScanPairing p(2, 0.010, 40.0);
  EXPECT_EQ(p.idle_step_ns(), 37'500'000);
  EXPECT_EQ(p.pairing_ns(), 10 * kMs);
  p.start(100 * kMs);
  const std::uint8_t none[] = {0, 0};
  EXPECT_EQ(p.deadline(), 137'500'000);
  EXPECT_FALSE(p.due(137 * kMs, none));
  EXPECT_TRUE(p.due(138 * kMs, none));
  p.stepped(138 * kMs);
  EXPECT_FALSE(p.due(150 * kMs, none));
}

TEST(ScanPairing, StepTimeIsTheLatestMidScanTime) {
  float r[3] = {1, 1, 1};
  ScanInput a, b;
  a.stamp_ns = 1000 * kMs;
  a.count = 3;
  a.time_increment_s = 0.5;  // mid-scan 0.5 s after the stamp (exact in binary)
  a.ranges = r;
  b = a;
  b.stamp_ns = 1005 * kMs;
  const ScanInput both[] = {a, b};
  EXPECT_EQ(ScanPairing::step_time(both, 2, 0), 1505 * kMs);
  EXPECT_EQ(ScanPairing::step_time(both, 1, 0), 1500 * kMs);
  EXPECT_EQ(ScanPairing::step_time(nullptr, 0, 777), 777);
}

}  // namespace
}  // namespace dtr::leg_tracker
