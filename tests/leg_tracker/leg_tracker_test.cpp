// The tracker core on synthetic scans (ray-cast by dtr::sim_lrf from the URDF mount poses):
// acquisition, crossing legs, a leg hidden for several scans, a wall beside the partner, a
// partner stepping out of range, sensor noise, lost sensors; determinism and no allocation.
#include "dtr/leg_tracker/leg_tracker.hpp"
#include "dtr/leg_tracker/node_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>

#include "dtr/testing/malloc_counter.hpp"
#include "synthetic_rig.hpp"

namespace dtr::leg_tracker {
namespace {

using testing::legs_at;
using testing::noiseless;
using testing::SyntheticRig;
using testing::ust_noise;

LegTrackerConfig config() {
  const ConfigNode root = ConfigNode::load_file(std::string(DTR_CONFIG_DIR) + "/leg_tracker.yaml");
  return parse_node_config(root).tracker;
}

const Eigen::Vector2d kLeft(0.60, -0.08), kRight(0.60, 0.08);

LegTrackerConfig with_lag(double lag_s) {
  LegTrackerConfig c = config();
  c.smoother.lag_s = lag_s;
  return c;
}

TEST(LegTracker, AcquiresAStandingPartnerLeftLegOnTheRobotsRight) {
  SyntheticRig rig(noiseless());
  LegTracker tracker(config(), rig.mounts());
  const LegTrackerOutput* o = nullptr;
  for (std::size_t k = 0; k < 20; ++k) o = &rig.step(tracker, k, [](double) { return legs_at(kLeft, kRight); });
  EXPECT_EQ(o->status, TrackerStatus::kTracking) << o->reason;
  EXPECT_STREQ(o->reason, "");
  EXPECT_LT((o->left.position - kLeft).norm(), 0.003);
  EXPECT_LT((o->right.position - kRight).norm(), 0.003);
  EXPECT_LT(o->left.velocity.norm(), 0.02);
  EXPECT_GT(o->left.confidence, 0.9);
  EXPECT_GT(o->confidence, 0.9);
  EXPECT_LT((o->partner_position - Eigen::Vector2d(0.6, 0.0)).norm(), 0.003);
  EXPECT_TRUE(o->left.visible());
  EXPECT_EQ(o->track_losses, 0u);
  EXPECT_EQ(o->acquisitions, 2u);
  EXPECT_GT(o->left.covariance(0, 0), 0.0);
  EXPECT_LT(o->left.covariance(0, 0), 1e-4);
}

TEST(LegTracker, SearchesWithAReasonUntilAPartnerComes) {
  SyntheticRig rig(noiseless());
  LegTracker tracker(config(), rig.mounts());
  sim_lrf::LegPair none = legs_at(kLeft, kRight);
  none.left_present = none.right_present = false;
  const LegTrackerOutput* o = nullptr;
  for (std::size_t k = 0; k < 5; ++k) o = &rig.step(tracker, k, [&](double) { return none; });
  EXPECT_EQ(o->status, TrackerStatus::kSearching);
  EXPECT_EQ(o->confidence, 0.0);
  EXPECT_NE(std::string(o->reason).find("searching"), std::string::npos) << o->reason;
  for (std::size_t k = 5; k < 15; ++k) o = &rig.step(tracker, k, [](double) { return legs_at(kLeft, kRight); });
  EXPECT_EQ(o->status, TrackerStatus::kTracking);
}

TEST(LegTracker, TheLeftLegSideIsConfigurable) {
  LegTrackerConfig c = config();
  c.tracking.left_negative_y = false;
  SyntheticRig rig(noiseless());
  LegTracker tracker(c, rig.mounts());
  const LegTrackerOutput* o = nullptr;
  for (std::size_t k = 0; k < 5; ++k) o = &rig.step(tracker, k, [](double) { return legs_at(kLeft, kRight); });
  EXPECT_LT((o->left.position - kRight).norm(), 0.005);
}

// One laser (the left one): the moving left leg passes right behind the standing right leg
// (hidden for several scans) and ends on the far side of it: the legs have crossed.
struct Crossing {
  Eigen::Vector2d right{0.55, 0.0};
  sim_lrf::LegPair operator()(double t) const {
    const double y = std::clamp(-0.35 + 0.5 * (t - 0.3), -0.35, 0.15);  // 0.5 m/s from t = 0.3 s
    return legs_at({0.80, y}, right);
  }
};

void expect_crossing_tracked(double noise_sigma) {
  SyntheticRig rig(noise_sigma > 0 ? ust_noise(noise_sigma) : noiseless(), {"lrf_left_link"});
  LegTracker tracker(config(), rig.mounts());
  const Crossing truth;
  int hidden_steps = 0, predicted_steps = 0;
  double max_err = 0.0;
  for (std::size_t k = 0; k < 70; ++k) {
    const LegTrackerOutput& o = rig.step(tracker, k, truth);
    const double t = static_cast<double>(o.stamp_ns) * 1e-9;
    const sim_lrf::LegPair g = truth(t);
    if (k < 4) continue;
    ASSERT_TRUE(o.left.active() && o.right.active()) << "step " << k << ": " << o.reason;
    const double el = (o.left.position - g.left).norm(), er = (o.right.position - g.right).norm();
    // Identity: each track nearer its own leg than the other one.
    ASSERT_LT(el, (o.left.position - g.right).norm()) << "left track on the right leg at step " << k;
    ASSERT_LT(er, (o.right.position - g.left).norm()) << "right track on the left leg at step " << k;
    max_err = std::max(max_err, std::max(el, er));
    if (rig.left_rays() < 3) ++hidden_steps;
    if (!o.left.visible()) ++predicted_steps;
  }
  EXPECT_GE(hidden_steps, 4) << "the scenario must hide the left leg for several scans";
  EXPECT_GE(predicted_steps, 3);
  EXPECT_LT(max_err, 0.10);
  const LegTrackerOutput& o = tracker.output();
  EXPECT_GT(o.left.position.y(), o.right.position.y()) << "crossed: left now beside the right leg";
  EXPECT_LT((o.left.position - Eigen::Vector2d(0.80, 0.15)).norm(), 0.02);
  EXPECT_EQ(o.track_losses, 0u);
}

TEST(LegTracker, CrossingLegsKeepTheirIdentities) { expect_crossing_tracked(0.0); }
TEST(LegTracker, CrossingLegsKeepTheirIdentitiesWithNoise) { expect_crossing_tracked(0.005); }

// A board between the (one, left) laser and the left leg that leaves the right leg in view.
// Seen from this laser the left leg (0.44 m away) spans +-6.6 deg around its bearing and the
// right leg (0.37 m) starts 13 deg beside it, so the board covers the bearing -9 .. +9.5 deg,
// slanted from 0.12 m to 0.33 m from the laser: 22 cm long (wider than a leg, straight), and
// all of it inside the dance area. (A board square to the ray, 20 cm long at 0.14 m, would
// span +-35 deg and hide both legs.)
sim_lrf::Scene board_hiding_the_left_leg(const SyntheticRig& rig) {
  const Eigen::Vector2d sensor(rig.mounts()[0].x, rig.mounts()[0].y);
  const Eigen::Vector2d v = kLeft - sensor;
  const double bearing = std::atan2(v.y(), v.x()), deg = 3.14159265358979 / 180.0;
  const double toward_right = (kRight - sensor).y() * v.x() - (kRight - sensor).x() * v.y() > 0 ? 1.0 : -1.0;
  const auto ray = [&](double a, double r) {
    return Eigen::Vector2d(sensor + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  };
  sim_lrf::Scene board;
  board.walls.push_back({ray(bearing - toward_right * 9.0 * deg, 0.12),
                         ray(bearing + toward_right * 9.5 * deg, 0.33)});
  return board;
}

TEST(LegTracker, AHiddenLegIsPredictedWithGrowingCovarianceThenRecovered) {
  SyntheticRig rig(noiseless(), {"lrf_left_link"});
  // The states at the scans' time (lag 0); with a lag they are the same, that many steps
  // later (LegTracker.TheSmootherPublishesTheStepLagBeforeWithItsStampAndStates).
  LegTracker tracker(with_lag(0.0), rig.mounts());
  // A board (too wide and straight for a leg) between the laser and the left leg for 10 scans.
  const sim_lrf::Scene board = board_hiding_the_left_leg(rig);
  const auto legs = [](double) { return legs_at(kLeft, kRight); };
  for (std::size_t k = 0; k < 20; ++k) rig.step(tracker, k, legs);
  double last_trace = tracker.output().left.covariance.trace();
  double last_conf = tracker.output().left.confidence;
  int hidden = 0;
  for (std::size_t k = 20; k < 30; ++k) {
    const LegTrackerOutput& o = rig.step(tracker, k, legs, board);
    ASSERT_EQ(rig.left_rays(), 0);
    EXPECT_EQ(o.left.state, LegState::kOccluded) << "step " << k;
    EXPECT_EQ(o.status, TrackerStatus::kPredicting);
    EXPECT_GT(o.left.covariance.trace(), last_trace);
    EXPECT_LT(o.left.confidence, last_conf);
    EXPECT_NE(std::string(o.reason).find("left leg hidden"), std::string::npos) << o.reason;
    last_trace = o.left.covariance.trace();
    last_conf = o.left.confidence;
    EXPECT_LT((o.left.position - kLeft).norm(), 0.01);
    EXPECT_TRUE(o.right.visible());
    ++hidden;
  }
  EXPECT_EQ(hidden, 10);
  EXPECT_GT(last_conf, 0.5);   // hidden 0.25 s: still trusted
  EXPECT_LT(tracker.output().confidence, 0.98);
  const LegTrackerOutput* o = nullptr;
  for (std::size_t k = 30; k < 36; ++k) o = &rig.step(tracker, k, legs);
  EXPECT_EQ(o->status, TrackerStatus::kTracking);
  EXPECT_LT((o->left.position - kLeft).norm(), 0.003);
  EXPECT_EQ(o->track_losses, 0u);
}

TEST(LegTracker, ALegHiddenTooLongIsDroppedWithAReason) {
  SyntheticRig rig(noiseless(), {"lrf_left_link"});
  LegTracker tracker(config(), rig.mounts());
  const sim_lrf::Scene board = board_hiding_the_left_leg(rig);
  const auto legs = [](double) { return legs_at(kLeft, kRight); };
  for (std::size_t k = 0; k < 10; ++k) rig.step(tracker, k, legs);
  for (std::size_t k = 10; k < 60; ++k) rig.step(tracker, k, legs, board);  // 1.25 s
  const LegTrackerOutput& o = tracker.output();
  EXPECT_EQ(o.left.state, LegState::kLost);
  EXPECT_EQ(o.status, TrackerStatus::kDegraded);
  EXPECT_EQ(o.confidence, 0.0);
  EXPECT_EQ(o.track_losses, 1u);
  EXPECT_NE(std::string(o.reason).find("left leg lost: hidden for"), std::string::npos) << o.reason;
}

TEST(LegTracker, AWallBesideThePartnerIsNotALeg) {
  SyntheticRig rig(ust_noise(0.01));
  LegTracker tracker(config(), rig.mounts());
  sim_lrf::Scene wall;
  wall.walls.push_back({Eigen::Vector2d(0.3, -0.20), Eigen::Vector2d(1.5, -0.20)});  // 7 cm from the left leg
  wall.walls.push_back({Eigen::Vector2d(1.0, -0.6), Eigen::Vector2d(1.0, 0.6)});     // and one behind
  const auto legs = [](double t) {
    const double s = 0.08 * std::sin(2 * 3.14159265 * t / 1.5);
    return legs_at({0.62 + s, -0.08}, {0.62 - s, 0.08});
  };
  double sq = 0.0;
  int n = 0, false_candidates = 0;
  for (std::size_t k = 0; k < 120; ++k) {
    const LegTrackerOutput& o = rig.step(tracker, k, legs, wall);
    for (std::size_t c = 0; c < tracker.candidate_count(); ++c) {
      const LegCandidate& cand = tracker.candidate(c);
      const Eigen::Vector2d p = cand.centre;
      const sim_lrf::LegPair g = legs(static_cast<double>(o.stamp_ns) * 1e-9);
      if (std::min((p - g.left).norm(), (p - g.right).norm()) < 0.05) continue;
      ++false_candidates;
      std::cout << "step " << k << ": a candidate that is no leg at (" << p.x() << ", " << p.y()
          << "): sensor " << int(cand.sensor) << ", r " << cand.radius << ", rms " << cand.rms
          << ", chord " << cand.width << ", " << cand.points << " points, from "
          << (cand.from_width ? "the width" : "a fit") << (cand.from_split ? ", split" : "") << "\n";
    }
    if (k < 10) continue;
    ASSERT_EQ(o.status, TrackerStatus::kTracking) << k << ": " << o.reason;
    const sim_lrf::LegPair g = legs(static_cast<double>(o.stamp_ns) * 1e-9);
    sq += (o.left.position - g.left).squaredNorm() + (o.right.position - g.right).squaredNorm();
    n += 2;
  }
  EXPECT_LT(std::sqrt(sq / n), 0.01);
  // 240 scans under 1 cm of noise with walls 7 cm beside and 38 cm behind the legs. Before
  // the detector refused segments cut at both ends (the wall seen between the legs), pieces
  // that fit a circle no better than a line (F test) and fits that run off their points,
  // 111 wall pieces came out as candidates here. What is left: slivers of 4 points (1-2 cm)
  // where no shape test can tell a wall from the edge of a hidden leg under 1 cm of noise
  // (1 seen). None may be taken by a track (the RMSE above and kTracking throughout).
  EXPECT_LE(false_candidates, 2);
}

TEST(LegTracker, APartnerSteppingOutOfRangeDropsTheTracksWithAReason) {
  SyntheticRig rig(noiseless());
  LegTracker tracker(config(), rig.mounts());
  const auto legs = [](double t) {
    const double x = 0.6 + std::max(0.0, t - 0.5) * 1.0;  // walks away at 1 m/s after 0.5 s
    return legs_at({x, -0.08}, {x, 0.08});
  };
  bool dropped_with_reason = false;
  for (std::size_t k = 0; k < 100; ++k) {
    const LegTrackerOutput& o = rig.step(tracker, k, legs);
    if (o.track_losses == 2 && std::string(o.reason).find("leg lost") != std::string::npos) {
      dropped_with_reason = true;
    }
  }
  const LegTrackerOutput& o = tracker.output();
  EXPECT_TRUE(dropped_with_reason);
  EXPECT_EQ(o.status, TrackerStatus::kSearching);
  EXPECT_EQ(o.confidence, 0.0);
  EXPECT_EQ(o.left.confidence, 0.0);
  EXPECT_EQ(o.track_losses, 2u);
  EXPECT_NE(std::string(o.reason).find("left the dance area"), std::string::npos) << o.reason;
}

TEST(LegTracker, NoisySensorsStillTrackToWithinACentimetre) {
  SyntheticRig rig(ust_noise(0.01), {"lrf_left_link", "lrf_right_link"}, 7);
  LegTracker tracker(config(), rig.mounts());
  const auto legs = [](double t) {
    const double s = 0.10 * std::sin(2 * 3.14159265 * t / 2.0);
    return legs_at({0.62 + s, -0.08}, {0.62 - s, 0.08});
  };
  double sq = 0.0, vsq = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < 200; ++k) {
    const LegTrackerOutput& o = rig.step(tracker, k, legs);
    if (k < 20) continue;
    const double t = static_cast<double>(o.stamp_ns) * 1e-9;
    const sim_lrf::LegPair g = legs(t);
    const double v = 0.10 * 2 * 3.14159265 / 2.0 * std::cos(2 * 3.14159265 * t / 2.0);
    ASSERT_TRUE(o.left.active() && o.right.active());
    sq += (o.left.position - g.left).squaredNorm() + (o.right.position - g.right).squaredNorm();
    vsq += (o.left.velocity - Eigen::Vector2d(v, 0)).squaredNorm() +
           (o.right.velocity - Eigen::Vector2d(-v, 0)).squaredNorm();
    n += 2;
  }
  EXPECT_LT(std::sqrt(sq / n), 0.01);
  EXPECT_LT(std::sqrt(vsq / n), 0.15);
  EXPECT_EQ(tracker.output().track_losses, 0u);
}

TEST(LegTracker, WithoutScansTheLegsAreLostWithAReason) {
  SyntheticRig rig(noiseless());
  LegTracker tracker(config(), rig.mounts());
  for (std::size_t k = 0; k < 10; ++k) rig.step(tracker, k, [](double) { return legs_at(kLeft, kRight); });
  std::int64_t t = tracker.output().stamp_ns;
  const LegTrackerOutput* o = nullptr;
  for (int i = 0; i < 20; ++i) {
    t += 25000000;
    o = &tracker.step(t, nullptr, 0);
  }
  EXPECT_EQ(o->status, TrackerStatus::kSearching);
  EXPECT_EQ(o->confidence, 0.0);
  EXPECT_NE(std::string(o->reason).find("no laser scans"), std::string::npos) << o->reason;
}

TEST(LegTracker, StaleScansAreIgnored) {
  SyntheticRig rig(noiseless());
  LegTracker tracker(config(), rig.mounts());
  rig.step(tracker, 0, [](double) { return legs_at(kLeft, kRight); });
  const std::vector<ScanInput> old = rig.inputs();
  const LegTrackerOutput& o = tracker.step(old[0].stamp_ns + 1000000000, old.data(), old.size());
  EXPECT_EQ(o.scans_used, 0u);
  EXPECT_EQ(o.scans_stale, 2u);
}

TEST(LegTracker, IsDeterministic) {
  SyntheticRig a(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 3);
  SyntheticRig b(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 3);
  LegTracker ta(config(), a.mounts()), tb(config(), b.mounts());
  const auto legs = [](double t) { return legs_at({0.6 + 0.1 * std::sin(t), -0.08}, kRight); };
  for (std::size_t k = 0; k < 60; ++k) {
    const LegTrackerOutput& oa = a.step(ta, k, legs);
    const LegTrackerOutput& ob = b.step(tb, k, legs);
    ASSERT_EQ(oa.stamp_ns, ob.stamp_ns);
    ASSERT_EQ(oa.left.position, ob.left.position);
    ASSERT_EQ(oa.right.velocity, ob.right.velocity);
    ASSERT_EQ(oa.confidence, ob.confidence);
    ASSERT_STREQ(oa.reason, ob.reason);
  }
}

void expect_step_allocates_nothing(const LegTrackerConfig& cfg) {
  SyntheticRig rig(ust_noise());
  LegTracker tracker(cfg, rig.mounts());
  const auto legs = [](double t) { return legs_at({0.6 + 0.1 * std::sin(3 * t), -0.08}, kRight); };
  for (std::size_t k = 0; k < 20; ++k) rig.step(tracker, k, legs);
  // Scans made beforehand; only step() is counted.
  std::vector<std::vector<ScanInput>> scans;
  std::vector<std::vector<std::vector<float>>> keep;
  for (std::size_t k = 20; k < 60; ++k) {
    LegTracker scratch(config(), rig.mounts());
    rig.step(scratch, k, legs);
    std::vector<std::vector<float>> r;
    std::vector<ScanInput> in = rig.inputs();
    for (ScanInput& s : in) {
      r.emplace_back(s.ranges, s.ranges + s.count);
    }
    keep.push_back(std::move(r));
    for (std::size_t i = 0; i < in.size(); ++i) in[i].ranges = keep.back()[i].data();
    scans.push_back(in);
  }
  dtr::testing::MallocCounter counter;
  std::size_t n = 0;
  for (const auto& in : scans) {
    std::int64_t t = 0;
    for (const ScanInput& s : in) t = std::max(t, scan_mid_time_ns(s));
    // With odometry (the world-frame filters) for half the steps, without for the rest.
    BaseTwist odom;
    odom.stamp_ns = t;
    odom.vx = 0.05;
    odom.wz = 0.1;
    tracker.step(t, in.data(), in.size(), ++n < scans.size() / 2 ? &odom : nullptr);
  }
  tracker.step(tracker.output().stamp_ns + 500000000, nullptr, 0);  // losses and reasons too
  tracker.step(tracker.output().stamp_ns + 500000000, nullptr, 0);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(tracker.output().status, TrackerStatus::kSearching);
}

TEST(LegTracker, StepAllocatesNothing) {
  expect_step_allocates_nothing(with_lag(0.0));
  expect_step_allocates_nothing(with_lag(0.1));  // the smoother's chains and steps pre-sized
}

// Odometry. The robot moves (sways sideways and turns) in front of a partner standing still:
// in the base frame both feet move, in the world they do not.
struct MovingBase {
  static sim_lrf::Pose2D pose(double t) {
    return {0.02 * std::sin(2.0 * kPiT * t / 2.0), 0.10 * std::sin(2.0 * kPiT * t / 2.0),
            0.15 * std::sin(2.0 * kPiT * t / 3.0)};
  }
  // The twist in the base frame (what the node computes from the wheels).
  static BaseTwist twist(double t) {
    const sim_lrf::Pose2D p = pose(t);
    const Eigen::Vector2d vw(0.02 * kPiT * std::cos(kPiT * t), 0.10 * kPiT * std::cos(kPiT * t));
    const Eigen::Vector2d vb = p.inverse().rotate(vw);
    BaseTwist b;
    b.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    b.vx = vb.x();
    b.vy = vb.y();
    b.wz = 0.15 * (2.0 * kPiT / 3.0) * std::cos(2.0 * kPiT * t / 3.0);
    return b;
  }
  // A foot still at `w` (world) seen from the base: r_b = R^T (w - b), v_b = -R^T v_base -
  // omega x r_b.
  static void truth(double t, const Eigen::Vector2d& w, Eigen::Vector2d& r, Eigen::Vector2d& v) {
    const sim_lrf::Pose2D inv = pose(t).inverse();
    const BaseTwist b = twist(t);
    r = inv.apply(w);
    v = Eigen::Vector2d(-b.vx + b.wz * r.y(), -b.vy - b.wz * r.x());
  }
  static constexpr double kPiT = 3.14159265358979323846;
};

void expect_still_feet_still(double lag_s) {
  SyntheticRig rig(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 5);
  SyntheticRig rig_fb(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 5);
  rig.set_base(&MovingBase::pose);
  rig_fb.set_base(&MovingBase::pose);
  // The odometry 10 ms old, as the newest joint state at a step.
  rig.set_odometry([](std::int64_t t_ns) { return MovingBase::twist(t_ns * 1e-9 - 0.01); });
  LegTracker tracker(with_lag(lag_s), rig.mounts()), fallback(with_lag(lag_s), rig.mounts());
  const auto legs = [](double) { return legs_at(kLeft, kRight); };
  double e2 = 0.0, e2_fb = 0.0, world2 = 0.0, pos2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < 240; ++k) {  // 6 s
    const LegTrackerOutput& o = rig.step(tracker, k, legs);
    const LegTrackerOutput& fo = rig_fb.step(fallback, k, legs);
    ASSERT_EQ(o.odometry, OdometryStatus::kUsed);
    ASSERT_EQ(fo.odometry, OdometryStatus::kMissing);
    ASSERT_EQ(o.status, TrackerStatus::kTracking) << o.reason;
    if (k < 40) continue;
    const double t = o.stamp_ns * 1e-9;
    const BaseTwist b = MovingBase::twist(t);
    const LegEstimate* est[2] = {&o.left, &o.right};
    const LegEstimate* fb[2] = {&fo.left, &fo.right};
    const Eigen::Vector2d feet[2] = {kLeft, kRight};
    for (int s = 0; s < 2; ++s) {
      Eigen::Vector2d r, v;
      MovingBase::truth(t, feet[s], r, v);
      e2 += (est[s]->velocity - v).squaredNorm();
      e2_fb += (fb[s]->velocity - v).squaredNorm();
      pos2 += (est[s]->position - r).squaredNorm();
      // The published velocity back in the world: R (v_b + v_base + omega x r_b) ~ 0.
      const Eigen::Vector2d rb = est[s]->position;
      const Eigen::Vector2d vw = MovingBase::pose(t).rotate(
          est[s]->velocity + Eigen::Vector2d(b.vx - b.wz * rb.y(), b.vy + b.wz * rb.x()));
      world2 += vw.squaredNorm();
      ++n;
    }
  }
  const double rmse = std::sqrt(e2 / n), rmse_fb = std::sqrt(e2_fb / n);
  const double world = std::sqrt(world2 / n), pos = std::sqrt(pos2 / n);
  std::cout << "still feet from a moving base, lag " << lag_s << " s: velocity RMSE " << rmse * 100
            << " cm/s with odometry, " << rmse_fb * 100 << " cm/s without; world speed RMS "
            << world * 100 << " cm/s; position RMSE " << pos * 100 << " cm\n";
  EXPECT_LT(world, 0.015);   // still in the world: ~0 (the odometry's 10 ms lag and the noise)
  EXPECT_LT(rmse, 0.015);    // the base-frame velocity (rotation terms included) right
  // Filtered: the base-frame fallback 6.6 cm/s; smoothed (frame both): the base chain alone
  // 2.2 cm/s, with the odometry frame's 1.2.
  EXPECT_LT(rmse, (lag_s > 0.0 ? 0.75 : 0.5) * rmse_fb);
  EXPECT_LT(pos, 0.005);
}

TEST(LegTracker, AStillFootSeenFromAMovingBaseHasNoWorldVelocity) {
  expect_still_feet_still(0.0);
  expect_still_feet_still(config().smoother.lag_s);
}

TEST(LegTracker, WithoutValidOdometryTheBaseFrameFiltersPublish) {
  // No twist, a stale one, a non-finite one and odometry disabled all give exactly the
  // output of a tracker never given odometry; valid odometry that stops and comes back is
  // used again.
  SyntheticRig plain(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  SyntheticRig stale(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  SyntheticRig nan(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  SyntheticRig off(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  SyntheticRig gap(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  for (SyntheticRig* r : {&plain, &stale, &nan, &off, &gap}) r->set_base(&MovingBase::pose);
  stale.set_odometry([](std::int64_t t_ns) { return MovingBase::twist(t_ns * 1e-9 - 0.2); });
  nan.set_odometry([](std::int64_t t_ns) {
    BaseTwist b = MovingBase::twist(t_ns * 1e-9);
    b.vy = std::numeric_limits<double>::quiet_NaN();
    return b;
  });
  off.set_odometry([](std::int64_t t_ns) { return MovingBase::twist(t_ns * 1e-9); });
  // Valid, then 0.5 s stale (a joint-state outage), then valid again.
  gap.set_odometry([](std::int64_t t_ns) {
    const double t = t_ns * 1e-9;
    return MovingBase::twist(t > 2.0 && t < 2.5 ? 1.0 : t);
  });
  LegTrackerConfig disabled = config();
  disabled.odometry.enabled = false;
  LegTracker tp(config(), plain.mounts()), ts(config(), plain.mounts()), tn(config(), plain.mounts()),
      to(disabled, plain.mounts()), tg(config(), plain.mounts());
  const auto legs = [](double) { return legs_at(kLeft, kRight); };
  bool gap_seen = false;
  double e2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < 160; ++k) {
    const LegTrackerOutput& op = plain.step(tp, k, legs);
    const LegTrackerOutput& os = stale.step(ts, k, legs);
    const LegTrackerOutput& on = nan.step(tn, k, legs);
    const LegTrackerOutput& oo = off.step(to, k, legs);
    const LegTrackerOutput& og = gap.step(tg, k, legs);
    EXPECT_EQ(op.odometry, OdometryStatus::kMissing);
    EXPECT_EQ(os.odometry, OdometryStatus::kStale);
    EXPECT_EQ(on.odometry, OdometryStatus::kInvalid);
    EXPECT_EQ(oo.odometry, OdometryStatus::kDisabled);
    for (const LegTrackerOutput* o : {&os, &on, &oo}) {
      ASSERT_EQ(o->left.position, op.left.position) << k;
      ASSERT_EQ(o->left.velocity, op.left.velocity) << k;
      ASSERT_EQ(o->right.velocity, op.right.velocity) << k;
    }
    const double t = og.stamp_ns * 1e-9;
    if (t > 2.0 && t < 2.5) {
      EXPECT_EQ(og.odometry, OdometryStatus::kStale);
      gap_seen = true;
    }
    if (t > 3.0) {  // back (after the world filters' restart and warm-up)
      ASSERT_EQ(og.odometry, OdometryStatus::kUsed);
      Eigen::Vector2d r, v;
      MovingBase::truth(t, kLeft, r, v);
      e2 += (og.left.velocity - v).squaredNorm();
      ++n;
    }
  }
  EXPECT_TRUE(gap_seen);
  EXPECT_LT(std::sqrt(e2 / n), 0.015);
  EXPECT_STREQ(odometry_status_name(OdometryStatus::kStale), "stale");
}

// Fixed-lag smoother (smoother.lag_s).

void expect_same_output(const LegTrackerOutput& a, const LegTrackerOutput& b, std::size_t k) {
  ASSERT_EQ(a.stamp_ns, b.stamp_ns) << "step " << k;
  const LegEstimate* ea[2] = {&a.left, &a.right};
  const LegEstimate* eb[2] = {&b.left, &b.right};
  for (int s = 0; s < 2; ++s) {
    ASSERT_EQ(ea[s]->position, eb[s]->position) << "step " << k;
    ASSERT_EQ(ea[s]->velocity, eb[s]->velocity) << "step " << k;
    ASSERT_EQ(ea[s]->covariance, eb[s]->covariance) << "step " << k;
    ASSERT_EQ(ea[s]->confidence, eb[s]->confidence) << "step " << k;
    ASSERT_EQ(ea[s]->unseen_s, eb[s]->unseen_s) << "step " << k;
    ASSERT_EQ(ea[s]->state, eb[s]->state) << "step " << k;
  }
  ASSERT_EQ(a.partner_position, b.partner_position) << "step " << k;
  ASSERT_EQ(a.partner_velocity, b.partner_velocity) << "step " << k;
  ASSERT_EQ(a.confidence, b.confidence) << "step " << k;
  ASSERT_EQ(a.status, b.status) << "step " << k;
  ASSERT_EQ(a.odometry, b.odometry) << "step " << k;
  ASSERT_STREQ(a.reason, b.reason) << "step " << k;
  ASSERT_EQ(a.track_losses, b.track_losses) << "step " << k;
  ASSERT_EQ(a.acquisitions, b.acquisitions) << "step " << k;
}

// Legs swinging at 1 Hz (0.63 m/s, 4 m/s^2 peaks) in front of a still robot; the odometry
// (a still base) for the first half, none for the second (the base-frame chains).
sim_lrf::LegPair swinging_legs(double t) {
  const double s = 0.10 * std::sin(2 * 3.14159265 * t);
  return legs_at({0.62 + s, -0.08}, {0.62 - s, 0.08});
}
double swinging_speed(double t) { return 0.10 * 2 * 3.14159265 * std::cos(2 * 3.14159265 * t); }
BaseTwist still_base_until(std::int64_t t_ns, double until_s) {
  BaseTwist b;
  b.stamp_ns = t_ns * 1e-9 < until_s ? t_ns : 0;  // then stale: no odometry
  return b;
}

TEST(LegTracker, WithLagZeroTheOutputIsTheFiltersAndTheSmootherDoesNotChangeThem) {
  SyntheticRig a(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  SyntheticRig b(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 9);
  a.set_odometry([](std::int64_t t) { return still_base_until(t, 2.0); });
  b.set_odometry([](std::int64_t t) { return still_base_until(t, 2.0); });
  LegTracker t0(with_lag(0.0), a.mounts()), t2(with_lag(0.05), b.mounts());
  bool odometry = false, fallback = false;
  for (std::size_t k = 0; k < 160; ++k) {
    const LegTrackerOutput& o0 = a.step(t0, k, swinging_legs);
    b.step(t2, k, swinging_legs);
    // Lag 0: published = the filters' output at the newest scan (as before the smoother).
    expect_same_output(o0, t0.filtered_output(), k);
    // A lagged tracker runs the very same filters.
    expect_same_output(o0, t2.filtered_output(), k);
    odometry = odometry || o0.odometry == OdometryStatus::kUsed;
    fallback = fallback || o0.odometry == OdometryStatus::kStale;
  }
  EXPECT_TRUE(odometry);
  EXPECT_TRUE(fallback);
}

TEST(LegTracker, TheSmootherPublishesTheStepLagBeforeWithItsStampAndStates) {
  SyntheticRig a(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 11);
  SyntheticRig b(ust_noise(), {"lrf_left_link", "lrf_right_link"}, 11);
  a.set_odometry([](std::int64_t t) { return still_base_until(t, 3.0); });
  b.set_odometry([](std::int64_t t) { return still_base_until(t, 3.0); });
  LegTracker t0(with_lag(0.0), a.mounts()), t2(with_lag(0.05), b.mounts());
  std::vector<LegTrackerOutput> filtered;
  double e2[2][2] = {{0, 0}, {0, 0}};  // [odometry, fallback][filtered, smoothed]
  std::size_t n[2] = {0, 0};
  for (std::size_t k = 0; k < 240; ++k) {
    filtered.push_back(a.step(t0, k, swinging_legs));
    const LegTrackerOutput& o = b.step(t2, k, swinging_legs);
    // 2 scans (50 ms) back: that step's stamp, states, confidences, covariances, reason.
    const LegTrackerOutput& f = filtered[k < 2 ? 0 : k - 2];
    ASSERT_EQ(o.stamp_ns, f.stamp_ns) << k;
    ASSERT_EQ(o.left.state, f.left.state) << k;
    ASSERT_EQ(o.right.state, f.right.state) << k;
    ASSERT_EQ(o.left.confidence, f.left.confidence) << k;
    ASSERT_EQ(o.right.covariance, f.right.covariance) << k;
    ASSERT_EQ(o.left.unseen_s, f.left.unseen_s) << k;
    ASSERT_EQ(o.status, f.status) << k;
    ASSERT_EQ(o.odometry, f.odometry) << k;
    ASSERT_STREQ(o.reason, f.reason) << k;
    if (k < 20 || !o.left.active() || !o.right.active()) continue;
    // Against the truth at the published stamp: the smoothed output and the filtered output
    // of that same step.
    const double t = static_cast<double>(o.stamp_ns) * 1e-9;
    const sim_lrf::LegPair g = swinging_legs(t);
    const Eigen::Vector2d vl(swinging_speed(t), 0.0), vr(-swinging_speed(t), 0.0);
    const int m = o.odometry == OdometryStatus::kUsed ? 0 : 1;
    e2[m][0] += (f.left.velocity - vl).squaredNorm() + (f.right.velocity - vr).squaredNorm();
    e2[m][1] += (o.left.velocity - vl).squaredNorm() + (o.right.velocity - vr).squaredNorm();
    EXPECT_LT((o.left.position - g.left).norm(), 0.02) << k;
    EXPECT_LT((o.right.position - g.right).norm(), 0.02) << k;
    n[m] += 2;
  }
  ASSERT_GT(n[0], 50u);
  ASSERT_GT(n[1], 50u);
  const char* names[2] = {"odometry frame (IMM)", "base frame (CA)"};
  for (int m = 0; m < 2; ++m) {
    const double fr = std::sqrt(e2[m][0] / n[m]), sm = std::sqrt(e2[m][1] / n[m]);
    std::cout << "legs swinging at 1 Hz, " << names[m] << ": velocity RMSE filtered " << fr * 100
              << " cm/s, smoothed 50 ms back " << sm * 100 << " cm/s\n";
    EXPECT_LT(sm, 0.8 * fr) << names[m];
  }
}

TEST(LegTracker, RefusesNoSensors) {
  EXPECT_THROW(LegTracker(config(), {}), std::invalid_argument);
}

}  // namespace
}  // namespace dtr::leg_tracker
