// The measurements of dtr-launch faults (components/launch/src/fault_measure.hpp): the rest
// thresholds, the partner's force in the robot's frame, the time to rest, and the samples a
// recording lacks.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fault_measure.hpp"

namespace dtr::launch::measure {
namespace {

TEST(FaultMeasure, AtRestBelowOneCentimetreAndOneDegreePerSecondOnEveryAxis) {
  std::array<double, 7> jv{};
  EXPECT_TRUE(at_rest({0.009, -0.009, 0.9 * kRestAngular}, jv));
  EXPECT_FALSE(at_rest({0.011, 0.0, 0.0}, jv));
  EXPECT_FALSE(at_rest({0.0, -0.011, 0.0}, jv));
  EXPECT_FALSE(at_rest({0.0, 0.0, 1.1 * kRestAngular}, jv));
  jv[0] = 5.0;  // a wheel: the base's twist says it
  EXPECT_TRUE(at_rest({0.0, 0.0, 0.0}, jv));
  jv[3] = 0.011;  // q1 (m/s)
  EXPECT_FALSE(at_rest({0.0, 0.0, 0.0}, jv));
  jv[3] = 0.0;
  jv[6] = -1.1 * kRestAngular;  // q4 (rad/s)
  EXPECT_FALSE(at_rest({0.0, 0.0, 0.0}, jv));
}

TEST(FaultMeasure, ForceInTheRobotsFrame) {
  const auto same = to_base_frame({10.0, -5.0, 2.0}, 0.0);
  EXPECT_DOUBLE_EQ(same[0], 10.0);
  EXPECT_DOUBLE_EQ(same[1], -5.0);
  // Heading +90 deg: a world +y force is forward (+x) for the robot, a world +x force its right (-y).
  const auto turned = to_base_frame({3.0, 7.0, 2.0}, M_PI / 2.0);
  EXPECT_NEAR(turned[0], 7.0, 1e-12);
  EXPECT_NEAR(turned[1], -3.0, 1e-12);
  EXPECT_DOUBLE_EQ(turned[2], 2.0);
}

TEST(FaultMeasure, TimeToRestNeedsTheWholeHoldAndIgnoresACrossing) {
  // 100 Hz from t = 0: moving, one sample below the threshold at 0.10 (a zero crossing), moving
  // again, at rest from 0.30 on until the end at 1.0.
  std::vector<double> t;
  std::vector<bool> rest;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.01 * i);
    rest.push_back(i == 10 || i >= 30);
  }
  EXPECT_NEAR(time_to_rest(t, rest, 0.05, 1.0), 0.25, 1e-12);
  // A series that ends before the hold is over: not at rest.
  std::vector<double> t2(t.begin(), t.begin() + 45);
  std::vector<bool> r2(rest.begin(), rest.begin() + 45);
  EXPECT_TRUE(std::isnan(time_to_rest(t2, r2, 0.05, 1.0)));
  // The window ends before the rest: none.
  EXPECT_TRUE(std::isnan(time_to_rest(t, rest, 0.05, 0.2)));
}

TEST(FaultMeasure, MissingSamplesCountsWhatTheLauncherSawAndTheRecordingsGaps) {
  SeqLog seen;
  RecordedSeqs rec;
  const auto truth = std::make_pair(std::string("dtr/sim/truth"), std::string("sim"));
  const auto stops = std::make_pair(std::string("dtr/safety/stop"), std::string("admittance"));
  for (std::uint64_t s = 1; s <= 10; ++s) seen[truth].emplace_back(static_cast<double>(s), s);
  // Recorded: 1..3, 6..8 (4, 5 missing, seen by the launcher), then the writer restarted (1, 2
  // again: not a gap), and 12 after a gap of 9..11 the launcher did not see (9, 10 seen, 11 not).
  rec[truth] = {1, 2, 3, 6, 7, 8, 1, 2, 12};
  seen[stops] = {{5.0, 1}};  // a stop request the recording never had
  std::string why;
  EXPECT_EQ(missing_samples(seen, rec, 0.0, 100.0, why), 2 + 3 + 1);
  EXPECT_NE(why.find("dtr/sim/truth from sim 5 (seq 4 5 9 10 11)"), std::string::npos) << why;
  EXPECT_NE(why.find("dtr/safety/stop from admittance 1"), std::string::npos) << why;
  // Outside the window the launcher's samples are not expected.
  std::string why2;
  RecordedSeqs all;
  all[truth] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(missing_samples(seen, all, 0.0, 4.0, why2), 0) << why2;
  EXPECT_TRUE(why2.empty());
}


// A killed recorder: the first file has 1..4 (the kill at t = 4.5), the restarted recorder's
// file starts at seq 8 (t = 8). 5..7 were stamped while no recorder ran: not recorded, not
// lost; the gap 4 -> 8 across the two files is the restart. A sample missing inside a file
// (10) is lost, and so is one stamped before the kill that never reached the file (the open
// chunk a crash took: 4 missing from the first file below).
TEST(FaultMeasure, ARestartedRecordersFilesAreOneRecordingAndItsDowntimeIsNotALoss) {
  SeqLog seen;
  const auto truth = std::make_pair(std::string("dtr/sim/truth"), std::string("sim"));
  for (std::uint64_t s = 1; s <= 12; ++s) seen[truth].emplace_back(static_cast<double>(s), s);
  std::vector<RecordedSeqs> files(2);
  files[0][truth] = {1, 2, 3, 4};
  files[1][truth] = {8, 9, 11, 12};
  const DownWindows down = recorder_down(4.5, {1.0, 8.0});
  ASSERT_EQ(down.size(), 1u);
  EXPECT_DOUBLE_EQ(down[0].first, 4.5);
  EXPECT_DOUBLE_EQ(down[0].second, 8.0);
  std::string why;
  MissingSamples m = missing_samples(seen, files, 0.0, 100.0, down, why);
  EXPECT_EQ(m.not_recorded, 3);  // 5, 6, 7
  EXPECT_EQ(m.lost, 1) << why;   // 10
  EXPECT_NE(why.find("(seq 10)"), std::string::npos) << why;
  // Only the first file read (as before the set was read): 8..12 lost too.
  std::string why1;
  m = missing_samples(seen, std::vector<RecordedSeqs>{files[0]}, 0.0, 100.0, down, why1);
  EXPECT_EQ(m.lost, 5) << why1;
  // A recorder that never came back: everything after the kill was not recorded.
  EXPECT_EQ(recorder_down(4.5, {1.0}).at(0).second, INFINITY);
  // The open chunk lost by the kill: stamped before it, so lost.
  files[0][truth] = {1, 2, 3};
  std::string why2;
  m = missing_samples(seen, files, 0.0, 100.0, down, why2);
  EXPECT_EQ(m.lost, 2) << why2;  // 4 and 10
  // No recorder killed: no down window, everything missing is lost.
  EXPECT_TRUE(recorder_down(NAN, {1.0, 8.0}).empty());
  std::string why3;
  m = missing_samples(seen, files, 0.0, 100.0, recorder_down(NAN, {1.0, 8.0}), why3);
  EXPECT_EQ(m.lost, 2 + 3);
  EXPECT_EQ(m.not_recorded, 0);
}

TEST(FaultMeasure, APracticeIsLostOnlyWhenItsEndIsNeitherScoredNorStoredAsALoss) {
  EXPECT_EQ(practices_lost(5, 5, 0), 0);
  EXPECT_EQ(practices_lost(5, 4, 1), 0);  // one end stored as lost (incomplete): not lost
  EXPECT_EQ(practices_lost(5, 4, 0), 1);  // an end neither scored nor stored
  EXPECT_EQ(practices_lost(5, 3, 1), 1);
  EXPECT_EQ(practices_lost(4, 4, 1), 0);  // a loss of an end the launcher did not count
}

TEST(FaultMeasure, VelocityLoopSettlingOfAFirstOrderLagAfterARamp) {
  // d = 40 rad/s^2 on a wheel, T = 20 ms: the loop is d T = 0.8 rad/s behind when the ramp
  // ends and needs T ln(80) below 0.01.
  EXPECT_NEAR(lag_settling_s(0.02, 40.0, 0.01), 0.02 * std::log(80.0), 1e-12);
  EXPECT_DOUBLE_EQ(lag_settling_s(0.02, 0.4, 0.01), 0.0);   // d T below the threshold
  EXPECT_DOUBLE_EQ(lag_settling_s(0.0, 40.0, 0.01), 0.0);
  // The bound holds for the exact response: simulate the lag through a ramp from 0.25 m/s.
  const double T = 0.02, A = 4.5, eps = 0.01, v0 = 0.25, dt = 1e-5;
  double v = v0, t = 0.0, t_below = NAN;
  while (t < 1.0) {
    const double r = std::max(0.0, v0 - A * t);
    v += dt * (r - v) / T;
    t += dt;
    if (std::isnan(t_below) && std::fabs(v) < eps) t_below = t;
  }
  ASSERT_FALSE(std::isnan(t_below));
  EXPECT_LE(t_below, v0 / A + lag_settling_s(T, A, eps));
  EXPECT_GT(t_below, v0 / A + 0.8 * lag_settling_s(T, A, eps));  // and it is not loose
}

TEST(FaultMeasure, SettlingAfterTheQuickStopPerAxisFromTheOnsetSpeeds) {
  const std::array<double, 7> d{40, 40, 40, 3, 8, 8, 6};
  const std::array<double, 7> t{0.02, 0.02, 0.02, 0.03, 0.02, 0.02, 0.02};
  std::array<std::array<double, 3>, 3> w{};  // wheels -> base: wheel 1 drives x alone, r = 0.1
  w[0] = {0.1, 0.0, 0.0};
  std::array<double, 7> v{};
  EXPECT_DOUBLE_EQ(settling_after_quick_stop(v, d, t, 0.02, w), 0.0);  // nothing moves
  // The base at 0.25 m/s (wheel 1 at 2.5 rad/s): the ramp falls 4 m/s^2, 0.08 m/s behind.
  v[0] = 2.5;
  EXPECT_NEAR(settling_after_quick_stop(v, d, t, 0.02, w), 0.02 * std::log(0.08 / kRestLinear), 1e-12);
  // q1 standing still adds nothing (its loop is 30 ms, but it has nothing to settle) ...
  EXPECT_NEAR(settling_after_quick_stop(v, d, t, 0.02, w), 0.02 * std::log(8.0), 1e-12);
  // ... moving at 0.05 m/s it is at most 0.05 m/s behind (below d T = 0.09): 30 ms ln 5.
  v[3] = 0.05;
  EXPECT_NEAR(settling_after_quick_stop(v, d, t, 0.02, w), 0.03 * std::log(5.0), 1e-12);
  // A slow axis (below the threshold) never needs settling.
  v = {};
  v[0] = 0.05;  // 5 mm/s of base
  EXPECT_DOUBLE_EQ(settling_after_quick_stop(v, d, t, 0.02, w), 0.0);
  EXPECT_DOUBLE_EQ(lag_residual(0.02, 40.0, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(lag_residual(0.02, 40.0, -3.0), 0.8);
}

}  // namespace
}  // namespace dtr::launch::measure
