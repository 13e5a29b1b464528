// Leg candidates from one synthetic scan: a leg, two touching legs (split at the junction),
// a partly hidden leg, walls and boards (no legs), mixed pixels, noise.
#include "dtr/leg_tracker/leg_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dtr/sim_lrf/scan_synthesizer.hpp"
#include "dtr/sim_lrf/sim_lrf_config.hpp"

namespace dtr::leg_tracker {
namespace {

class DetectorTest : public ::testing::Test {
 protected:
  DetectorTest()
      : mount_(sim_lrf::mount_pose_from_urdf(std::string(DTR_CONFIG_DIR) + "/robot.urdf", "lrf_left_link")),
        cfg_(default_leg_tracker_config()),
        detector_(cfg_, {{mount_.x, mount_.y, mount_.yaw}}, 1081),
        projector_({{mount_.x, mount_.y, mount_.yaw}}, Polygon(cfg_.dance_area), 3.0, 1081) {}

  // Candidates of one scan of `legs` and `scene`.
  std::vector<LegCandidate> detect(const sim_lrf::LegPair& legs, const sim_lrf::Scene& scene,
                                   double noise = 0.0, double mixed = 0.0, unsigned seed = 1) {
    sim_lrf::NoiseModel n;
    n.range_sigma = noise;
    n.mixed_pixel_probability = mixed;
    sim_lrf::ScanSynthesizer s(model_, n, seed);
    std::vector<std::uint32_t> mm(1081);
    s.synthesize(mount_, scene, legs, mm.data());
    ranges_.resize(1081);
    for (std::size_t i = 0; i < mm.size(); ++i) {
      ranges_[i] = mm[i] < 20 ? std::numeric_limits<float>::quiet_NaN() : mm[i] * 1e-3f;
    }
    ScanInput in;
    in.angle_min = model_.angle(0);
    in.angle_increment = model_.angle(1) - model_.angle(0);
    in.range_min = 0.02;
    in.range_max = 30.0;
    in.ranges = ranges_.data();
    in.count = ranges_.size();
    std::vector<ScanPoint> pts(1081);
    const std::size_t np = projector_.project(in, pts.data(), pts.size());
    Segment segs[64];
    const std::size_t ns = detector_.segment(pts.data(), np, in.angle_increment, segs, 64);
    std::vector<LegCandidate> out;
    rejected_.clear();
    for (std::size_t i = 0; i < ns; ++i) {
      LegCandidate c[4];
      Rejection why = Rejection::kNone;
      const std::size_t k = detector_.detect(pts.data(), segs[i], in.angle_increment, c, 4, &why);
      out.insert(out.end(), c, c + k);
      if (k == 0) {
        const Eigen::Vector2d mid = 0.5 * (pts[segs[i].begin].p + pts[segs[i].end - 1].p);
        rejected_ += "(" + std::to_string(mid.x()) + ", " + std::to_string(mid.y()) + "): " +
                     std::to_string(static_cast<int>(why)) + "; ";
      }
    }
    return out;
  }

  static sim_lrf::LegPair legs(Eigen::Vector2d l, Eigen::Vector2d r, bool both = true) {
    sim_lrf::LegPair p;
    p.left = l;
    p.right = r;
    p.right_present = both;
    p.radius = 0.05;
    return p;
  }

  sim_lrf::SensorModel model_;
  sim_lrf::Pose2D mount_;
  LegTrackerConfig cfg_;
  LegDetector detector_;
  ScanProjector projector_;
  std::vector<float> ranges_;
  std::string rejected_;  // segments without a candidate in the last detect(): centre, Rejection
};

TEST_F(DetectorTest, OneLegOneCandidateAtItsCentre) {
  const auto c = detect(legs({0.6, -0.05}, {0, 0}, false), {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_LT((c[0].centre - Eigen::Vector2d(0.6, -0.05)).norm(), 0.002);
  EXPECT_NEAR(c[0].radius, 0.05, 0.003);
  EXPECT_TRUE(c[0].from_width);  // both ends are silhouette edges
  EXPECT_GT(c[0].points, 20);
}

TEST_F(DetectorTest, TwoTouchingLegsAreSplitAtTheJunction) {
  // Side by side for this laser, 2 mm apart: one segment.
  const Eigen::Vector2d s(mount_.x, mount_.y), a(0.62, -0.02);
  const Eigen::Vector2d dir = (a - s).normalized(), side(-dir.y(), dir.x());
  const Eigen::Vector2d b = a + 0.102 * side;
  const auto c = detect(legs(a, b), {});
  ASSERT_EQ(c.size(), 2u);
  for (const auto& x : c) EXPECT_TRUE(x.from_split);
  const double e = std::min((c[0].centre - a).norm() + (c[1].centre - b).norm(),
                            (c[0].centre - b).norm() + (c[1].centre - a).norm());
  EXPECT_LT(e, 0.02);
}

TEST_F(DetectorTest, APartlyHiddenLegStillGivesACandidate) {
  // The right leg in front covers part of the left one.
  const Eigen::Vector2d s(mount_.x, mount_.y), far(0.8, -0.1);
  const Eigen::Vector2d dir = (far - s).normalized(), side(-dir.y(), dir.x());
  const Eigen::Vector2d near = s + 0.3 * dir + 0.06 * side;
  const auto c = detect(legs(far, near), {});
  ASSERT_EQ(c.size(), 2u);
  const LegCandidate& hidden = (c[0].centre - far).norm() < (c[1].centre - far).norm() ? c[0] : c[1];
  EXPECT_FALSE(hidden.from_width);  // one end cut by the nearer leg
  EXPECT_LT((hidden.centre - far).norm(), 0.015);
}

TEST_F(DetectorTest, WallsAndBoardsAreNotLegs) {
  sim_lrf::Scene scene;
  scene.walls.push_back({Eigen::Vector2d(1.2, -1.0), Eigen::Vector2d(1.2, 1.0)});   // long wall
  scene.walls.push_back({Eigen::Vector2d(0.5, -0.4), Eigen::Vector2d(0.62, -0.4)});  // 12 cm board
  scene.walls.push_back({Eigen::Vector2d(0.45, 0.3), Eigen::Vector2d(0.5, 0.3)});    // 5 cm board
  sim_lrf::LegPair none = legs({0.6, 0}, {0, 0}, false);
  none.left_present = false;
  const auto c = detect(none, scene, 0.005);
  for (const auto& x : c) {
    ADD_FAILURE() << "candidate at (" << x.centre.x() << ", " << x.centre.y() << ") r " << x.radius;
  }
}

TEST_F(DetectorTest, TheWallSeenBetweenTheLegsIsNotALeg) {
  // A wall behind the partner and one beside: through the gap between the legs this laser
  // sees 8 cm of the wall behind and the corner, cut at both ends by the legs. Under 1 cm
  // of noise that piece fits a 3.4 cm circle (it did, before segments cut at both ends were
  // refused).
  sim_lrf::Scene scene;
  scene.walls.push_back({Eigen::Vector2d(0.3, -0.20), Eigen::Vector2d(1.5, -0.20)});
  scene.walls.push_back({Eigen::Vector2d(1.0, -0.6), Eigen::Vector2d(1.0, 0.6)});
  const Eigen::Vector2d l(0.62, -0.08), r(0.62, 0.08);
  int found[2] = {0, 0};
  for (unsigned seed = 1; seed <= 40; ++seed) {
    for (const auto& x : detect(legs(l, r), scene, 0.01, 0.5, seed)) {
      const double dl = (x.centre - l).norm(), dr = (x.centre - r).norm();
      if (std::min(dl, dr) > 0.03) {
        ADD_FAILURE() << "seed " << seed << ": candidate at (" << x.centre.x() << ", " << x.centre.y()
                      << ") r " << x.radius << "; segments refused (centre: Rejection) " << rejected_;
      }
      ++found[dl < dr ? 0 : 1];
    }
  }
  EXPECT_GE(found[0], 38);  // the legs themselves are still found
  EXPECT_GE(found[1], 38);
}

TEST_F(DetectorTest, ASegmentCutAtBothEndsIsRefused) {
  ScanPoint pts[12];
  for (int i = 0; i < 12; ++i) {
    const double a = -0.3 + 0.6 * i / 11.0;
    pts[i].p = {0.6 + 0.05 * std::cos(a + 3.14159265), 0.05 * std::sin(a)};  // a leg-like arc
    pts[i].range = pts[i].p.norm();
    pts[i].index = static_cast<std::uint16_t>(i);
  }
  LegCandidate c[2];
  Rejection why = Rejection::kNone;
  Segment both_cut{0, 12, 0, false, false};
  EXPECT_EQ(detector_.detect(pts, both_cut, 0.004, c, 2, &why), 0u);
  EXPECT_EQ(why, Rejection::kBetweenOccluders);
}

TEST_F(DetectorTest, MixedPixelsAndNoiseKeepTheCentreWithinMillimetres) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const auto c = detect(legs({0.6, -0.05}, {0, 0}, false), {}, 0.01, 0.5, seed);
    for (const auto& x : c) {
      if ((x.centre - Eigen::Vector2d(0.6, -0.05)).norm() < 0.05) {
        sum += x.centre - Eigen::Vector2d(0.6, -0.05);
        ++n;
      }
    }
  }
  ASSERT_GE(n, 55);
  EXPECT_LT((sum / n).norm(), 0.004);  // bias
}

TEST_F(DetectorTest, TooFewOrTooNarrowPointsAreNoise) {
  ScanPoint pts[3];
  for (int i = 0; i < 3; ++i) {
    pts[i].p = {0.6, 0.001 * i};
    pts[i].range = 0.4;
    pts[i].index = static_cast<std::uint16_t>(i);
  }
  Segment s{0, 3, 0, true, true};
  LegCandidate c[2];
  Rejection why = Rejection::kNone;
  EXPECT_EQ(detector_.detect(pts, s, 0.004, c, 2, &why), 0u);
  EXPECT_EQ(why, Rejection::kTooFewPoints);
}

}  // namespace
}  // namespace dtr::leg_tracker
