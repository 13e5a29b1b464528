#include "dtr/leg_tracker/leg_association.hpp"

#include <cmath>

namespace dtr::leg_tracker {

std::array<int, 2> LegAssociation::associate(const std::array<Track, 2>& tracks,
                                             const LegCandidate* candidates, std::size_t begin,
                                             std::size_t end) const noexcept {
  std::array<int, 2> match{{-1, -1}};
  const TrackingConfig& k = k_;
  double cost[2][kMaxCandidates];
  bool ok[2][kMaxCandidates];
  // The gate's innovation covariance has a floor (gate_sigma_floor): a confident track that
  // lags a fast swing by a few centimetres still takes its leg.
  const double floor2 = k.gate_sigma_floor * k.gate_sigma_floor;
  for (int s = 0; s < 2; ++s) {
    const Track& t = tracks[s];
    for (std::size_t j = begin; j < end; ++j) ok[s][j] = false;
    if (!t.active) continue;
    for (std::size_t j = begin; j < end; ++j) {
      const LegCandidate& c = candidates[j];
      const double sigma = std::sqrt(c.sigma * c.sigma + floor2);
      const double d2 = t.kf->mahalanobis2(c.centre, sigma);
      if (d2 <= k.gate_chi2 && (c.centre - t.kf->position()).norm() <= k.gate_distance) {
        ok[s][j] = true;
        cost[s][j] = d2 - k.gate_chi2;  // against leaving the track without a detection
      }
    }
  }
  const bool la = tracks[0].active, ra = tracks[1].active;
  // A candidate nearer to the other leg's prediction is not given to this leg while the
  // other one goes without, nor while this leg is coming back from being hidden and the other
  // is seen (a hidden leg's grown covariance must not steal its neighbour's detection).
  const auto nearer_other = [&](int s, std::size_t j) noexcept {
    const int o = 1 - s;
    if (!tracks[o].active) return false;
    return (candidates[j].centre - tracks[o].kf->position()).norm() <
           (candidates[j].centre - tracks[s].kf->position()).norm();
  };
  const auto steals = [&](int s, std::size_t j) noexcept {
    return tracks[s].hidden_last_step && !tracks[1 - s].hidden_last_step && nearer_other(s, j);
  };
  double best = 0.0;  // both without a detection
  for (std::size_t j = begin; j < end; ++j) {
    if (la && ok[0][j] && !nearer_other(0, j) && cost[0][j] < best) {
      best = cost[0][j];
      match = {static_cast<int>(j), -1};
    }
    if (ra && ok[1][j] && !nearer_other(1, j) && cost[1][j] < best) {
      best = cost[1][j];
      match = {-1, static_cast<int>(j)};
    }
  }
  if (la && ra) {
    for (std::size_t j = begin; j < end; ++j) {
      if (!ok[0][j] || steals(0, j)) continue;
      for (std::size_t m = begin; m < end; ++m) {
        if (m == j || !ok[1][m] || steals(1, m)) continue;
        // Two legs: not farther apart than one person's, not overlapping.
        const double sep = (candidates[j].centre - candidates[m].centre).norm();
        if (sep > k.max_leg_separation || sep < 1.4 * leg_radius_) continue;
        const double c = cost[0][j] + cost[1][m];
        if (c < best) {
          best = c;
          match = {static_cast<int>(j), static_cast<int>(m)};
        }
      }
    }
  }
  return match;
}

bool LegAssociation::find_pair(const LegCandidate* candidates, const bool* used, std::size_t n,
                               int& left, int& right) const noexcept {
  const TrackingConfig& k = k_;
  int bj = -1, bm = -1;
  double best = 1e300;
  for (std::size_t j = 0; j < n; ++j) {
    if (used[j]) continue;
    for (std::size_t m = j + 1; m < n; ++m) {
      if (used[m]) continue;
      const double sep = (candidates[j].centre - candidates[m].centre).norm();
      if (sep < k.init_min_separation || sep > k.init_max_separation) continue;
      const Eigen::Vector2d mid = 0.5 * (candidates[j].centre + candidates[m].centre);
      const double d = (mid - k.expected_partner).norm();
      if (d > k.init_max_distance || d >= best) continue;
      best = d;
      bj = static_cast<int>(j);
      bm = static_cast<int>(m);
    }
  }
  if (bj < 0) return false;
  const LegCandidate& a = candidates[static_cast<std::size_t>(bj)];
  const LegCandidate& b = candidates[static_cast<std::size_t>(bm)];
  const bool a_lower = a.centre.y() < b.centre.y();
  const bool a_left = k.left_negative_y ? a_lower : !a_lower;
  left = a_left ? bj : bm;
  right = a_left ? bm : bj;
  return true;
}

int LegAssociation::find_leg(const LegCandidate* candidates, const bool* used, std::size_t n,
                             const Eigen::Vector2d& other,
                             const Eigen::Vector2d& last) const noexcept {
  const TrackingConfig& k = k_;
  int bj = -1;
  double best = 1e300;
  for (std::size_t j = 0; j < n; ++j) {
    if (used[j]) continue;
    const double sep = (candidates[j].centre - other).norm();
    if (sep < k.init_min_separation || sep > k.init_max_separation) continue;
    const double d = (candidates[j].centre - last).norm();
    if (d < best) {
      best = d;
      bj = static_cast<int>(j);
    }
  }
  return bj;
}

}  // namespace dtr::leg_tracker
