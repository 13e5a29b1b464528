// SCIP timestamps (24-bit ms) to host time: least-delay offset, drift, wrap, restarts.
#include "dtr/leg_tracker/timestamp_mapper.hpp"

#include <gtest/gtest.h>

#include <random>

namespace dtr::leg_tracker {
namespace {

constexpr std::int64_t kMs = 1000000;

TEST(TimestampMapper, UsesTheLeastDelayedReply) {
  TimestampMapper m(18750000);  // replies come 18.75 ms after step 0
  const std::int64_t host0 = 1700000000000000000LL;  // host time of sensor ms 1000
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> jitter(0, 3000000);  // 0..3 ms transport delay
  std::int64_t last = 0;
  for (int k = 0; k < 400; ++k) {
    const std::uint32_t sensor = 1000 + 25 * static_cast<std::uint32_t>(k);
    const std::int64_t step0 = host0 + 25 * kMs * k;
    const std::int64_t recv = step0 + 18750000 + (k == 0 ? 2500000 : jitter(rng));
    last = m.map(sensor, recv);
    if (k > 50) {
      EXPECT_NEAR(static_cast<double>(last - step0), 0.0, 0.2e6) << k;
    }
  }
  EXPECT_EQ(m.resets(), 0u);
}

TEST(TimestampMapper, FollowsTheWrapOfThe24BitClock) {
  TimestampMapper m;
  const std::uint32_t start = (1u << 24) - 100;  // wraps after 100 ms
  const std::int64_t host0 = 5 * 1000 * kMs;
  for (int k = 0; k < 20; ++k) {
    const std::uint32_t sensor = (start + 25u * static_cast<std::uint32_t>(k)) & 0xFFFFFFu;
    const std::int64_t t = m.map(sensor, host0 + 25 * kMs * k);
    EXPECT_EQ(t, host0 + 25 * kMs * k) << k;
  }
  EXPECT_EQ(m.wraps(), 1u);
  EXPECT_EQ(m.resets(), 0u);
}

TEST(TimestampMapper, FollowsASensorClockRunningSlow) {
  TimestampMapper m(0, 200.0);
  // The sensor clock runs 100 ppm slow: host - sensor grows by 0.1 ms per second.
  std::int64_t err = 0;
  for (int k = 0; k < 40 * 60; ++k) {  // a minute
    const double host_s = 0.025 * k;
    const auto sensor = static_cast<std::uint32_t>(host_s * (1.0 - 100e-6) * 1000.0);
    const auto host = static_cast<std::int64_t>(host_s * 1e9);
    err = m.map(sensor, host) - host;
  }
  EXPECT_LT(std::abs(static_cast<double>(err)), 1.5e6);  // within the 1 ms resolution and drift
}

TEST(TimestampMapper, RestartsWhenTheSensorClockJumps) {
  TimestampMapper m;
  m.map(50000, 1000 * kMs);
  m.map(50025, 1025 * kMs);
  // The sensor rebooted: its clock starts again near 0.
  const std::int64_t t = m.map(10, 1050 * kMs);
  EXPECT_EQ(t, 1050 * kMs);
  EXPECT_EQ(m.resets(), 1u);
  EXPECT_EQ(m.map(35, 1075 * kMs), 1075 * kMs);
}

}  // namespace
}  // namespace dtr::leg_tracker
