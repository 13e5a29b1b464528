// LegAssociation: which candidate each leg track takes (gates, joint least cost, the
// nearer-to-the-other-leg rule, legs not overlapping) and which candidates start tracks.
#include "dtr/leg_tracker/leg_association.hpp"

#include <gtest/gtest.h>

#include <string>

#include "dtr/leg_tracker/node_config.hpp"

namespace dtr::leg_tracker {
namespace {

LegTrackerConfig config() {
  const ConfigNode root = ConfigNode::load_file(std::string(DTR_CONFIG_DIR) + "/leg_tracker.yaml");
  return parse_node_config(root).tracker;
}

LegCandidate cand(double x, double y, double sigma = 0.003) {
  LegCandidate c;
  c.centre = {x, y};
  c.sigma = sigma;
  c.points = 10;
  return c;
}

struct Legs {
  LegKalman kf[2];
  std::array<LegAssociation::Track, 2> view;
  Legs(Eigen::Vector2d l, Eigen::Vector2d r, double sigma = 0.01) {
    kf[0].reset(l, sigma, 0.1);
    kf[1].reset(r, sigma, 0.1);
    for (int s = 0; s < 2; ++s) view[s] = {&kf[s], true, false};
  }
};

TEST(LegAssociation, EachLegTakesItsOwnCandidateWhateverTheirOrder) {
  const LegAssociation a(config());
  Legs legs({0.6, -0.08}, {0.6, 0.08});
  const LegCandidate c[] = {cand(0.61, 0.081), cand(0.59, -0.079)};
  const std::array<int, 2> m = a.associate(legs.view, c, 0, 2);
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(m[1], 0);
}

TEST(LegAssociation, OutsideTheGateNothingIsTaken) {
  const LegAssociation a(config());
  Legs legs({0.6, -0.08}, {0.6, 0.08}, 0.005);
  const LegCandidate c[] = {cand(1.2, 0.5), cand(0.6, -0.5)};
  const std::array<int, 2> m = a.associate(legs.view, c, 0, 2);
  EXPECT_EQ(m[0], -1);
  EXPECT_EQ(m[1], -1);
}

TEST(LegAssociation, OnlyTheCandidatesOfTheRangeAreConsidered) {
  const LegAssociation a(config());
  Legs legs({0.6, -0.08}, {0.6, 0.08});
  const LegCandidate c[] = {cand(0.6, -0.08), cand(0.6, 0.08), cand(0.9, 0.4)};
  const std::array<int, 2> m = a.associate(legs.view, c, 2, 3);
  EXPECT_EQ(m[0], -1);
  EXPECT_EQ(m[1], -1);
  const std::array<int, 2> both = a.associate(legs.view, c, 0, 3);
  EXPECT_EQ(both[0], 0);
  EXPECT_EQ(both[1], 1);
}

TEST(LegAssociation, ALoneCandidateNearerTheOtherLegIsNotTakenByThisOne) {
  const LegAssociation a(config());
  Legs legs({0.6, -0.08}, {0.6, 0.08}, 0.05);  // wide gates: both could take it
  const LegCandidate c[] = {cand(0.6, 0.06)};
  const std::array<int, 2> m = a.associate(legs.view, c, 0, 1);
  EXPECT_EQ(m[0], -1);
  EXPECT_EQ(m[1], 0);
}

TEST(LegAssociation, ALostTrackTakesNothingAndTheOtherTakesItsCandidate) {
  const LegAssociation a(config());
  Legs legs({0.6, -0.08}, {0.6, 0.08});
  legs.view[1].active = false;
  const LegCandidate c[] = {cand(0.6, 0.08), cand(0.6, -0.08)};
  const std::array<int, 2> m = a.associate(legs.view, c, 0, 2);
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(m[1], -1);
}

TEST(LegAssociation, TwoCandidatesCloserThanALegAreNotBothLegs) {
  const LegTrackerConfig cfg = config();
  const LegAssociation a(cfg);
  // Both tracks near one spot: the two candidates 1 radius apart are one leg in pieces.
  Legs legs({0.6, -0.01}, {0.6, 0.01}, 0.05);
  const double d = cfg.legs.radius;
  const LegCandidate c[] = {cand(0.6, -0.5 * d), cand(0.6, 0.5 * d)};
  const std::array<int, 2> m = a.associate(legs.view, c, 0, 2);
  EXPECT_FALSE(m[0] >= 0 && m[1] >= 0);
}

TEST(LegAssociation, ANewPairNearTheExpectedPartnerLeftOnTheConfiguredSide) {
  LegTrackerConfig cfg = config();
  const LegCandidate c[] = {cand(0.6, 0.09), cand(0.6, -0.09), cand(2.5, 0.0), cand(2.5, 0.2)};
  const bool used[] = {false, false, false, false};
  int l = -1, r = -1;
  ASSERT_TRUE(LegAssociation(cfg).find_pair(c, used, 4, l, r));
  EXPECT_EQ(l, cfg.tracking.left_negative_y ? 1 : 0);
  EXPECT_EQ(r, cfg.tracking.left_negative_y ? 0 : 1);
  cfg.tracking.left_negative_y = !cfg.tracking.left_negative_y;
  ASSERT_TRUE(LegAssociation(cfg).find_pair(c, used, 4, l, r));
  EXPECT_EQ(l, cfg.tracking.left_negative_y ? 1 : 0);
  // A used candidate is not paired; alone the far pair is beyond init_max_distance.
  const bool used2[] = {true, false, false, false};
  EXPECT_FALSE(LegAssociation(cfg).find_pair(c, used2, 4, l, r));
}

TEST(LegAssociation, OneLostLegTakesTheNearestPlausibleCandidate) {
  const LegAssociation a(config());
  const LegCandidate c[] = {cand(0.6, 0.05), cand(0.62, -0.15), cand(0.6, -0.2), cand(0.6, -1.5)};
  const bool used[] = {false, false, false, false};
  // The other leg at (0.6, 0.08), the lost one last at (0.6, -0.2): index 0 is too near the
  // other leg (< init_min_separation), index 3 too far from it (> init_max_separation).
  EXPECT_EQ(a.find_leg(c, used, 4, {0.6, 0.08}, {0.6, -0.2}), 2);
  const bool used2[] = {false, false, true, false};
  EXPECT_EQ(a.find_leg(c, used2, 4, {0.6, 0.08}, {0.6, -0.2}), 1);
  const bool all[] = {true, true, true, true};
  EXPECT_EQ(a.find_leg(c, all, 4, {0.6, 0.08}, {0.6, -0.2}), -1);
}

}  // namespace
}  // namespace dtr::leg_tracker
