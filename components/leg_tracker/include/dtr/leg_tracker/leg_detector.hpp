#pragma once
// Leg candidates from the points of one scan (geometry only: no training data exists at
// this range and height):
//  1. segmentation: consecutive points farther apart than max(jump_distance,
//     jump_angle_factor * r * angle_increment) (or separated by more than max_gap_points
//     invalid steps) start a new segment;
//  2. a segment wider than one leg but not wider than two touching legs is split at the
//     junction: the interior maximum of the (smoothed) range that is at least split_depth
//     deeper than both sides;
//  2a. a segment cut at both ends by something nearer is the background seen through a gap
//     (typically between the partner's two legs), not a leg: a leg hidden in part by the
//     other leg is cut at one end only;
//  3. each leg-sized part (min_width .. max_width, >= min_points) gets a circle fit with a
//     prior on the radius, one outlier rejection pass (mixed pixels), and is kept when the
//     radius, the residual and the curvature (the centre lies beyond the arc and within reach
//     of its points, a circle fits significantly better than a line: F >= min_curvature_f)
//     look like a leg; with both ends free, narrower than min_radius is no leg. The initial circle: when both ends of the arc
//     are silhouette edges, from its angular width 2a (R = D sin a, D the centre's distance;
//     the ranges give D in closed form, r_i = D g_i(a, phi_i)); otherwise a geometric fit.
//     Then the maximum-likelihood fit in range space (fit_circle_rays): no bias from the
//     range noise (which makes a geometric fit come out small and too near the sensor) and
//     edges resolved below one step.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/leg_tracker/circle_fit.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"
#include "dtr/leg_tracker/mount_pose.hpp"
#include "dtr/leg_tracker/scan_projector.hpp"

namespace dtr::leg_tracker {

struct Segment {
  std::size_t begin = 0;  // into the point array
  std::size_t end = 0;
  std::uint8_t sensor = 0;
  // Whether each end is a silhouette edge (the next ray sees farther or nothing) rather than
  // cut by something nearer (an occluder): only then does the segment's angular width tell
  // the leg's radius.
  bool free_begin = true;
  bool free_end = true;
};

struct LegCandidate {
  Eigen::Vector2d centre{0.0, 0.0};  // base frame
  double radius = 0.0;
  double rms = 0.0;
  double width = 0.0;     // chord of the visible arc
  double sigma = 0.0;     // position noise of this detection (m)
  std::uint16_t points = 0;
  std::uint8_t sensor = 0;
  bool from_split = false;
  bool from_width = false;  // centre from the arc's angular width (both ends free), else a circle fit
};

// Why a segment gave no candidate (for tests and diagnostics).
enum class Rejection : std::uint8_t {
  kNone, kTooFewPoints, kTooNarrow, kTooWide, kFitFailed, kRadius, kResidual, kConcave, kStraight,
  kBetweenOccluders,  // both ends cut by something nearer: the background seen through a gap
  kNotCurved,         // a circle fits it no better than a line (min_curvature_f)
};

class LegDetector {
 public:
  LegDetector(const LegTrackerConfig& config, std::vector<MountPose> mounts,
              std::size_t max_points_per_scan);

  // Segments pts[0..n) (one scan, step order) into out (capacity cap); returns how many.
  std::size_t segment(const ScanPoint* pts, std::size_t n, double angle_increment, Segment* out,
                      std::size_t cap) const noexcept;
  // Candidates of one segment into out (0, 1 or 2); `why` receives the last rejection.
  std::size_t detect(const ScanPoint* pts, const Segment& s, double angle_increment,
                     LegCandidate* out, std::size_t cap, Rejection* why = nullptr) noexcept;
  // A circle fit of the points of pts[0..n) near `centre` (the guided fit of a hidden leg):
  // points within radius + margin of `centre` and nearer to it than to `other` (when
  // given). Returns false when fewer than min_points are found or the fit is implausible.
  bool fit_near(const ScanPoint* pts, std::size_t n, const Eigen::Vector2d& centre,
                const Eigen::Vector2d* other, double margin, int min_points, LegCandidate& out) noexcept;

 private:
  bool single(const ScanPoint* pts, std::size_t b, std::size_t e, bool free_begin, bool free_end,
              double angle_increment, LegCandidate& out, Rejection& why) noexcept;
  Rejection curved(const Eigen::Vector2d& centre, double radius, std::size_t n, bool wide) noexcept;
  bool width_estimate(const ScanPoint* pts, std::size_t b, std::size_t e, const Eigen::Vector2d& o,
                      double angle_increment, Eigen::Vector2d& centre, double& radius) const noexcept;
  bool fit_scratch(std::size_t n, const Eigen::Vector2d& sensor_origin, double r0, double r_sigma,
                   LegCandidate& out, Rejection& why, bool check_shape) noexcept;

  SegmentationConfig seg_;
  LegModelConfig leg_;
  double measurement_sigma_;
  double fit_sigma_;
  std::vector<MountPose> mounts_;
  std::vector<Eigen::Vector2d> scratch_;
  std::vector<Eigen::Vector2d> inliers_;
  std::vector<double> smooth_;
  std::vector<double> suffix_;
  std::vector<double> ranges_;
};

}  // namespace dtr::leg_tracker
