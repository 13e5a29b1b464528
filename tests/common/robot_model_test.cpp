#include "dtr/common/robot_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "dtr/testing/malloc_counter.hpp"

namespace dtr {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::string config_path(const std::string& name) { return std::string(DTR_CONFIG_DIR) + "/" + name; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const RobotModel& model() {
  static const RobotModel m = RobotModel::load(config_path("robot.urdf"));
  return m;
}

JointPositions random_q(std::mt19937& rng) {
  JointPositions q{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointLimits& l = model().limits()[j];
    std::uniform_real_distribution<double> d(l.continuous ? -kPi : l.lower,
                                             l.continuous ? kPi : l.upper);
    q[j] = d(rng);
  }
  return q;
}

::testing::AssertionResult near_identity(const Eigen::Isometry3d& t, double tol = 1e-12) {
  const double err = (t.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not identity (max error " << err << "):\n"
                                       << t.matrix();
}

// ------------------------------------------------------------------------------ loading

TEST(RobotModel, LoadsTheProjectUrdf) {
  const RobotModel& m = model();
  EXPECT_EQ(m.source(), config_path("robot.urdf"));
  EXPECT_EQ(m.robot_name(), "dance_teaching_robot");
  EXPECT_GE(m.total_mass(), 100.0);
  EXPECT_LE(m.total_mass(), 120.0);
  for (const char* f : {"base_link", "ft_sensor_link", "contact_hip_link",
                        "contact_left_hand_link", "contact_right_arm_link", "lrf_left_link",
                        "lrf_right_link", "wheel_1_link", "arms_link"}) {
    EXPECT_TRUE(m.has_frame(f)) << f;
  }
  EXPECT_FALSE(m.has_frame("no_such_link"));
  EXPECT_FALSE(m.frame_id("no_such_link").has_value());
  EXPECT_EQ(m.frame_id("base_link"), RobotModel::kBaseFrame);
  EXPECT_EQ(m.frame_name(*m.frame_id("ft_sensor_link")), "ft_sensor_link");
  EXPECT_EQ(m.frame_name(9999), "");
  for (const std::string& name : m.frame_names()) EXPECT_LE(name.size(), 31u) << name;
  // Parents first.
  for (std::size_t i = 1; i < m.frames().size(); ++i) EXPECT_LT(m.frames()[i].parent, i);
}

TEST(RobotModel, FromStringMatchesLoad) {
  const RobotModel a = RobotModel::from_string(read_text(config_path("robot.urdf")), "<text>");
  EXPECT_EQ(a.source(), "<text>");
  EXPECT_DOUBLE_EQ(a.total_mass(), model().total_mass());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(a.limits()[j].max_acceleration, model().limits()[j].max_acceleration);
  }
}

TEST(RobotModel, MissingFilesAreNamed) {
  try {
    RobotModel::load("/nonexistent/robot.urdf");
    FAIL() << "no exception";
  } catch (const RobotModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.urdf"));
  }
  try {
    RobotModel::load(config_path("robot.urdf"), "/nonexistent/limits.yaml");
    FAIL() << "no exception";
  } catch (const RobotModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/limits.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("acceleration"));
  }
}

// ------------------------------------------------------------------------------ joints

TEST(RobotModel, SevenJointsWithTypesAndLimits) {
  const RobotModel& m = model();
  const std::array<std::string, 7> names = {"wheel_1_joint", "wheel_2_joint", "wheel_3_joint",
                                            "q1_joint",      "q2_joint",      "q3_joint",
                                            "q4_joint"};
  EXPECT_EQ(m.joint_names(), names);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointLimits& l = m.limits()[j];
    SCOPED_TRACE(names[j]);
    EXPECT_GT(l.max_velocity, 0.0);
    EXPECT_GT(l.max_acceleration, 0.0);
    EXPECT_GT(l.max_effort, 0.0);
    EXPECT_TRUE(std::isfinite(l.max_acceleration));
    if (j < kQ1) {
      EXPECT_TRUE(l.continuous);
      EXPECT_TRUE(std::isinf(l.lower) && l.lower < 0);
      EXPECT_TRUE(std::isinf(l.upper) && l.upper > 0);
    } else {
      EXPECT_FALSE(l.continuous);
      EXPECT_LT(l.lower, 0.0);
      EXPECT_GT(l.upper, 0.0);
      // q1..q4 are vertical axes.
      EXPECT_NEAR(m.joint_axis_in_base(j).z(), 1.0, 1e-12);
    }
  }
  // The joint types: q1 prismatic, q2..q4 revolute, wheels continuous (rotation).
  for (const auto& f : m.frames()) {
    if (f.joint == static_cast<int>(kQ1)) {
      EXPECT_TRUE(f.prismatic);
    } else if (f.joint >= 0) {
      EXPECT_FALSE(f.prismatic) << f.name;
    }
  }
  const JointLimits& q1 = m.limits()[kQ1];
  EXPECT_DOUBLE_EQ(q1.lower, -0.05);
  EXPECT_DOUBLE_EQ(q1.upper, 0.05);
  EXPECT_DOUBLE_EQ(q1.max_velocity, 0.2);
  EXPECT_DOUBLE_EQ(q1.max_effort, 500.0);
  EXPECT_DOUBLE_EQ(q1.max_acceleration, 1.5);  // config/robot_limits.yaml
  EXPECT_DOUBLE_EQ(m.limits()[kWheel1].max_acceleration, 20.0);
}

// ------------------------------------------------------------------------------ frames

TEST(RobotModel, TransformsInvertEachOther) {
  const RobotModel& m = model();
  std::mt19937 rng(7);
  const std::vector<std::string> names = {"base_link",           "ft_sensor_link",
                                          "contact_hip_link",    "contact_left_hand_link",
                                          "contact_right_arm_link", "lrf_left_link",
                                          "lrf_right_link",       "wheel_2_link"};
  for (int trial = 0; trial < 20; ++trial) {
    const JointPositions q = random_q(rng);
    for (const auto& a : names) {
      for (const auto& b : names) {
        SCOPED_TRACE(a + " -> " + b);
        EXPECT_TRUE(near_identity(m.transform(a, b, q) * m.transform(b, a, q)));
        // Chaining through the base.
        const Eigen::Isometry3d via = m.frame_in_base(a, q).inverse() * m.frame_in_base(b, q);
        EXPECT_TRUE(near_identity(via.inverse() * m.transform(a, b, q)));
      }
    }
  }
}

TEST(RobotModel, NominalFramePoses) {
  const RobotModel& m = model();
  const JointPositions q0{};
  const Eigen::Isometry3d ft = m.frame_in_base("ft_sensor_link", q0);
  const Eigen::Isometry3d hip = m.frame_in_base("contact_hip_link", q0);
  EXPECT_NEAR(hip.translation().z(), 0.95, 1e-12);  // partner hip height
  EXPECT_GT(hip.translation().x(), 0.2);             // in front of the robot
  EXPECT_NEAR(hip.translation().y(), 0.0, 1e-12);
  // F/T sensor below q2 (q2's frame is torso_link) and below the hip contact.
  const Eigen::Isometry3d torso = m.frame_in_base("torso_link", q0);
  EXPECT_LT(ft.translation().z(), torso.translation().z());
  EXPECT_LT(ft.translation().z(), hip.translation().z());
  // Left hand to the left, right arm to the right, both in front.
  const Eigen::Vector3d lh = m.frame_in_base("contact_left_hand_link", q0).translation();
  const Eigen::Vector3d ra = m.frame_in_base("contact_right_arm_link", q0).translation();
  EXPECT_GT(lh.y(), 0.0);
  EXPECT_LT(ra.y(), 0.0);
  EXPECT_GT(lh.x(), 0.0);
  EXPECT_GT(ra.x(), 0.0);
  // The head reaches 1.8 m: its COM is below, its frame above the arms.
  EXPECT_GT(m.frame_in_base("head_link", q0).translation().z(), 1.5);
  // LRFs: 0.2 m high at the front corners, both looking forward (+x) turned 20 deg
  // outwards, fixed to the base.
  const Eigen::Isometry3d lf = m.frame_in_base("lrf_left_link", q0);
  EXPECT_NEAR(lf.translation().z(), 0.20, 1e-12);
  EXPECT_GT(lf.translation().x(), 0.0);
  EXPECT_GT(lf.translation().y(), 0.0);
  EXPECT_NEAR((lf.linear() * Eigen::Vector3d::UnitX()).x(), std::cos(20.0 * M_PI / 180.0), 1e-12);
  EXPECT_GT((lf.linear() * Eigen::Vector3d::UnitX()).y(), 0.0);
  const Eigen::Isometry3d lr = m.frame_in_base("lrf_right_link", q0);
  EXPECT_NEAR(lr.translation().z(), 0.20, 1e-12);
  EXPECT_LT(lr.translation().y(), 0.0);
  EXPECT_LT((lr.linear() * Eigen::Vector3d::UnitX()).y(), 0.0);
  EXPECT_TRUE(m.is_fixed_to_base(*m.frame_id("lrf_left_link")));
  EXPECT_TRUE(m.is_fixed_to_base(*m.frame_id("lrf_right_link")));
  EXPECT_FALSE(m.is_fixed_to_base(*m.frame_id("ft_sensor_link")));
  std::mt19937 rng(3);
  for (int i = 0; i < 10; ++i) {
    const JointPositions q = random_q(rng);
    EXPECT_TRUE(near_identity(lf.inverse() * m.frame_in_base("lrf_left_link", q)));
  }
}

TEST(RobotModel, RiseMovesTheContactsUpByExactlyQ1) {
  const RobotModel& m = model();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    JointPositions q = random_q(rng);
    q[kQ1] = 0.0;
    for (const double rise : {-0.05, -0.013, 0.02, 0.05}) {
      JointPositions qr = q;
      qr[kQ1] = rise;
      for (const char* f : {"contact_hip_link", "contact_left_hand_link",
                            "contact_right_arm_link", "ft_sensor_link"}) {
        const Eigen::Isometry3d a = m.frame_in_base(f, q);
        const Eigen::Isometry3d b = m.frame_in_base(f, qr);
        EXPECT_NEAR(b.translation().z() - a.translation().z(), rise, 1e-12) << f;
        EXPECT_NEAR((b.translation() - a.translation()).head<2>().norm(), 0.0, 1e-12) << f;
        EXPECT_TRUE(b.linear().isApprox(a.linear(), 1e-12)) << f;
      }
      // The sensor-to-contact transforms do not depend on q1.
      EXPECT_TRUE(near_identity(m.transform("ft_sensor_link", "contact_hip_link", q).inverse() *
                                m.transform("ft_sensor_link", "contact_hip_link", qr)));
    }
  }
}

TEST(RobotModel, TorsoRotationTurnsTheHipContactAboutZ) {
  const RobotModel& m = model();
  JointPositions q{};
  const Eigen::Vector3d p0 = m.frame_in_base("contact_hip_link", q).translation();
  q[kQ2] = 0.3;
  const Eigen::Isometry3d t = m.frame_in_base("contact_hip_link", q);
  const Eigen::Vector3d expected = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * p0;
  EXPECT_TRUE(t.translation().isApprox(expected, 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(t.linear()).angle(), 0.3, 1e-12);
  // q3 and q4 do not move the hip contact but do move the hands.
  JointPositions q34{};
  q34[kQ3] = 0.2;
  q34[kQ4] = -0.3;
  EXPECT_TRUE(near_identity(m.frame_in_base("contact_hip_link", JointPositions{}).inverse() *
                            m.frame_in_base("contact_hip_link", q34)));
  const Eigen::Vector3d lh0 =
      m.frame_in_base("contact_left_hand_link", JointPositions{}).translation();
  const Eigen::Vector3d lh = m.frame_in_base("contact_left_hand_link", q34).translation();
  EXPECT_TRUE(lh.isApprox(Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitZ()) * lh0, 1e-12));
}

TEST(RobotModel, WheelAnglesMoveOnlyTheWheelLinks) {
  const RobotModel& m = model();
  JointPositions q{};
  JointPositions qw = q;
  qw[kWheel1] = 1.0;
  qw[kWheel2] = -2.0;
  qw[kWheel3] = 0.5;
  for (const auto& name : m.frame_names()) {
    const bool wheel = name.rfind("wheel_", 0) == 0;
    const Eigen::Isometry3d d = m.frame_in_base(name, q).inverse() * m.frame_in_base(name, qw);
    if (wheel) {
      EXPECT_NEAR(d.translation().norm(), 0.0, 1e-12) << name;  // spins about its centre
      EXPECT_FALSE(near_identity(d, 1e-6)) << name;
    } else {
      EXPECT_TRUE(near_identity(d)) << name;
    }
  }
}

TEST(RobotModel, UnknownFrameNamesAreErrorsAndIdsAreSafe) {
  const RobotModel& m = model();
  try {
    m.transform("base_link", "ft_sensor", JointPositions{});
    FAIL() << "no exception";
  } catch (const RobotModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown frame 'ft_sensor'"));
    EXPECT_THAT(e.what(), HasSubstr("ft_sensor_link"));
  }
  EXPECT_THROW(m.payload_mass_and_com("nope", JointPositions{}), RobotModelError);
  const Eigen::Isometry3d bad = m.transform(RobotModel::FrameId{999}, 0, JointPositions{});
  EXPECT_TRUE(std::isnan(bad.matrix()(0, 0)));
}

TEST(RobotModel, IdOverloadsDoNotAllocate) {
  const RobotModel& m = model();
  const auto ft = *m.frame_id("ft_sensor_link");
  const auto hip = *m.frame_id("contact_hip_link");
  JointPositions q{};
  q[kQ1] = 0.01;
  q[kQ2] = 0.2;
  Eigen::Isometry3d t;
  Eigen::Matrix<double, 7, 7> inertia;
  MassAndCom payload{};
  testing::MallocCounter counter;
  t = m.transform(ft, hip, q);
  inertia = m.motion_space_inertia(q);
  payload = m.payload_mass_and_com(ft, q);
  const bool found = m.has_frame("contact_left_hand_link");
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(found);
  EXPECT_GT(payload.mass, 0.0);
  EXPECT_GT(inertia(0, 0), 0.0);
  EXPECT_GT(t.translation().x(), 0.0);
}

// ------------------------------------------------------------------------------ omni base

TEST(RobotModel, WheelGeometryAt120Degrees) {
  const RobotModel& m = model();
  const double expected_angle[3] = {0.0, 2.0 * kPi / 3.0, 4.0 * kPi / 3.0};
  for (std::size_t w = 0; w < 3; ++w) {
    const WheelGeometry& g = m.wheels()[w];
    SCOPED_TRACE(w);
    EXPECT_NEAR(g.radius, 0.10, 1e-12);
    EXPECT_NEAR(g.distance, 0.25, 1e-12);
    EXPECT_NEAR(g.angle, expected_angle[w], 1e-12);
    // Rolling direction: the counter-clockwise tangent.
    EXPECT_NEAR(g.rolling_direction.x(), -std::sin(g.angle), 1e-12);
    EXPECT_NEAR(g.rolling_direction.y(), std::cos(g.angle), 1e-12);
  }
}

TEST(RobotModel, WheelKinematicsInvertEachOther) {
  const RobotModel& m = model();
  EXPECT_TRUE((m.base_to_wheels() * m.wheels_to_base()).isIdentity(1e-12));
  EXPECT_TRUE((m.wheels_to_base() * m.base_to_wheels()).isIdentity(1e-12));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d twist(d(rng), d(rng), d(rng));
    EXPECT_TRUE((m.wheels_to_base() * (m.base_to_wheels() * twist)).isApprox(twist, 1e-12));
  }
}

TEST(RobotModel, PureMotionsGiveTheExpectedWheelSpeeds) {
  const RobotModel& m = model();
  const double r = 0.10;
  const double s = std::sqrt(3.0) / 2.0;
  // vx = 1 m/s: wheel_1 (front, rolls along y) stands still, the rear wheels turn opposite.
  const Eigen::Vector3d vx = m.base_to_wheels() * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_NEAR(vx(0), 0.0, 1e-12);
  EXPECT_NEAR(vx(1), -s / r, 1e-12);
  EXPECT_NEAR(vx(2), s / r, 1e-12);
  // vy = 1 m/s.
  const Eigen::Vector3d vy = m.base_to_wheels() * Eigen::Vector3d(0.0, 1.0, 0.0);
  EXPECT_NEAR(vy(0), 1.0 / r, 1e-12);
  EXPECT_NEAR(vy(1), -0.5 / r, 1e-12);
  EXPECT_NEAR(vy(2), -0.5 / r, 1e-12);
  // wz = 1 rad/s: all wheels the same speed, distance / radius.
  const Eigen::Vector3d wz = m.base_to_wheels() * Eigen::Vector3d(0.0, 0.0, 1.0);
  for (int w = 0; w < 3; ++w) EXPECT_NEAR(wz(w), 0.25 / r, 1e-12);
  // Wheel speeds of a pure translation sum to zero.
  EXPECT_NEAR(vx.sum(), 0.0, 1e-12);
  EXPECT_NEAR(vy.sum(), 0.0, 1e-12);
}

// ------------------------------------------------------------------------------ mass

TEST(RobotModel, MotionSpaceInertiaIsSymmetricPositiveDefinite) {
  const RobotModel& m = model();
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const JointPositions q = trial == 0 ? JointPositions{} : random_q(rng);
    const Eigen::Matrix<double, 7, 7> M = m.motion_space_inertia(q);
    EXPECT_TRUE(M.isApprox(M.transpose(), 1e-14));
    const Eigen::LLT<Eigen::Matrix<double, 7, 7>> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // Diagonal: the per-axis inertias.
    EXPECT_NEAR(M(0, 0), m.total_mass(), 1e-9);
    EXPECT_NEAR(M(1, 1), m.total_mass(), 1e-9);
    EXPECT_GT(M(2, 2), M(4, 4));
    EXPECT_GT(M(4, 4), M(5, 5));
    EXPECT_GT(M(5, 5), M(6, 6));
    EXPECT_GT(M(6, 6), 0.0);
  }
}

TEST(RobotModel, MotionSpaceInertiaDiagonalIsTheFullOnesBitForBit) {
  // The controller takes Md from the diagonal alone: it must be the same numbers, to the bit
  // (dtr-replay --regression compares commands bit for bit).
  const RobotModel& m = model();
  std::mt19937 rng(29);
  for (int trial = 0; trial < 2000; ++trial) {
    const JointPositions q = trial == 0 ? JointPositions{} : random_q(rng);
    const Eigen::Matrix<double, 7, 7> M = m.motion_space_inertia(q);
    const std::array<double, 7> d = m.motion_space_inertia_diagonal(q);
    for (Eigen::Index i = 0; i < 7; ++i) ASSERT_EQ(d[static_cast<std::size_t>(i)], M(i, i)) << "trial " << trial << " axis " << i;
  }
}

TEST(RobotModel, MotionSpaceInertiaDiagonalWithJointsAtZeroIsTheFullOnesBitForBit) {
  // The terms of the frames whose joints are all at +0.0 come from q = 0, computed once (the
  // controller passes the wheels as 0): every mix of joints at +0.0, -0.0 and random values.
  const RobotModel& m = model();
  std::mt19937 rng(31);
  for (int trial = 0; trial < 2000; ++trial) {
    JointPositions q = random_q(rng);
    const unsigned zero_mask = static_cast<unsigned>(trial) % 128u;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (zero_mask & (1u << j)) q[j] = (trial / 128) % 2 == 0 ? 0.0 : -0.0;
    }
    const Eigen::Matrix<double, 7, 7> M = m.motion_space_inertia(q);
    const std::array<double, 7> d = m.motion_space_inertia_diagonal(q);
    for (Eigen::Index i = 0; i < 7; ++i) {
      ASSERT_EQ(std::memcmp(&d[static_cast<std::size_t>(i)], &M(i, i), sizeof(double)), 0)
          << "trial " << trial << " axis " << i << ": " << d[static_cast<std::size_t>(i)] << " vs " << M(i, i);
    }
  }
}

TEST(RobotModel, FramesInBaseIsFrameInBaseBitForBit) {
  const RobotModel& m = model();
  std::mt19937 rng(37);
  std::vector<RobotModel::FrameId> ids;
  for (RobotModel::FrameId i = 0; i < m.frames().size(); ++i) ids.push_back(i);
  ids.push_back(m.frames().size());  // unknown: NaN, as frame_in_base()
  std::vector<Eigen::Isometry3d> out(ids.size());
  for (int trial = 0; trial < 500; ++trial) {
    const JointPositions q = random_q(rng);
    std::shuffle(ids.begin(), ids.end(), rng);
    m.frames_in_base(ids.data(), ids.size(), q, out.data());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Eigen::Isometry3d ref = m.frame_in_base(ids[k], q);
      if (ids[k] >= m.frames().size()) {
        EXPECT_TRUE(out[k].matrix().array().isNaN().any());
        continue;
      }
      ASSERT_EQ(std::memcmp(out[k].matrix().data(), ref.matrix().data(), 16 * sizeof(double)), 0)
          << "trial " << trial << " frame " << m.frame_name(ids[k]);
    }
  }
}

TEST(RobotModel, MotionSpaceInertiaDiagonalByHand) {
  const RobotModel& m = model();
  const Eigen::Matrix<double, 7, 7> M = m.motion_space_inertia(JointPositions{});
  // q1 moves everything but the base, its wheels and the LRFs.
  const double fixed = 60.0 + 3 * 1.5 + 2 * 0.13;
  EXPECT_NEAR(M(3, 3), m.total_mass() - fixed, 1e-9);
  EXPECT_NEAR(m.total_mass(), 117.06, 1e-9);
  // q4 moves arms_link and the two hand contacts (z-inertia + m * horizontal distance^2).
  const double arms = 0.631875 + 9.0 * (0.20 * 0.20 + 0.05 * 0.05);
  const double left = 3.0e-4 + 0.3 * (0.30 * 0.30 + 0.40 * 0.40);
  const double right = 3.0e-4 + 0.3 * (0.40 * 0.40 + 0.22 * 0.22);
  EXPECT_NEAR(M(6, 6), arms + left + right, 1e-9);
  // phi: everything about the base centre; q2's share couples phi and q2 (same axis).
  EXPECT_NEAR(M(2, 4), M(4, 4), 1e-9);
  EXPECT_NEAR(M(4, 5), M(5, 5), 1e-9);
  EXPECT_NEAR(M(5, 6), M(6, 6), 1e-9);
  // The rise does not couple with the planar motion (vertical axis).
  EXPECT_NEAR(M(0, 3), 0.0, 1e-12);
  EXPECT_NEAR(M(2, 3), 0.0, 1e-12);
  // Independent sum for phi.
  double izz = 0.0;
  for (const auto& f : m.frames()) {
    const Eigen::Isometry3d t = m.frame_in_base(f.name, JointPositions{});
    const Eigen::Vector3d c = t * f.com;
    izz += (t.linear() * f.inertia * t.linear().transpose())(2, 2) + f.mass * c.head<2>().squaredNorm();
  }
  EXPECT_NEAR(M(2, 2), izz, 1e-9);
}

TEST(RobotModel, PayloadBeyondTheForceSensor) {
  const RobotModel& m = model();
  const JointPositions q0{};
  const MassAndCom p = m.payload_mass_and_com("ft_sensor_link", q0);
  // ft_sensor (tool side) + torso + hip pad + upper torso + head + arms + two hands.
  EXPECT_NEAR(p.mass, 0.4 + 14.0 + 0.3 + 12.0 + 4.0 + 9.0 + 0.3 + 0.3, 1e-12);
  EXPECT_GT(p.com.z(), 0.0);  // above the sensor
  EXPECT_GT(p.com.x(), 0.0);  // the arms reach forward
  // Independent: mass-weighted mean of the downstream links' COMs.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (const char* name : {"ft_sensor_link", "torso_link", "contact_hip_link", "upper_torso_link",
                           "head_link", "arms_link", "contact_left_hand_link",
                           "contact_right_arm_link"}) {
    const auto& f = m.frames()[*m.frame_id(name)];
    sum += f.mass * (m.transform("ft_sensor_link", name, q0) * f.com);
    mass += f.mass;
  }
  EXPECT_TRUE(p.com.isApprox(sum / mass, 1e-12));
  // Mass does not depend on q, the COM turns with q2 and does not move with q1 (sensor frame).
  JointPositions q{};
  q[kQ1] = 0.04;
  q[kQ2] = 0.4;
  const MassAndCom pq = m.payload_mass_and_com("ft_sensor_link", q);
  EXPECT_DOUBLE_EQ(pq.mass, p.mass);
  EXPECT_TRUE(pq.com.isApprox(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * p.com, 1e-12));
  // The whole robot.
  EXPECT_NEAR(m.payload_mass_and_com("base_link", q0).mass, m.total_mass(), 1e-9);
  EXPECT_NEAR(m.centre_of_mass(q0).mass, m.total_mass(), 1e-9);
  EXPECT_GT(m.centre_of_mass(q0).com.z(), 0.3);
  EXPECT_LT(m.centre_of_mass(q0).com.z(), 0.9);
}

// ------------------------------------------------------------------------------ broken URDFs

class BrokenUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    urdf_ = read_text(config_path("robot.urdf"));
    limits_ = read_text(config_path("robot_limits.yaml"));
  }
  // Replaces the first `from` (which must exist) after `anchor`.
  static std::string edit(std::string text, const std::string& anchor, const std::string& from,
                          const std::string& to) {
    const std::size_t a = text.find(anchor);
    EXPECT_NE(a, std::string::npos) << anchor;
    const std::size_t p = text.find(from, a == std::string::npos ? 0 : a);
    EXPECT_NE(p, std::string::npos) << from;
    if (p != std::string::npos) text.replace(p, from.size(), to);
    return text;
  }
  // The message of the refusal ("" when it loaded).
  std::string refusal(const std::string& xml, const std::string& limits) const {
    try {
      RobotModel::from_string(xml, "broken.urdf", limits, "broken_limits.yaml");
    } catch (const RobotModelError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the broken model was accepted";
    return "";
  }
  std::string refusal(const std::string& xml) const { return refusal(xml, limits_); }

  std::string urdf_;
  std::string limits_;
};

TEST_F(BrokenUrdf, TheUnbrokenTextLoads) {
  EXPECT_NO_THROW(RobotModel::from_string(urdf_, "ok.urdf", limits_, "ok_limits.yaml"));
}

TEST_F(BrokenUrdf, MalformedXml) {
  const std::string msg = refusal(edit(urdf_, "<link name=\"torso_link\">", "</inertial>", ""));
  EXPECT_THAT(msg, HasSubstr("broken.urdf"));
  EXPECT_THAT(msg, HasSubstr("malformed XML"));
  EXPECT_THAT(msg, HasSubstr("line"));
  EXPECT_THAT(refusal(urdf_.substr(0, urdf_.size() / 2)), HasSubstr("malformed XML"));
  EXPECT_THAT(refusal(""), HasSubstr("broken.urdf"));
}

TEST_F(BrokenUrdf, MissingJoint) {
  // q3 renamed: the required joint q3_joint is missing.
  const std::string msg =
      refusal(edit(urdf_, "<joint name=\"q3_joint\"", "q3_joint", "q3_renamed_joint"));
  EXPECT_THAT(msg, HasSubstr("broken.urdf"));
  EXPECT_THAT(msg, HasSubstr("'q3_joint'"));
  EXPECT_THAT(msg, HasSubstr("missing"));
}

TEST_F(BrokenUrdf, MissingContactFrame) {
  std::string xml = edit(urdf_, "<link name=\"contact_hip_link\"", "contact_hip_link", "hip_pad");
  xml = edit(xml, "<child link=\"contact_hip_link\"", "contact_hip_link", "hip_pad");
  const std::string msg = refusal(xml);
  EXPECT_THAT(msg, HasSubstr("'contact_hip_link'"));
  EXPECT_THAT(msg, HasSubstr("missing"));
}

TEST_F(BrokenUrdf, WrongJointType) {
  const std::string msg = refusal(
      edit(urdf_, "<joint name=\"q1_joint\"", "type=\"prismatic\"", "type=\"revolute\""));
  EXPECT_THAT(msg, HasSubstr("'q1_joint'"));
  EXPECT_THAT(msg, HasSubstr("must be prismatic"));
  const std::string ft = refusal(
      edit(urdf_, "<joint name=\"ft_sensor_joint\"", "type=\"fixed\"", "type=\"continuous\""));
  EXPECT_THAT(ft, HasSubstr("'ft_sensor_joint'"));
  EXPECT_THAT(ft, HasSubstr("must be fixed"));
}

TEST_F(BrokenUrdf, NegativeMass) {
  const std::string msg =
      refusal(edit(urdf_, "<link name=\"torso_link\">", "value=\"14.0\"", "value=\"-14.0\""));
  EXPECT_THAT(msg, HasSubstr("broken.urdf"));
  EXPECT_THAT(msg, HasSubstr("'torso_link'"));
  EXPECT_THAT(msg, HasSubstr("mass -14"));
  const std::string zero =
      refusal(edit(urdf_, "<link name=\"head_link\">", "value=\"4.0\"", "value=\"0\""));
  EXPECT_THAT(zero, HasSubstr("'head_link'"));
  EXPECT_THAT(zero, HasSubstr("mass 0"));
}

TEST_F(BrokenUrdf, InertiaViolatingTheTriangleInequality) {
  const std::string msg = refusal(edit(urdf_, "<link name=\"torso_link\">",
                                       "ixx=\"0.3024\" ixy=\"0\" ixz=\"0\" iyy=\"0.2562\" iyz=\"0\" "
                                       "izz=\"0.2562\"",
                                       "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
                                       "izz=\"0.5\""));
  EXPECT_THAT(msg, HasSubstr("'torso_link'"));
  EXPECT_THAT(msg, HasSubstr("triangle inequality"));
}

TEST_F(BrokenUrdf, InertiaNotPositiveDefinite) {
  // Large products of inertia: one principal moment is negative.
  const std::string msg = refusal(edit(urdf_, "<link name=\"arms_link\">", "ixy=\"0\"",
                                       "ixy=\"0.5\""));
  EXPECT_THAT(msg, HasSubstr("'arms_link'"));
  EXPECT_THAT(msg, HasSubstr("not positive definite"));
}

TEST_F(BrokenUrdf, NonFiniteNumbers) {
  const std::string msg =
      refusal(edit(urdf_, "<link name=\"upper_torso_link\">", "value=\"12.0\"", "value=\"nan\""));
  EXPECT_THAT(msg, HasSubstr("broken.urdf"));
  EXPECT_THAT(msg, HasSubstr("upper_torso_link"));
}

TEST_F(BrokenUrdf, MissingInertial) {
  const std::string xml = edit(urdf_, "<link name=\"lrf_right_link\">",
                               "<mass value=\"0.13\"/>", "");
  // Without <mass> urdfdom refuses the inertial; with no <inertial> at all we refuse the link.
  std::string no_inertial = urdf_;
  const std::size_t a = no_inertial.find("<link name=\"lrf_right_link\">");
  const std::size_t b = no_inertial.find("<inertial>", a);
  const std::size_t e = no_inertial.find("</inertial>", b) + std::string("</inertial>").size();
  no_inertial.erase(b, e - b);
  const std::string msg = refusal(no_inertial);
  EXPECT_THAT(msg, HasSubstr("'lrf_right_link'"));
  EXPECT_THAT(msg, HasSubstr("no <inertial>"));
  EXPECT_THAT(refusal(xml), HasSubstr("broken.urdf"));
}

TEST_F(BrokenUrdf, LowerAboveUpper) {
  const std::string msg = refusal(edit(urdf_, "<joint name=\"q2_joint\"",
                                       "lower=\"-0.5\" upper=\"0.5\"",
                                       "lower=\"0.5\" upper=\"-0.5\""));
  EXPECT_THAT(msg, HasSubstr("'q2_joint'"));
  EXPECT_THAT(msg, HasSubstr("lower (0.5) > upper (-0.5)"));
}

TEST_F(BrokenUrdf, MissingLimits) {
  const std::string q3 = refusal(edit(
      urdf_, "<joint name=\"q3_joint\"",
      "<limit lower=\"-0.5\" upper=\"0.5\" velocity=\"1.5\" effort=\"100.0\"/>", ""));
  EXPECT_THAT(q3, HasSubstr("broken.urdf"));
  EXPECT_THAT(q3, HasSubstr("q3_joint"));
  const std::string wheel = refusal(edit(urdf_, "<joint name=\"wheel_2_joint\"",
                                         "<limit effort=\"30.0\" velocity=\"15.0\"/>", ""));
  EXPECT_THAT(wheel, HasSubstr("'wheel_2_joint'"));
  EXPECT_THAT(wheel, HasSubstr("no <limit>"));
  const std::string velocity = refusal(
      edit(urdf_, "<joint name=\"q1_joint\"", "velocity=\"0.2\"", "velocity=\"0\""));
  EXPECT_THAT(velocity, HasSubstr("'q1_joint'"));
  EXPECT_THAT(velocity, HasSubstr("velocity"));
  // lower == upper (e.g. no lower/upper attributes: urdfdom reads 0, 0).
  const std::string range = refusal(
      edit(urdf_, "<joint name=\"q4_joint\"", "lower=\"-0.4\" upper=\"0.4\"", ""));
  EXPECT_THAT(range, HasSubstr("'q4_joint'"));
  EXPECT_THAT(range, HasSubstr("no range of motion"));
}

TEST_F(BrokenUrdf, MissingAccelerationLimit) {
  const std::string msg = refusal(urdf_, edit(limits_, "q4_joint:", "q4_joint:", "q5_joint:"));
  EXPECT_THAT(msg, HasSubstr("broken_limits.yaml"));
  EXPECT_THAT(msg, HasSubstr("max_acceleration.q4_joint"));
  const std::string neg = refusal(urdf_, edit(limits_, "q1_joint:", "1.5", "-1.5"));
  EXPECT_THAT(neg, HasSubstr("max_acceleration.q1_joint"));
}

TEST_F(BrokenUrdf, ContactNotBehindTheSensor) {
  // The hip pad moved onto the lift column (below the F/T sensor).
  const std::string msg = refusal(edit(urdf_, "<joint name=\"contact_hip_joint\"",
                                       "<parent link=\"torso_link\"/>",
                                       "<parent link=\"lift_link\"/>"));
  EXPECT_THAT(msg, HasSubstr("'contact_hip_link'"));
  EXPECT_THAT(msg, HasSubstr("downstream of 'ft_sensor_link'"));
}

TEST_F(BrokenUrdf, ExtraMovableJoint) {
  const std::string msg = refusal(edit(urdf_, "<joint name=\"head_joint\"", "type=\"fixed\"",
                                       "type=\"continuous\""));
  EXPECT_THAT(msg, HasSubstr("'head_joint'"));
  EXPECT_THAT(msg, HasSubstr("not one of the 7 actuated joints"));
}

TEST_F(BrokenUrdf, TiltedAxis) {
  const std::string msg =
      refusal(edit(urdf_, "<joint name=\"q3_joint\"", "<axis xyz=\"0 0 1\"/>",
                   "<axis xyz=\"1 0 0\"/>"));
  EXPECT_THAT(msg, HasSubstr("'q3_joint'"));
  EXPECT_THAT(msg, HasSubstr("vertical"));
}

TEST_F(BrokenUrdf, DegenerateWheelLayout) {
  // All wheels rolling the same way: no rotation possible.
  std::string xml = edit(urdf_, "<joint name=\"wheel_2_joint\"",
                         "rpy=\"0 0 2.0943951023931957\"", "rpy=\"0 0 0\"");
  xml = edit(xml, "<joint name=\"wheel_3_joint\"", "rpy=\"0 0 4.1887902047863905\"",
             "rpy=\"0 0 0\"");
  const std::string msg = refusal(xml);
  EXPECT_THAT(msg, HasSubstr("singular"));
}

// Each URDF check of RobotModel::build names the joint, link or field it refuses.
constexpr const char* kWheelCollision =
    "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n      "
    "<geometry><cylinder radius=\"0.10\" length=\"0.05\"/>";

TEST_F(BrokenUrdf, FtSensorJointNotFixed) {
  const std::string moving = refusal(edit(urdf_, "<joint name=\"ft_sensor_joint\"",
                                          "type=\"fixed\"", "type=\"floating\""));
  EXPECT_THAT(moving, HasSubstr("joint 'ft_sensor_joint' must be fixed, is floating"));
}

TEST_F(BrokenUrdf, FrameNameTooLongForTheDdsTypes) {
  const std::string name(32, 'x');
  std::string xml = edit(urdf_, "<link name=\"head_link\">", "head_link", name);
  xml = edit(xml, "<joint name=\"head_joint\"", "<child link=\"head_link\"/>",
             "<child link=\"" + name + "\"/>");
  const std::string msg = refusal(xml);
  EXPECT_THAT(msg, HasSubstr("link '" + name + "': name longer than 31 characters"));
}

TEST_F(BrokenUrdf, ZeroJointAxis) {
  const std::string msg = refusal(
      edit(urdf_, "<joint name=\"q2_joint\"", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>"));
  EXPECT_THAT(msg, HasSubstr("joint 'q2_joint': axis must be a finite non-zero vector"));
}

TEST_F(BrokenUrdf, WheelAxisNotHorizontal) {
  const std::string msg = refusal(
      edit(urdf_, "<joint name=\"wheel_1_joint\"", "<axis xyz=\"-1 0 0\"/>", "<axis xyz=\"0 0 1\"/>"));
  EXPECT_THAT(msg, HasSubstr("joint 'wheel_1_joint': wheel axis must be horizontal"));
}

TEST_F(BrokenUrdf, WheelWithoutACollisionCylinder) {
  const std::string msg =
      refusal(edit(urdf_, "<link name=\"wheel_1_link\">", kWheelCollision,
                   "<collision><origin xyz=\"0 0 0\" rpy=\"0 1.5707963267948966 0\"/>"
                   "<geometry><box size=\"0.1 0.1 0.1\"/>"));
  EXPECT_THAT(msg, HasSubstr("link 'wheel_1_link': a wheel needs a <collision> cylinder"));
}

TEST_F(BrokenUrdf, WheelCylinderAcrossItsJointAxis) {
  const std::string msg = refusal(
      edit(urdf_, "<link name=\"wheel_1_link\">", kWheelCollision,
           "<collision><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>"
           "<geometry><cylinder radius=\"0.10\" length=\"0.05\"/>"));
  EXPECT_THAT(msg,
              HasSubstr("link 'wheel_1_link': the collision cylinder's axis is not the joint axis"));
}

TEST_F(BrokenUrdf, WheelAtTheBaseCentre) {
  const std::string msg = refusal(edit(urdf_, "<joint name=\"wheel_1_joint\"",
                                       "<origin xyz=\"0.25 0 0.10\"", "<origin xyz=\"0 0 0.10\""));
  EXPECT_THAT(msg, HasSubstr("joint 'wheel_1_joint': the wheel is at the base centre"));
}

}  // namespace
}  // namespace dtr
