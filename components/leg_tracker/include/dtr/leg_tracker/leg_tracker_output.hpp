#pragma once
// What the leg tracker publishes each step: both legs' estimates (position, velocity,
// covariance, confidence, state), the partner's centre, the tracker's status and why.
#include <Eigen/Core>
#include <cstdint>

#include "dtr/leg_tracker/base_odometry.hpp"

namespace dtr::leg_tracker {

enum class LegState : std::uint8_t {
  kLost,      // no track
  kTracked,   // updated from a detection this step
  kGuided,    // updated from a guided fit this step
  kOccluded,  // predicted: hidden behind something
  kMissing,   // predicted: not seen although in view, or out of view
};
const char* leg_state_name(LegState s) noexcept;

enum class TrackerStatus : std::uint8_t {
  kSearching,  // no partner yet / after a loss
  kTracking,   // both legs seen this step
  kPredicting, // at least one leg predicted through an occlusion
  kDegraded,   // one leg lost
};
const char* tracker_status_name(TrackerStatus s) noexcept;

struct LegEstimate {
  Eigen::Vector2d position{0.0, 0.0};  // base frame, m
  Eigen::Vector2d velocity{0.0, 0.0};  // m/s (relative to the robot)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // position, m^2
  double confidence = 0.0;             // 0..1
  double unseen_s = 0.0;               // since the last detection
  LegState state = LegState::kLost;
  bool visible() const noexcept { return state == LegState::kTracked || state == LegState::kGuided; }
  bool active() const noexcept { return state != LegState::kLost; }
};

struct LegTrackerOutput {
  std::int64_t stamp_ns = 0;
  LegEstimate left, right;
  Eigen::Vector2d partner_position{0.0, 0.0};
  Eigen::Vector2d partner_velocity{0.0, 0.0};
  double confidence = 0.0;
  TrackerStatus status = TrackerStatus::kSearching;
  // Whether this step's twist was used (kUsed: the velocities are from the world-frame
  // filters, else from the base-frame ones) and why not.
  OdometryStatus odometry = OdometryStatus::kMissing;
  // Why confidence is low (a leg lost, no scans...); empty while both legs are tracked.
  char reason[128] = {0};
  // This step
  std::uint32_t scans_used = 0;
  std::uint32_t scans_stale = 0;  // older than max_scan_age_s
  std::uint32_t points = 0;
  std::uint32_t segments = 0;
  std::uint32_t candidates = 0;
  // Since construction
  std::uint64_t track_losses = 0;  // legs dropped
  std::uint64_t acquisitions = 0;  // legs (re)started
};

}  // namespace dtr::leg_tracker
