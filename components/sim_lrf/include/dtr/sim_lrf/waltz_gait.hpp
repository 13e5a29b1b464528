#pragma once
// A lesson-like walk of the six Waltz figures for the laser emulation and the leg tracker's
// benchmark: where the follower's feet (= legs in the scan plane) and the robot's base are
// at any time, with exact velocities. No motion capture exists (SYSTEM.md section 4), so the
// steps are generated from step geometry with minimum-jerk swings, like the figure database.
//
// World frame: the robot (leader) faces +x; the follower faces it (-x), so the follower's
// left foot is on the robot's right (-y). One figure = one bar of 3 beats, one foot swings
// per beat (over `swing_fraction` of the beat), the other stands:
//   forward / backward (the leader's direction; the couple moves +x / -x):
//     1: a foot steps L along the motion, passing the standing foot side by side;
//     2: the other foot steps L further;  3: the first foot closes (feet together).
//   close changes CCLF, CCLB, CCRF, CCRB (forward / backward with a side step to the
//   leader's left (+y) or right (-y)):
//     1: the foot on the travel side steps L along the motion and S/2 sideways;
//     2: the other foot passes it and lands right behind it, further along the motion (for
//        the forward figures further from the robot: hidden behind the first foot for one
//        laser; for the backward figures nearer, hiding it): the feet cross in the lasers'
//        view (their order across a scan swaps);
//     3: the first foot steps around it and closes beside it on the travel side.
// Every swing is a smooth curve kept `2 r + 5 mm` clear of the standing foot.
// The base follows the follower's centre (mid-point of the feet) `partner_offset` behind
// it, `base_lag_s` late (as an admittance-controlled leader would), so the legs move in the
// base frame too.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "dtr/sim_lrf/pose2d.hpp"

namespace dtr::sim_lrf {

enum class WaltzFigure { kForward, kBackward, kCCLF, kCCLB, kCCRF, kCCRB };
const char* waltz_figure_name(WaltzFigure f) noexcept;

struct WaltzGaitParams {
  double beat_s = 60.0 / 90.0;    // slow Waltz, 30 bars/min
  double swing_fraction = 0.8;    // part of a beat the swing foot moves
  double step_length = 0.25;      // L, m along the motion
  double side_step = 0.10;        // S, m sideways per close change
  double cross_depth = 0.20;      // how far beyond the first foot (along the motion) the passing foot lands
  double cross_overlap = -0.05;   // and sideways (towards the travel side; negative: short of it)
  double foot_spacing = 0.16;     // centre to centre when walking (m)
  double closed_spacing = 0.105;  // centre to centre when closed (2 r + 5 mm)
  double partner_offset = 0.60;   // follower's centre ahead of the base centre (m)
  double base_lag_s = 0.15;
  double leg_radius = 0.05;       // for the crossing clearance
  // The base's yaw: A sin(2 pi t / period) (0: the base never turns, as before). For
  // exercising the rotation terms of the base-frame velocities (omega x r).
  double base_yaw_amplitude = 0.0;  // rad
  double base_yaw_period_s = 4.0;
};

struct GaitSample {
  Eigen::Vector2d left{0, 0}, right{0, 0};          // world, m
  Eigen::Vector2d left_vel{0, 0}, right_vel{0, 0};  // world, m/s
  Pose2D base;                                      // base in world (yaw 0 unless base_yaw_amplitude)
  Eigen::Vector2d base_vel{0, 0};                   // world, m/s
  double base_yaw_rate = 0.0;                       // rad/s
  bool left_swing = false, right_swing = false;
  std::size_t figure_index = 0;
  WaltzFigure figure = WaltzFigure::kForward;
};

class WaltzGait {
 public:
  WaltzGait(WaltzGaitParams params, std::vector<WaltzFigure> lesson);
  double duration_s() const noexcept;
  // The state at time t (s from the lesson start; clamped to [0, duration]).
  GaitSample at(double t) const noexcept;
  const std::vector<WaltzFigure>& lesson() const noexcept { return lesson_; }

  // The six figures `repeats` times: forward, backward, CCLF, CCLB, CCRF, CCRB (net
  // displacement zero per round).
  static std::vector<WaltzFigure> six_figure_lesson(std::size_t repeats);

 private:
  // A swing along the quadratic Bezier curve from `from` to `to` through `via` (at its
  // middle), timed by the minimum-jerk profile; kept out of the circle of radius `clearance`
  // around the standing foot (`obstacle`): the feet never overlap.
  struct Swing {
    double t0 = 0, t1 = 0;
    bool left = false;  // which foot
    Eigen::Vector2d from, via, to, obstacle;
    double clearance = 0;
    std::array<double, 65> length{};  // arc length from `from` at Bezier parameter k / 64
  };
  // Position and velocity on a swing at time t (timed by arc length: the foot's speed along
  // its path follows the minimum-jerk profile).
  static void swing_state(const Swing& s, double t, Eigen::Vector2d& pos, Eigen::Vector2d& vel) noexcept;
  void feet_at(double t, Eigen::Vector2d& l, Eigen::Vector2d& r, Eigen::Vector2d& lv,
               Eigen::Vector2d& rv, bool& ls, bool& rs) const noexcept;

  WaltzGaitParams p_;
  std::vector<WaltzFigure> lesson_;
  std::vector<Swing> swings_;
  Eigen::Vector2d left0_, right0_;
};

}  // namespace dtr::sim_lrf
