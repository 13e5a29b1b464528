// The tracker's building blocks: the dance-area polygon, the constant-velocity Kalman filter,
// the circle fits, the scan projection into the base frame.
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>
#include <vector>

#include "dtr/leg_tracker/circle_fit.hpp"
#include "dtr/leg_tracker/leg_kalman.hpp"
#include "dtr/leg_tracker/polygon.hpp"
#include "dtr/leg_tracker/scan_projector.hpp"

namespace dtr::leg_tracker {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Polygon, ContainsAndRejects) {
  const Polygon square({{0.32, -1.0}, {1.6, -1.0}, {1.6, 1.0}, {0.32, 1.0}});
  EXPECT_TRUE(square.contains({0.6, 0.0}));
  EXPECT_TRUE(square.contains({1.5, -0.9}));
  EXPECT_FALSE(square.contains({0.2, 0.0}));
  EXPECT_FALSE(square.contains({1.7, 0.0}));
  EXPECT_FALSE(square.contains({0.6, 1.2}));
  // A concave "U": the notch is outside.
  const Polygon u({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}});
  EXPECT_TRUE(u.contains({0.5, 2.5}));
  EXPECT_FALSE(u.contains({1.5, 2.0}));
  EXPECT_TRUE(u.contains({1.5, 0.5}));
}

TEST(Polygon, Simplicity) {
  EXPECT_TRUE(Polygon::is_simple({{0, 0}, {1, 0}, {0, 1}}));
  EXPECT_FALSE(Polygon::is_simple({{0, 0}, {1, 0}}));
  EXPECT_FALSE(Polygon::is_simple({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // a bow tie
  EXPECT_FALSE(Polygon::is_simple({{0, 0}, {1, 0}, {2, 0}}));          // no area
  EXPECT_FALSE(Polygon::is_simple({{0, 0}, {1, 0}, {0, std::nan("")}}));
}

// 200 updates at 80 Hz of a leg moving at (0.4, -0.2) m/s, 2 mm position noise.
LegKalman track_constant_velocity(double accel_sigma, unsigned seed) {
  LegKalman kf;
  kf.reset({0.0, 0.0}, 0.01, 1.0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  const double dt = 0.0125;
  for (int i = 1; i <= 200; ++i) {
    kf.predict(dt, accel_sigma);
    const double t = i * dt;
    kf.update({0.4 * t + noise(rng), -0.2 * t + noise(rng)}, 0.002);
  }
  return kf;
}

TEST(LegKalman, ConvergesOnAConstantVelocity) {
  // A small process noise (0.05 m/s^2/sqrt(Hz)): the velocity is averaged over many
  // updates and its steady-state sigma is ~0.015 m/s, so 0.03 is a 2-sigma bound. (With
  // the tracker's 1.5 m/s^2/sqrt(Hz), made to follow a swinging foot, the filter's own
  // velocity sigma is ~0.17 m/s: one run says little; see the consistency test below.)
  const LegKalman kf = track_constant_velocity(0.05, 1);
  EXPECT_NEAR(kf.velocity().x(), 0.4, 0.03);
  EXPECT_NEAR(kf.velocity().y(), -0.2, 0.03);
  EXPECT_NEAR(kf.position().x(), 0.4 * 200 * 0.0125, 0.003);
  EXPECT_LT(std::sqrt(kf.covariance()(2, 2)), 0.03);
  const auto P = kf.covariance();
  EXPECT_TRUE((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-15);
  EXPECT_GT(P.eigenvalues().real().minCoeff(), 0.0);
}

TEST(LegKalman, ItsCovarianceIsConsistentWithItsErrors) {
  // With the tracker's process noise: over 300 runs, the RMS velocity and position errors
  // are not larger than the filter's own sigmas (an overconfident filter fails this), and
  // the velocity still comes out unbiased.
  double v2 = 0.0, p2 = 0.0, vsum = 0.0;
  const int runs = 300;
  LegKalman kf;
  for (int r = 1; r <= runs; ++r) {
    kf = track_constant_velocity(1.5, static_cast<unsigned>(r));
    const double ev = kf.velocity().x() - 0.4, ep = kf.position().x() - 0.4 * 200 * 0.0125;
    v2 += ev * ev;
    p2 += ep * ep;
    vsum += ev;
  }
  const double sv = std::sqrt(kf.covariance()(2, 2)), sp = std::sqrt(kf.covariance()(0, 0));
  EXPECT_LT(std::sqrt(v2 / runs), 1.1 * sv);
  EXPECT_LT(std::sqrt(p2 / runs), 1.1 * sp);
  EXPECT_LT(std::abs(vsum / runs), 3.0 * sv / std::sqrt(static_cast<double>(runs)));
}

TEST(LegKalman, PredictionGrowsTheCovarianceAndDecaysTheVelocity) {
  LegKalman kf;
  kf.reset({1.0, 0.0}, 0.005, 0.5);
  kf.update({1.0, 0.0}, 0.005);
  double sigma = kf.position_sigma();
  for (int i = 0; i < 10; ++i) {
    kf.predict(0.025, 1.5);
    EXPECT_GT(kf.position_sigma(), sigma);
    sigma = kf.position_sigma();
  }
  LegKalman a, b;
  a.reset({0, 0}, 0.01, 0.1);
  b.reset({0, 0}, 0.01, 0.1);
  for (int i = 1; i <= 20; ++i) {
    a.update({0.01 * i, 0}, 0.001);
    b.update({0.01 * i, 0}, 0.001);
    a.predict(0.0125, 1.5);
    b.predict(0.0125, 1.5);
  }
  const double v = a.velocity().x();
  a.predict(0.1, 1.5, 1.0);
  b.predict(0.1, 1.5, std::exp(-0.1 / 0.15));
  EXPECT_NEAR(a.velocity().x(), v, 1e-12);
  EXPECT_NEAR(b.velocity().x(), v * std::exp(-0.1 / 0.15), 1e-9);
  EXPECT_LT(b.position().x(), a.position().x());
  // dt <= 0: nothing happens.
  const auto before = a.state();
  a.predict(0.0, 1.5);
  a.predict(-1.0, 1.5);
  EXPECT_EQ(a.state(), before);
}

TEST(LegImm, AStandingFootIsStillAndASwingIsFollowed) {
  // 3 mm noise at 80 Hz. Standing for 1 s: the stance model wins and the velocity is ~0
  // (a CA filter alone has ~10 cm/s of noise there); then a minimum-jerk swing of 0.25 m in
  // 0.53 s: the swing model takes over and the velocity follows.
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 0.003);
  dtr::leg_tracker::LegImmParams p;
  dtr::leg_tracker::LegImm imm;
  dtr::leg_tracker::LegImm::State x = dtr::leg_tracker::LegImm::State::Zero();
  x.row(0) << 0.6, 0.0;
  dtr::leg_tracker::LegImm::Matrix3 P = dtr::leg_tracker::LegImm::Matrix3::Zero();
  P.diagonal() << 1e-5, 1.0, 100.0;
  imm.reset(x, P, 0.5);
  const double dt = 0.0125;
  double still2 = 0.0;
  int m = 0;
  for (int i = 1; i <= 80; ++i) {
    imm.predict(dt, p);
    imm.update(Eigen::Vector2d(0.6 + n(rng), n(rng)), 0.003);
    if (i > 20) {
      still2 += imm.velocity().squaredNorm();
      ++m;
    }
  }
  EXPECT_LT(std::sqrt(still2 / m), 0.01);
  EXPECT_LT(imm.swing_probability(), 0.2);
  const double T = 0.533, L = 0.25;
  double swing2 = 0.0, peak_prob = 0.0;
  m = 0;
  for (int i = 1; i * dt <= T; ++i) {
    const double s = i * dt / T;
    const double pos = L * s * s * s * (10 - 15 * s + 6 * s * s);
    const double vel = L / T * 30 * s * s * (1 - s) * (1 - s);
    imm.predict(dt, p);
    imm.update(Eigen::Vector2d(0.6 + pos + n(rng), n(rng)), 0.003);
    peak_prob = std::max(peak_prob, imm.swing_probability());
    if (s > 0.3 && s < 0.8) {
      swing2 += (imm.velocity().x() - vel) * (imm.velocity().x() - vel);
      ++m;
    }
  }
  EXPECT_GT(peak_prob, 0.9);
  EXPECT_LT(std::sqrt(swing2 / m), 0.15);  // peak speed 0.88 m/s
}

TEST(LegKalmanCA, FollowsAConstantAccelerationWithoutLag) {
  // A leg accelerating at 5 m/s^2 (a swing's start), 2 mm noise, 80 Hz: the CA filter's
  // velocity has no steady lag; a CV filter with the tracker's process noise lags.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.002);
  dtr::leg_tracker::LegKalmanCA ca;
  dtr::leg_tracker::LegKalman cv;
  ca.reset({0.6, 0.0}, 0.002, 1.0, 10.0);
  cv.reset({0.6, 0.0}, 0.002, 1.0);
  const double dt = 0.0125, a = 5.0;
  double ca_err = 0.0, cv_err = 0.0;
  int m = 0;
  for (int i = 1; i <= 40; ++i) {
    const double t = i * dt;
    const Eigen::Vector2d z(0.6 + 0.5 * a * t * t + n(rng), n(rng));
    ca.predict(dt, 15.0);
    cv.predict(dt, 1.0);
    ca.update(z, 0.002);
    cv.update(z, 0.002);
    if (i > 20) {
      ca_err += ca.velocity().x() - a * t;
      cv_err += cv.velocity().x() - a * t;
      ++m;
    }
  }
  EXPECT_LT(std::abs(ca_err / m), 0.03);
  EXPECT_LT(cv_err / m, -0.05);
  EXPECT_NEAR(ca.acceleration().x(), a, 2.0);
}

TEST(LegKalman, MahalanobisDistance) {
  LegKalman kf;
  kf.reset({0, 0}, 0.03, 1.0);  // position variance 9e-4
  double ld = 0.0;
  const double d2 = kf.mahalanobis2({0.05, 0.0}, 0.04, &ld);  // S = (9 + 16) e-4
  EXPECT_NEAR(d2, 0.0025 / 0.0025, 1e-9);
  EXPECT_NEAR(ld, std::log(0.0025 * 0.0025), 1e-9);
}

std::vector<Eigen::Vector2d> arc(const Eigen::Vector2d& c, double r, const Eigen::Vector2d& sensor,
                                 int n, double noise, std::mt19937& rng, std::vector<double>* ranges) {
  // Points where rays from `sensor` hit the circle, over its visible silhouette.
  std::normal_distribution<double> g(0.0, noise);
  const Eigen::Vector2d v = c - sensor;
  const double d = v.norm(), half = std::asin(r / d) * 0.98, base = std::atan2(v.y(), v.x());
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = base - half + 2 * half * i / (n - 1);
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const double b = dir.dot(v), q = r * r - d * d + b * b;
    const double t = b - std::sqrt(std::max(0.0, q)) + g(rng);
    pts.push_back(sensor + t * dir);
    if (ranges) ranges->push_back(t);
  }
  return pts;
}

TEST(CircleFit, RecoversAnExactArc) {
  std::mt19937 rng(2);
  const Eigen::Vector2d c(0.6, 0.1), s(0.24, 0.17);
  const auto pts = arc(c, 0.05, s, 60, 0.0, rng, nullptr);
  const CircleFit f = fit_circle(pts.data(), pts.size(), c + Eigen::Vector2d(-0.02, 0.01), 0.05, 0.01, 0.01);
  ASSERT_TRUE(f.ok);
  EXPECT_LT((f.centre - c).norm(), 1e-6);
  EXPECT_NEAR(f.radius, 0.05, 1e-6);
  EXPECT_LT(f.rms, 1e-7);
}

TEST(CircleFit, TheRangeSpaceFitIsUnbiasedWhereTheGeometricOneIsNot) {
  std::mt19937 rng(3);
  const Eigen::Vector2d c(0.6, 0.1), s(0.24, 0.17);
  Eigen::Vector2d bias_geo = Eigen::Vector2d::Zero(), bias_ray = Eigen::Vector2d::Zero();
  const int trials = 400;
  for (int i = 0; i < trials; ++i) {
    std::vector<double> ranges;
    const auto pts = arc(c, 0.05, s, 50, 0.01, rng, &ranges);
    const CircleFit g = fit_circle(pts.data(), pts.size(), c, 0.05, 0.01, 1.0);
    const CircleFit r = fit_circle_rays(pts.data(), ranges.data(), pts.size(), s, c, 0.05, 0.05,
                                        0.01, 1.0, 0.03);
    ASSERT_TRUE(g.ok && r.ok);
    bias_geo += g.centre - c;
    bias_ray += r.centre - c;
  }
  bias_geo /= trials;
  bias_ray /= trials;
  EXPECT_GT(bias_geo.norm(), 0.003);  // the free geometric fit comes out near the sensor
  EXPECT_LT(bias_ray.norm(), 0.0015);
}

TEST(CircleFit, LineResidual) {
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(0.1 * i, 0.5 + 0.02 * i);
  EXPECT_LT(line_fit_rms(line.data(), line.size()), 1e-12);
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {0.5, 0.1}};
  EXPECT_GT(line_fit_rms(pts.data(), pts.size()), 0.01);
}

TEST(ScanProjector, MapsRangesThroughTheMountPose) {
  const MountPose m{0.24, 0.17, 20.0 * kPi / 180.0};
  ScanProjector p({m}, Polygon({{0.0, -2.0}, {2.0, -2.0}, {2.0, 2.0}, {0.0, 2.0}}), 3.0, 5);
  const float nan = std::nanf("");
  const float ranges[5] = {0.5f, nan, 0.01f, 5.0f, 1.0f};
  ScanInput s;
  s.angle_min = -0.1;
  s.angle_increment = 0.05;
  s.range_min = 0.02;
  s.range_max = 30.0;
  s.ranges = ranges;
  s.count = 5;
  ScanPoint out[5];
  ASSERT_EQ(p.project(s, out, 5), 2u);  // NaN, below range_min, beyond max_range dropped
  const double a0 = m.yaw - 0.1, a4 = m.yaw - 0.1 + 4 * 0.05;
  EXPECT_NEAR(out[0].p.x(), 0.24 + 0.5 * std::cos(a0), 1e-6);
  EXPECT_NEAR(out[0].p.y(), 0.17 + 0.5 * std::sin(a0), 1e-6);
  EXPECT_EQ(out[0].index, 0);
  EXPECT_EQ(out[1].index, 4);
  EXPECT_NEAR(out[1].p.x(), 0.24 + std::cos(a4), 1e-6);
  EXPECT_NEAR(out[1].range, 1.0, 1e-6);
  // Outside the dance area: dropped.
  ScanProjector q({m}, Polygon({{0.0, -0.1}, {0.5, -0.1}, {0.5, 0.1}, {0.0, 0.1}}), 3.0, 5);
  EXPECT_EQ(q.project(s, out, 5), 0u);
  // A sensor index it does not know, or too many steps: nothing.
  s.sensor = 3;
  EXPECT_EQ(p.project(s, out, 5), 0u);
}

TEST(MountPose, RoundTrip) {
  const MountPose m{0.24, -0.17, -0.35};
  const Eigen::Vector2d p(0.7, 0.05);
  EXPECT_LT((m.to_base(m.to_sensor(p)) - p).norm(), 1e-12);
}

}  // namespace
}  // namespace dtr::leg_tracker
