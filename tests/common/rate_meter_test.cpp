// The one rate meter (RateMeter): the rate over windows that close by themselves or at each
// report, the periods and their jitter from the nominal period, PeriodicLoop's statistics from
// it, and no allocation per tick.
#include "dtr/common/rate_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dtr/common/periodic_loop.hpp"
#include "dtr/testing/malloc_counter.hpp"

namespace dtr {
namespace {

constexpr std::int64_t kMs = 1000000;

TEST(RateMeter, AWindowThatClosesByItselfAfterItsLength) {
  RateMeter m(0.0, 1.0);
  const std::int64_t t0 = 5000 * kMs;
  for (int k = 0; k < 100; ++k) m.tick(t0 + k * 10 * kMs);  // 100 Hz, 0..990 ms
  EXPECT_EQ(m.hz(), 0.0) << "the first window has not lasted 1 s yet";
  m.tick(t0 + 1000 * kMs);  // the 101st tick closes it: 101 ticks in 1 s
  EXPECT_DOUBLE_EQ(m.hz(), 101.0);
  EXPECT_DOUBLE_EQ(m.last_window_s(), 1.0);
  EXPECT_EQ(m.window_ticks(), 0u);
  for (int k = 1; k <= 50; ++k) m.tick(t0 + 1000 * kMs + k * 20 * kMs);  // 50 Hz
  EXPECT_DOUBLE_EQ(m.hz(), 50.0);
}

TEST(RateMeter, AWindowClosedAtEachReport) {
  RateMeter m;
  m.start(0);
  EXPECT_EQ(m.close_window(0), 0.0) << "no length: no rate";
  EXPECT_EQ(m.hz(), 0.0);
  for (int k = 1; k <= 25; ++k) m.tick(k * 20 * kMs);
  EXPECT_DOUBLE_EQ(m.window_elapsed_s(250 * kMs), 0.25);
  EXPECT_DOUBLE_EQ(m.close_window(500 * kMs), 0.5);
  EXPECT_DOUBLE_EQ(m.hz(), 50.0);
  EXPECT_DOUBLE_EQ(m.close_window(1000 * kMs), 0.5);
  EXPECT_DOUBLE_EQ(m.hz(), 0.0) << "a window without ticks: 0 Hz";
  EXPECT_EQ(m.ticks(), 25u);
}

TEST(RateMeter, PeriodsAndJitterFromTheNominalPeriod) {
  RateMeter m(0.004);
  EXPECT_EQ(m.mean_hz(), 0.0);
  const std::int64_t wakes[] = {0, 4 * kMs, 9 * kMs, 12 * kMs, 16 * kMs};  // 4, 5, 3, 4 ms
  for (std::int64_t t : wakes) m.tick(t + 1000 * kMs);
  EXPECT_EQ(m.ticks(), 5u);
  EXPECT_EQ(m.periods(), 4u);
  EXPECT_NEAR(m.mean_period_s(), 0.004, 1e-15);
  EXPECT_NEAR(m.mean_hz(), 250.0, 1e-9);
  EXPECT_NEAR(m.min_period_s(), 0.003, 1e-15);
  EXPECT_NEAR(m.max_period_s(), 0.005, 1e-15);
  EXPECT_NEAR(m.jitter_rms_s(), std::sqrt(2e-6 / 4.0), 1e-12);  // deviations 0, +1, -1, 0 ms
  EXPECT_NEAR(m.max_abs_jitter_s(), 0.001, 1e-12);
  m.reset();
  EXPECT_EQ(m.ticks(), 0u);
  EXPECT_EQ(m.periods(), 0u);
  EXPECT_EQ(m.nominal_period_s(), 0.004);
}

TEST(RateMeter, PeriodicLoopStatisticsAreTheMetersFigures) {
  PeriodicLoop loop(0.001);
  const std::int64_t t0 = 1'000'000'000;
  loop.record(t0, t0);
  loop.record(t0 + 1'000'000, t0 + 1'100'000);
  loop.record(t0 + 2'000'000, t0 + 2'000'000);
  const LoopStatistics s = loop.statistics();
  EXPECT_EQ(s.cycles, loop.meter().ticks());
  EXPECT_EQ(s.mean_period_s, loop.meter().mean_period_s());
  EXPECT_EQ(s.jitter_rms_s, loop.meter().jitter_rms_s());
  EXPECT_NEAR(loop.meter().mean_hz(), 1000.0, 1e-9);
}

TEST(RateMeter, TickingAndClosingAllocateNothing) {
  RateMeter windowed(0.004, 0.5);
  RateMeter reported(0.004);
  testing::MallocCounter c;
  for (int k = 0; k < 10000; ++k) {
    windowed.tick(k * 4 * kMs);
    reported.tick(k * 4 * kMs);
    if (k % 100 == 0) reported.close_window(k * 4 * kMs);
  }
  EXPECT_EQ(c.count(), 0u);
  EXPECT_NEAR(windowed.hz(), 250.0, 1.0);
  EXPECT_NEAR(reported.hz(), 250.0, 1.0);
}

}  // namespace
}  // namespace dtr
