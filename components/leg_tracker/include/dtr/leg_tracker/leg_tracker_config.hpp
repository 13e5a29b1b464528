#pragma once
// Configuration of the tracker core (the `tracker` part of config/leg_tracker.yaml).
// Every value is documented in config/leg_tracker.yaml and docs/leg_tracker.md.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dtr/common/config.hpp"

namespace dtr::leg_tracker {

struct SegmentationConfig {
  double jump_distance = 0.04;    // m: neighbours farther apart start a new segment...
  double jump_angle_factor = 4.0; // ...or farther than this many times r * angle_increment
  int max_gap_points = 2;         // invalid steps tolerated inside a segment
  int min_points = 4;             // fewer points: noise
  double max_range = 3.0;         // m: farther points are ignored
};

struct LegModelConfig {
  double radius = 0.05;           // m, expected leg radius in the scan plane (prior)
  double radius_sigma = 0.01;     // m, spread of that prior
  double min_radius = 0.025;      // m, fitted radius accepted
  double max_radius = 0.10;
  double min_width = 0.015;       // m, chord of a (partly hidden) leg
  double max_width = 0.16;        // m, chord of one leg
  double max_pair_width = 0.34;   // m, chord of two touching legs (split at the junction)
  double point_sigma = 0.01;      // m, range noise of the points
  double max_fit_rms = 0.02;      // m, circle fit residual accepted
  double straight_ratio = 0.8;    // reject as straight when circle rms > ratio x line rms (wide segments)
  double min_curvature_f = 12.0;  // the circle must beat a line by this F statistic (0: off)
  double split_depth = 0.025;     // m, depth of the junction between two touching legs
};

struct TrackingConfig {
  double acceleration_sigma = 1.0;       // m/s^2/sqrt(Hz): white-noise acceleration of a leg at rest...
  double acceleration_sigma_per_speed = 0.0;  // ...plus this per m/s of its speed (a swinging leg accelerates)
  double acceleration_sigma_max = 3.0;   // manoeuvring (large innovations): up to this (0: off)
  double maneuver_nis_span = 8.0;        // NIS above 2 by this much: the maximum
  double maneuver_gain = 0.3;            // moving-average gain of the NIS per update
  double velocity_jerk_sigma = 15.0;     // m/s^3/sqrt(Hz): velocity output from a constant-acceleration filter (0: from the CV filter)
  double measurement_sigma = 0.0015;     // m, floor of a detection's position noise (from the arc's width)
  double fit_sigma = 0.006;              // m, noise of a detection from a circle fit (a partly hidden leg)
  double initial_velocity_sigma = 1.0;   // m/s
  double gate_chi2 = 16.0;               // squared Mahalanobis gate (2 dof)...
  double gate_sigma_floor = 0.02;        // m, ...of an innovation covariance of at least this
  double gate_distance = 0.30;           // m, Euclidean gate as well
  double guided_margin = 0.04;           // m: points within radius + margin of a hidden leg's prediction...
  int guided_min_points = 5;             // ...refit it when there are this many
  double guided_sigma = 0.012;           // m, noise of such a guided fit
  double occluded_velocity_decay_s = 0.15; // s: a hidden leg's velocity decays (it stands)
  double max_occluded_s = 1.0;           // s: a leg hidden behind something longer is lost
  double max_missing_s = 0.25;           // s: a leg in plain view but not seen longer is lost
  double max_position_sigma = 0.30;      // m: a track this uncertain is lost
  double max_leg_separation = 0.80;      // m: two legs of one person
  double init_min_separation = 0.06;     // m: a new pair of legs...
  double init_max_separation = 0.60;
  Eigen::Vector2d expected_partner{0.6, 0.0};  // m, base frame: where a new partner is looked for
  double init_max_distance = 0.7;        // m from expected_partner
  double initial_confidence = 0.3;
  double confidence_gain = 0.3;          // per detection: c += gain (1 - c)
  double occluded_decay_s = 1.0;         // s, confidence time constant while hidden
  double missing_decay_s = 0.15;         // s, ... while unexplained
  double max_scan_age_s = 0.1;           // s: older scans are not used
  double no_scan_timeout_s = 0.3;        // s without any scan: legs lost
  double max_dt_s = 0.5;                 // s: longer steps are clamped
  bool left_negative_y = true;           // partner faces the robot: their left leg is at -y
};

// The base's odometry (its twist from the wheels, given to step()): each leg is then also
// filtered in the odometry (world) frame, where a standing foot is still, by a stance /
// swing interacting-multiple-model filter (LegImm), and the published position and velocity
// come from it, transformed back into the base frame. Without a valid twist (none given,
// older than max_age_s, not finite, or enabled false) the base-frame filters publish as
// before.
struct OdometryConfig {
  bool enabled = true;
  double max_age_s = 0.1;          // s: an older twist is missing odometry
  double stance_sigma = 0.01;      // m/sqrt(s): a standing foot's apparent random walk (odometry error)
  double swing_jerk_sigma = 20.0;  // m/s^3/sqrt(Hz): white jerk of a swinging foot
  double mean_stance_s = 0.5;      // s, mean time a foot stands (model switching)
  double mean_swing_s = 0.3;       // s, mean time a foot swings
  int warmup_updates = 8;          // updates in the world frame before it is published
};

// Fixed-lag smoother: the published LegTracks are the estimate of the step nearest to lag_s
// before the newest one, stamped with that step's time (positions, velocities, states and
// confidences of that time), the positions and velocities smoothed (Rauch-Tung-Striebel)
// with the detections up to the newest scan. 0: the filters' output at the newest scan.
// frame: which chains are smoothed: base, the base-frame constant-acceleration filter's
// (LegKalmanCA; needs no odometry); odometry, the odometry-frame stance / swing IMM's (with
// odometry, else the base one's); both, the mean of the two (each alone when only one is
// there).
enum class SmootherFrame : std::uint8_t { kBase, kOdometry, kBoth };
struct SmootherConfig {
  double lag_s = 0.05;  // s (0..0.1)
  SmootherFrame frame = SmootherFrame::kBoth;
};

struct LegTrackerConfig {
  std::vector<Eigen::Vector2d> dance_area;  // polygon, base frame
  SegmentationConfig segmentation;
  LegModelConfig legs;
  TrackingConfig tracking;
  OdometryConfig odometry;
  SmootherConfig smoother;
};

// A configuration with the defaults above and the default dance area (tests, benchmarks).
LegTrackerConfig default_leg_tracker_config();

// Reads the keys dance_area, segmentation, legs, tracking of `node` (strict).
LegTrackerConfig parse_leg_tracker_config(const ConfigNode& node);
void validate(const LegTrackerConfig& c, const std::string& source);

}  // namespace dtr::leg_tracker
