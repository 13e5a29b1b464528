#pragma once
// Track-to-detection matching of the leg tracker: which of one scan's leg candidates each
// of the two leg tracks takes, and which candidates start new tracks. Deterministic,
// noexcept, allocation-free; the tracks are read, never changed.
#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "dtr/leg_tracker/leg_detector.hpp"
#include "dtr/leg_tracker/leg_kalman.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"

namespace dtr::leg_tracker {

class LegAssociation {
 public:
  static constexpr std::size_t kMaxCandidates = 64;

  // One leg track as association sees it (index 0 left, 1 right).
  struct Track {
    const LegKalman* kf = nullptr;  // its prediction; unread when not active
    bool active = false;            // not lost
    bool hidden_last_step = false;  // predicted through the last step
  };

  explicit LegAssociation(const LegTrackerConfig& config) noexcept
      : k_(config.tracking), leg_radius_(config.legs.radius) {}

  // Global-nearest-neighbour association of candidates[begin, end) (end <= kMaxCandidates):
  // the joint assignment (left, right, or none each) of least total cost d^2 - gate_chi2
  // within the gates (the innovation covariance floored at gate_sigma_floor), both legs no
  // farther apart than max_leg_separation and not overlapping (1.4 radii); a candidate
  // nearer to the other leg's prediction is not given to a leg alone, nor to a leg coming
  // back from hiding while the other is seen. Returns per leg the candidate's index or -1.
  std::array<int, 2> associate(const std::array<Track, 2>& tracks, const LegCandidate* candidates,
                               std::size_t begin, std::size_t end) const noexcept;

  // Both legs lost: the unused pair init_min_separation..init_max_separation apart whose
  // mid-point is nearest to expected_partner (within init_max_distance); `left` gets the one
  // on the configured side. False when there is none.
  bool find_pair(const LegCandidate* candidates, const bool* used, std::size_t n, int& left,
                 int& right) const noexcept;

  // One leg lost: the unused candidate nearest to where it was (`last`) at a plausible
  // distance from the other leg (`other`); -1 when there is none.
  int find_leg(const LegCandidate* candidates, const bool* used, std::size_t n,
               const Eigen::Vector2d& other, const Eigen::Vector2d& last) const noexcept;

 private:
  TrackingConfig k_;
  double leg_radius_;
};

}  // namespace dtr::leg_tracker
