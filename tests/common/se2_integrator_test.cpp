// dtr::Se2Integrator: the exact SE(2) exponential (a constant twist drives a circle whose
// chord it must land on, whatever the step count), the straight-line limit, the body-to-world
// transform, and the bits the controller's odometry golden depends on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dtr/common/se2_integrator.hpp"
#include "dtr/testing/malloc_counter.hpp"

namespace {

using dtr::Se2Integrator;
constexpr double kPi = 3.14159265358979323846;

TEST(Se2Integrator, StraightLineInTheHeadingDirection) {
  const Se2Integrator::Pose p =
      Se2Integrator::integrate({1.0, 2.0, kPi / 2.0}, 0.5, 0.0, 0.0, 2.0);
  EXPECT_NEAR(p[0], 1.0, 1e-15);
  EXPECT_NEAR(p[1], 3.0, 1e-15);
  EXPECT_EQ(p[2], kPi / 2.0);
  // Sideways (vy) in the body frame is -x in the world at heading 90 deg.
  const Se2Integrator::Pose q = Se2Integrator::integrate({0.0, 0.0, kPi / 2.0}, 0.0, 1.0, 0.0, 1.0);
  EXPECT_NEAR(q[0], -1.0, 1e-15);
  EXPECT_NEAR(q[1], 0.0, 1e-15);
}

TEST(Se2Integrator, ConstantTwistLandsOnItsCircleInOneStepOrMany) {
  // v = 1 m/s forward, w = 1 rad/s: a circle of radius 1 about (0, 1).
  const double vx = 1.0, wz = 1.0, T = kPi / 2.0;
  const Se2Integrator::Pose one = Se2Integrator::integrate({0.0, 0.0, 0.0}, vx, 0.0, wz, T);
  EXPECT_NEAR(one[0], 1.0, 1e-12);
  EXPECT_NEAR(one[1], 1.0, 1e-12);
  EXPECT_NEAR(one[2], kPi / 2.0, 1e-15);
  Se2Integrator many;
  for (int i = 0; i < 1000; ++i) many.advance(vx, 0.0, wz, T / 1000.0);
  EXPECT_NEAR(many.x(), 1.0, 1e-12);
  EXPECT_NEAR(many.y(), 1.0, 1e-12);
  EXPECT_NEAR(many.heading(), kPi / 2.0, 1e-12);
  // A first-order (Euler) integration would be off by ~1e-3 here: the test can fail.
  double ex = 0.0, ey = 0.0, eth = 0.0;
  for (int i = 0; i < 1000; ++i) {
    ex += std::cos(eth) * vx * T / 1000.0;
    ey += std::sin(eth) * vx * T / 1000.0;
    eth += wz * T / 1000.0;
  }
  EXPECT_GT(std::hypot(ex - 1.0, ey - 1.0), 1e-4);
}

TEST(Se2Integrator, TinyRotationUsesTheSeriesContinuously) {
  // Either side of |wz dt| = 1e-9 the displacement agrees to within the term (1 - cos a)/a
  // ~ a/2 that the closed form loses to rounding just above the switch (cos a rounds to 1
  // up to |a| ~ 1.5e-8): < |a| |v| / 2 ~ 4e-10 m. Kept as it is: the replay goldens were
  // recorded with it.
  const Se2Integrator::Pose below = Se2Integrator::integrate({0.0, 0.0, 0.3}, 0.7, -0.2, 0.99e-9, 1.0);
  const Se2Integrator::Pose above = Se2Integrator::integrate({0.0, 0.0, 0.3}, 0.7, -0.2, 1.01e-9, 1.0);
  EXPECT_NEAR(below[0], above[0], 1e-9);
  EXPECT_NEAR(below[1], above[1], 1e-9);
  EXPECT_NE(below[1], above[1]);  // the series keeps the lateral term, the closed form drops it
  const Se2Integrator::Pose zero = Se2Integrator::integrate({0.0, 0.0, 0.3}, 0.7, -0.2, 0.0, 1.0);
  EXPECT_EQ(zero[0], std::cos(0.3) * 0.7 - std::sin(0.3) * -0.2);
  EXPECT_EQ(zero[2], 0.3);
}

TEST(Se2Integrator, ReverseTwistReturnsToTheStart) {
  Se2Integrator s({0.4, -0.1, 1.0});
  s.advance(0.3, 0.2, -0.8, 0.5);
  s.advance(-0.3, -0.2, 0.8, 0.5);
  // Not the same path backwards in general (the heading changed), but with the twist reversed
  // over the same time the exponential is inverted exactly.
  EXPECT_NEAR(s.x(), 0.4, 1e-14);
  EXPECT_NEAR(s.y(), -0.1, 1e-14);
  EXPECT_NEAR(s.heading(), 1.0, 1e-15);
}

TEST(Se2Integrator, BodyPointIntoTheWorld) {
  const Se2Integrator s({1.0, 2.0, kPi / 2.0});
  const std::array<double, 2> w = s.to_world(1.0, 0.0);
  EXPECT_NEAR(w[0], 1.0, 1e-15);
  EXPECT_NEAR(w[1], 3.0, 1e-15);
  const std::array<double, 2> o = s.to_world(0.0, 0.0);
  EXPECT_EQ(o[0], 1.0);
  EXPECT_EQ(o[1], 2.0);
}

TEST(Se2Integrator, SameBitsAsTheFormulaTheControllerGoldensWereRecordedWith) {
  // The controller's odometry (dt = 1, the wheel increments' body displacement) before the
  // integrator was shared: the replay goldens depend on these bits.
  const double p[3] = {0.25, -0.5, 0.75}, vx = 0.013, vy = -0.004, wz = 0.021;
  const double a = wz, s = std::sin(a) / a, c = (1.0 - std::cos(a)) / a;
  const double dx = s * vx - c * vy, dy = c * vx + s * vy;
  const double ref[3] = {p[0] + std::cos(p[2]) * dx - std::sin(p[2]) * dy,
                         p[1] + std::sin(p[2]) * dx + std::cos(p[2]) * dy, p[2] + a};
  const Se2Integrator::Pose got = Se2Integrator::integrate({p[0], p[1], p[2]}, vx, vy, wz, 1.0);
  EXPECT_EQ(std::memcmp(got.data(), ref, sizeof ref), 0);
}

TEST(Se2Integrator, NoAllocation) {
  Se2Integrator s;
  dtr::testing::MallocCounter m;
  for (int i = 0; i < 100; ++i) s.advance(0.1, 0.0, 0.2, 0.01);
  EXPECT_EQ(m.count(), 0u);
}

}  // namespace
