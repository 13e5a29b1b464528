// Kinematics from the URDF: wheel speeds of pure x, y and phi motions against hand-worked
// values, the round trip motion space -> wheels -> motion space, odometry, the wrench
// transformed into the motion space, the command limits and mu_s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "dtr/admittance/command_limiter.hpp"
#include "dtr/admittance/motion_kinematics.hpp"
#include "dtr/admittance/odometry.hpp"
#include "dtr/admittance/wrench_mapper.hpp"
#include "test_support.hpp"

namespace dtr::admittance {
namespace {

class Kinematics : public ::testing::Test {
 protected:
  Kinematics() : s(testing::Setup::load()), kin(s.model) {}
  testing::Setup s;
  MotionKinematics kin;
};

// config/robot.urdf: wheels at 0, 120, 240 deg, 0.25 m from the centre, radius 0.10 m; a
// positive wheel speed rolls its centre along the CCW tangent (-sin t, cos t). So the wheel
// speed is ((-sin t) vx + (cos t) vy + 0.25 wz) / 0.10.
TEST_F(Kinematics, PureXMotion) {
  const Axes w = kin.to_drives({1.0, 0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  EXPECT_NEAR(w[1], -std::sqrt(3.0) / 2.0 / 0.10, 1e-9);  // -8.660254
  EXPECT_NEAR(w[2], std::sqrt(3.0) / 2.0 / 0.10, 1e-9);   // +8.660254
}

TEST_F(Kinematics, PureYMotion) {
  const Axes w = kin.to_drives({0, 1.0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(w[0], 10.0, 1e-9);
  EXPECT_NEAR(w[1], -5.0, 1e-9);
  EXPECT_NEAR(w[2], -5.0, 1e-9);
}

TEST_F(Kinematics, PureRotation) {
  const Axes w = kin.to_drives({0, 0, 1.0, 0, 0, 0, 0});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[static_cast<std::size_t>(i)], 2.5, 1e-9);
}

TEST_F(Kinematics, JointsMapOneToOne) {
  const Axes w = kin.to_drives({0, 0, 0, 0.01, 0.2, -0.3, 0.4});
  EXPECT_EQ(w[3], 0.01);
  EXPECT_EQ(w[4], 0.2);
  EXPECT_EQ(w[5], -0.3);
  EXPECT_EQ(w[6], 0.4);
}

TEST_F(Kinematics, RoundTripIsTheIdentity) {
  const Axes cases[] = {{0.3, -0.2, 0.5, 0.01, 0.1, -0.2, 0.3},
                        {-1.2, 0.7, -2.0, -0.05, 0, 0, 0},
                        {1e-6, -1e-6, 3.0, 0.2, 1.5, -1.5, 1.0}};
  for (const Axes& x : cases) {
    const Axes back = kin.from_drives(kin.to_drives(x));
    for (std::size_t i = 0; i < kAxes; ++i) EXPECT_NEAR(back[i], x[i], 1e-12);
    const Axes d = kin.to_drives(x);
    const Axes again = kin.to_drives(kin.from_drives(d));
    for (std::size_t i = 0; i < kAxes; ++i) EXPECT_NEAR(again[i], d[i], 1e-12);
  }
}

TEST_F(Kinematics, EffortsBalanceThePower) {
  // tau . w = F . v for any twist: the wheel torques are B^-T F.
  const Axes f = {30.0, -12.0, 4.0, 100.0, 2.0, 1.0, 0.5};
  const Axes v = {0.3, -0.1, 0.7, 0.02, 0.1, 0.2, 0.3};
  const Axes tau = kin.efforts_from_force(f);
  const Axes w = kin.to_drives(v);
  double p1 = 0.0, p2 = 0.0;
  for (std::size_t i = 0; i < kAxes; ++i) {
    p1 += tau[i] * w[i];
    p2 += f[i] * v[i];
  }
  EXPECT_NEAR(p1, p2, 1e-9);
}

TEST_F(Kinematics, OdometryFromWheelPositionsFollowsAnArc) {
  // Constant twist vx = 0.4 m/s, wz = 0.5 rad/s for 2 s: a circle of radius 0.8 m.
  Odometry odo(kin);
  const Axes rate = kin.to_drives({0.4, 0.0, 0.5, 0, 0, 0, 0});
  Axes q{};
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    for (std::size_t i = 0; i < kAxes; ++i) q[i] = rate[i] * k * 0.001;
    odo.update(q);
  }
  const double th = 0.5 * 2.0;
  EXPECT_NEAR(odo.pose()[0], 0.8 * std::sin(th), 1e-9);
  EXPECT_NEAR(odo.pose()[1], 0.8 * (1.0 - std::cos(th)), 1e-9);
  EXPECT_NEAR(odo.pose()[2], th, 1e-12);
  // Straight y motion, then a wrapped wheel angle (a drive reporting modulo 2 pi).
  Odometry straight(kin);
  straight.update(Axes{});
  Axes d = kin.to_drives({0.0, 0.1, 0.0, 0, 0, 0, 0});
  Axes wrapped = d;
  wrapped[0] = std::remainder(d[0], 2.0 * M_PI);
  straight.update(wrapped);
  EXPECT_NEAR(straight.pose()[1], 0.1, 1e-9);
}

TEST_F(Kinematics, WrenchAtTheSensorIntoTheMotionSpace) {
  WrenchMapper map(s.model, WrenchSign::robot_on_partner);
  const JointPositions q{};
  const auto ft = *s.model.frame_id("ft_sensor_link");
  const auto hip = *s.model.frame_id("contact_hip_link");
  // A force at the hip contact (0.25 m in front of the base centre) seen by the sensor.
  const Eigen::Vector3d f_b(20.0, -8.0, 5.0);
  const Eigen::Isometry3d ts = s.model.frame_in_base(ft, q);
  const Eigen::Vector3d pc = s.model.frame_in_base(hip, q).translation();
  ASSERT_NEAR(pc.x(), 0.25, 1e-12);
  ASSERT_NEAR(pc.y(), 0.0, 1e-12);
  const Eigen::Vector3d fs = ts.linear().transpose() * f_b;
  const Eigen::Vector3d ms = ts.linear().transpose() * (pc - ts.translation()).cross(f_b);
  const Axes fi = map.map(ft, {fs.x(), fs.y(), fs.z()}, {ms.x(), ms.y(), ms.z()}, q);
  EXPECT_NEAR(fi[kX], 20.0, 1e-12);
  EXPECT_NEAR(fi[kY], -8.0, 1e-12);
  EXPECT_NEAR(fi[kPhi], 0.25 * -8.0, 1e-12);  // (p x f)_z = px fy - py fx
  EXPECT_NEAR(fi[kAxisQ1], 5.0, 1e-12);       // vertical force on the lift
  EXPECT_NEAR(fi[kAxisQ2], 0.25 * -8.0, 1e-12);  // q2..q4 axes: the base's vertical line
  // The same force given in the contact frame itself, and with the opposite sign option.
  const Eigen::Isometry3d tc = s.model.frame_in_base(hip, q);
  const Eigen::Vector3d fc = tc.linear().transpose() * f_b;
  const Axes fi2 = map.map(hip, {fc.x(), fc.y(), fc.z()}, {0, 0, 0}, q);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(fi2[i], fi[i], 1e-12);
  WrenchMapper neg(s.model, WrenchSign::partner_on_robot);
  const Axes fi3 = neg.map(hip, {fc.x(), fc.y(), fc.z()}, {0, 0, 0}, q);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(fi3[i], -fi[i], 1e-12);
  // Rotated torso (q2): the contact moves, the base-frame force is what counts.
  JointPositions q2{};
  q2[kQ2] = 0.4;
  const Eigen::Isometry3d ts2 = s.model.frame_in_base(ft, q2);
  const Eigen::Vector3d pc2 = s.model.frame_in_base(hip, q2).translation();
  const Eigen::Vector3d fs2 = ts2.linear().transpose() * f_b;
  const Eigen::Vector3d ms2 = ts2.linear().transpose() * (pc2 - ts2.translation()).cross(f_b);
  const Axes fi4 = map.map(ft, {fs2.x(), fs2.y(), fs2.z()}, {ms2.x(), ms2.y(), ms2.z()}, q2);
  EXPECT_NEAR(fi4[kPhi], pc2.x() * f_b.y() - pc2.y() * f_b.x(), 1e-12);
  // Unknown frame: NaN (the core rejects it).
  EXPECT_TRUE(std::isnan(map.map(9999, {1, 0, 0}, {0, 0, 0}, q)[0]));
}

// The mapper keeps its transforms while the frame and q1..q4 stay: each result must be the
// bits a fresh mapper gives, through changes of q1..q4, of the wheels and of the frame.
TEST_F(Kinematics, WrenchMapperCacheGivesTheUncachedBits) {
  WrenchMapper cached(s.model, WrenchSign::partner_on_robot);
  const auto ft = *s.model.frame_id("ft_sensor_link");
  const auto hip = *s.model.frame_id("contact_hip_link");
  JointPositions q{};
  int changes = 0;
  for (int k = 0; k < 400; ++k) {
    if (k % 7 == 0) q[kQ1 + static_cast<std::size_t>(k % 4)] += 0.01 * (k % 3 - 1);  // the arm moves
    q[0] += 0.013;  // the wheels always turn
    const auto frame = k % 50 < 40 ? ft : hip;
    const std::array<double, 3> f{10.0 + k * 0.1, -3.0, 2.0}, m{0.1, 0.2, -0.3 + k * 0.001};
    const Axes a = cached.map(frame, f, m, q);
    const Axes b = WrenchMapper(s.model, WrenchSign::partner_on_robot).map(frame, f, m, q);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * kAxes), 0) << "call " << k;
    changes += k % 7 == 0;
  }
  EXPECT_GT(changes, 10);
}

TEST_F(Kinematics, LimiterKeepsDrivesWithinTheirLimits) {
  CommandLimiter lim(s.model, kin, 0.002, 0.02);
  const auto& l = s.model.limits();
  std::uint32_t flags = 0;
  JointPositions q{};
  // Far too fast: scaled so the fastest wheel is at its limit, direction kept.
  Axes cmd = lim.limit({3.0, 1.0, 0.0, 0, 0, 0, 0}, Axes{}, q, 10.0, flags);
  EXPECT_TRUE(flags & CommandLimiter::kVelocityLimited);
  const Axes w = kin.to_drives(cmd);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(w[static_cast<std::size_t>(i)]) / l[static_cast<std::size_t>(i)].max_velocity);
  EXPECT_NEAR(worst, 1.0, 1e-12);
  EXPECT_NEAR(cmd[1] / cmd[0], 1.0 / 3.0, 1e-12);
  // Acceleration: from rest, one step may change each wheel by at most a_max dt.
  flags = 0;
  cmd = lim.limit({1.0, 0.0, 0.0, 0, 0, 0, 0}, Axes{}, q, 0.001, flags);
  EXPECT_TRUE(flags & CommandLimiter::kAccelerationLimited);
  const Axes dw = kin.to_drives(cmd);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(dw[static_cast<std::size_t>(i)]), l[static_cast<std::size_t>(i)].max_acceleration * 0.001 * (1 + 1e-12));
  }
  // q1 near its upper limit: cannot go further up, can go down; mu_s zeroes Xd' upward.
  q[kQ1] = l[kQ1].upper - 0.001;
  flags = 0;
  Axes prev{};
  prev[kAxisQ1] = 0.05;
  cmd = lim.limit({0, 0, 0, 0.05, 0, 0, 0}, prev, q, 0.001, flags);
  EXPECT_TRUE(flags & CommandLimiter::kPositionLimited);
  EXPECT_LE(cmd[kAxisQ1], 0.05 - l[kQ1].max_acceleration * 0.001 + 1e-12);
  EXPECT_EQ(lim.position_gate({0, 0, 0, 0.05, 0, 0, 0}, q)[kAxisQ1], 0.0);
  EXPECT_EQ(lim.position_gate({0, 0, 0, -0.05, 0, 0, 0}, q)[kAxisQ1], 1.0);
  q[kQ1] = 0.0;
  EXPECT_EQ(lim.position_gate({0, 0, 0, 0.05, 0, 0, 0}, q)[kAxisQ1], 1.0);
  q[kQ2] = l[kQ2].lower + 0.01;
  EXPECT_EQ(lim.position_gate({0, 0, 0, 0, -0.1, 0, 0}, q)[kAxisQ2], 0.0);
}

}  // namespace
}  // namespace dtr::admittance
