// FixedLagPublisher: with lag 0 the newest step is published; with a lag the step nearest
// to lag before the newest (ties: the older), its estimate, with the newest step's
// processing counters; a leg with a chain gets its smoothed estimate at that step's time.
#include "dtr/leg_tracker/fixed_lag_publisher.hpp"

#include <gtest/gtest.h>

#include "dtr/testing/malloc_counter.hpp"

namespace dtr::leg_tracker {
namespace {

constexpr std::int64_t kMs = 1'000'000;

LegTrackerConfig with_lag(double lag_s) {
  LegTrackerConfig c;
  c.smoother.lag_s = lag_s;
  c.smoother.frame = SmootherFrame::kBase;
  return c;
}

LegTrackerOutput step_output(std::int64_t stamp_ns, double x) {
  LegTrackerOutput o;
  o.stamp_ns = stamp_ns;
  o.left.state = o.right.state = LegState::kTracked;
  o.left.position = {x, -0.1};
  o.right.position = {x, 0.1};
  o.partner_position = {x, 0.0};
  o.scans_used = static_cast<std::uint32_t>(stamp_ns / kMs);
  o.points = 7;
  return o;
}

TEST(FixedLagPublisher, LagZeroPublishesTheNewestStep) {
  FixedLagPublisher p(with_lag(0.0), LegImmParams{});
  EXPECT_FALSE(p.enabled());
  const LegTrackerOutput& out = p.publish(step_output(25 * kMs, 0.6));
  EXPECT_EQ(out.stamp_ns, 25 * kMs);
  EXPECT_EQ(&out, &p.output());
  EXPECT_EQ(p.publish(step_output(50 * kMs, 0.7)).stamp_ns, 50 * kMs);
}

TEST(FixedLagPublisher, PublishesTheStepNearestToLagBeforeTheNewest) {
  FixedLagPublisher p(with_lag(0.05), LegImmParams{});
  EXPECT_TRUE(p.enabled());
  // Steps every 25 ms: 50 ms before the newest is two steps back (the first ones publish the
  // oldest they have).
  EXPECT_EQ(p.publish(step_output(0, 0.60)).stamp_ns, 0);
  EXPECT_EQ(p.publish(step_output(25 * kMs, 0.61)).stamp_ns, 0);
  EXPECT_EQ(p.publish(step_output(50 * kMs, 0.62)).stamp_ns, 0);
  const LegTrackerOutput& o = p.publish(step_output(75 * kMs, 0.63));
  EXPECT_EQ(o.stamp_ns, 25 * kMs);
  EXPECT_DOUBLE_EQ(o.left.position.x(), 0.61);  // no chain: the step's estimate as it was
  EXPECT_DOUBLE_EQ(o.partner_position.x(), 0.61);
  EXPECT_EQ(o.scans_used, 75u);  // the newest step's counters
  // Ties go to the older step: steps 100 ms apart, 50 ms lag: 100 and 200 ms are both 50 ms
  // from the target 150 ms.
  FixedLagPublisher q(with_lag(0.05), LegImmParams{});
  q.publish(step_output(0, 0.6));
  q.publish(step_output(100 * kMs, 0.6));
  EXPECT_EQ(q.publish(step_output(200 * kMs, 0.6)).stamp_ns, 100 * kMs);
}

TEST(FixedLagPublisher, ALegWithAChainIsSmoothedAtThePublishedTime) {
  LegTrackerConfig c = with_lag(0.05);
  c.tracking.velocity_jerk_sigma = 15.0;
  FixedLagPublisher p(c, LegImmParams{});
  LegKalmanCA ca;
  ca.reset({0.6, -0.1}, 0.002, 1.0, 10.0);
  p.ca_start(0, 0, ca);
  p.publish(step_output(0, 0.6));
  // The left leg moves at 1 m/s in x, detected each step.
  for (int k = 1; k <= 4; ++k) {
    ca.predict(0.025, 15.0, 1.0);
    p.ca_predict(0, k * 25 * kMs, 0.025, 1.0, ca);
    ca.update({0.6 + 0.025 * k, -0.1}, 0.002);
    p.ca_update(0, ca);
    p.publish(step_output(k * 25 * kMs, 0.6));
  }
  const LegTrackerOutput& o = p.output();
  EXPECT_EQ(o.stamp_ns, 50 * kMs);
  // Smoothed with the later detections: near the true 0.65 m, not the step's 0.6 (the right
  // leg has no chain: as it was).
  EXPECT_NEAR(o.left.position.x(), 0.65, 0.005);
  EXPECT_GT(o.left.velocity.x(), 0.5);
  EXPECT_DOUBLE_EQ(o.right.position.x(), 0.6);
  EXPECT_DOUBLE_EQ(o.partner_position.x(), 0.5 * (o.left.position.x() + 0.6));
}

TEST(FixedLagPublisher, NoAllocationWhilePublishing) {
  FixedLagPublisher p(with_lag(0.05), LegImmParams{});
  const LegTrackerOutput s = step_output(0, 0.6);
  dtr::testing::MallocCounter m;
  for (int k = 0; k < 100; ++k) p.publish(s);
  EXPECT_EQ(m.count(), 0u);
}

}  // namespace
}  // namespace dtr::leg_tracker
