// BaseOdometry: the twist checked (disabled, missing, not finite, stale either way), the
// odometry frame (re)started when the twist comes back, the pose integrated with the
// shared SE(2) integrator, the base <-> odometry frame conversions, the wheels' twist.
#include "dtr/leg_tracker/base_odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dtr::leg_tracker {
namespace {

constexpr std::int64_t kMs = 1'000'000;

BaseTwist twist(std::int64_t stamp_ns, double vx, double vy, double wz) {
  BaseTwist t;
  t.stamp_ns = stamp_ns;
  t.vx = vx;
  t.vy = vy;
  t.wz = wz;
  return t;
}

TEST(BaseOdometry, ChecksTheTwist) {
  OdometryConfig c;
  c.max_age_s = 0.1;
  BaseOdometry o(c, 0.5);
  const std::int64_t t = 1000 * kMs;
  EXPECT_EQ(o.check(t, nullptr), OdometryStatus::kMissing);
  BaseTwist ok = twist(t - 50 * kMs, 0.1, 0.0, 0.0);
  EXPECT_EQ(o.check(t, &ok), OdometryStatus::kUsed);
  BaseTwist old = twist(t - 150 * kMs, 0.1, 0.0, 0.0);
  EXPECT_EQ(o.check(t, &old), OdometryStatus::kStale);
  BaseTwist future = twist(t + 150 * kMs, 0.1, 0.0, 0.0);
  EXPECT_EQ(o.check(t, &future), OdometryStatus::kStale);
  BaseTwist nan = twist(t, 0.1, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(o.check(t, &nan), OdometryStatus::kInvalid);
  c.enabled = false;
  EXPECT_EQ(BaseOdometry(c, 0.5).check(t, &ok), OdometryStatus::kDisabled);
  EXPECT_STREQ(odometry_status_name(OdometryStatus::kInvalid), "not finite");
}

TEST(BaseOdometry, IntegratesFromTheFiltersTimeAndRestartsAfterAGap) {
  BaseOdometry o(OdometryConfig{}, 0.5);
  const BaseTwist v = twist(0, 1.0, 0.0, 0.0);
  EXPECT_TRUE(o.begin_step(OdometryStatus::kUsed, &v, 100 * kMs));  // (re)start
  EXPECT_TRUE(o.ok());
  o.advance(300 * kMs);
  EXPECT_NEAR(o.base().x(), 0.2, 1e-12);
  EXPECT_FALSE(o.begin_step(OdometryStatus::kUsed, &v, 300 * kMs));  // running on
  o.advance(200 * kMs);                                               // not backwards
  EXPECT_NEAR(o.base().x(), 0.2, 1e-12);
  o.advance(2000 * kMs);  // a gap: at most max_dt_s
  EXPECT_NEAR(o.base().x(), 0.7, 1e-12);
  EXPECT_TRUE(o.begin_step(OdometryStatus::kStale, nullptr, 2000 * kMs));
  EXPECT_FALSE(o.ok());
  EXPECT_TRUE(o.begin_step(OdometryStatus::kUsed, &v, 3000 * kMs));  // from where it is
  o.advance(3100 * kMs);
  EXPECT_NEAR(o.base().x(), 0.8, 1e-12);
}

TEST(BaseOdometry, BaseAndOdometryFramesRoundTrip) {
  BaseOdometry o(OdometryConfig{}, 0.5);
  const BaseTwist v = twist(0, 0.3, -0.1, 0.8);
  o.begin_step(OdometryStatus::kUsed, &v, 0);
  o.advance(400 * kMs);
  ASSERT_GT(std::abs(o.base().heading()), 0.3);
  const Eigen::Vector2d pb(0.6, -0.08), vb(0.2, 0.5);
  const Eigen::Vector2d pw = o.to_world(pb), vw = o.velocity_to_world(pb, vb);
  Eigen::Vector2d pb2, vb2;
  o.to_base(pw, vw, pb2, vb2);
  EXPECT_NEAR((pb2 - pb).norm(), 0.0, 1e-14);
  EXPECT_NEAR((vb2 - vb).norm(), 0.0, 1e-14);
  // A point standing still in the odometry frame moves in the base frame against the
  // base's twist: v_b = -v_base - w x r_b.
  o.to_base(pw, Eigen::Vector2d::Zero(), pb2, vb2);
  EXPECT_NEAR(vb2.x(), -(0.3 - 0.8 * pb.y()), 1e-14);
  EXPECT_NEAR(vb2.y(), -(-0.1 + 0.8 * pb.x()), 1e-14);
  const Eigen::Vector2d a = o.rotate_to_world(Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(a.x(), std::cos(o.base().heading()), 1e-15);
  EXPECT_NEAR(a.y(), std::sin(o.base().heading()), 1e-15);
}

TEST(BaseOdometry, TwistFromTheWheels) {
  Eigen::Matrix3d m;
  m << 1, 2, 3, 4, 5, 6, 7, 8, 10;
  const BaseTwist t = base_twist_from_wheels(m, 1.0, 0.5, -1.0, 42);
  EXPECT_EQ(t.stamp_ns, 42);
  EXPECT_DOUBLE_EQ(t.vx, 1.0 + 1.0 - 3.0);
  EXPECT_DOUBLE_EQ(t.vy, 4.0 + 2.5 - 6.0);
  EXPECT_DOUBLE_EQ(t.wz, 7.0 + 4.0 - 10.0);
  const BaseTwist n = base_twist_from_wheels(m, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0);
  BaseOdometry o(OdometryConfig{}, 0.5);
  EXPECT_EQ(o.check(0, &n), OdometryStatus::kInvalid);
}

}  // namespace
}  // namespace dtr::leg_tracker
