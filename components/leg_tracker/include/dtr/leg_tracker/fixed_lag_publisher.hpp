#pragma once
// The leg tracker's fixed-lag smoother bookkeeping and what is published when: per leg the
// chains the filters leave as they run (the base-frame CA filter's, the odometry-frame
// LegImm's with the base pose at each node), a ring of the last steps' outputs, and the
// published output: with smoother.lag_s > 0 the step nearest to lag_s before the newest (ties:
// the older) with its positions and velocities (and the partner's centre and velocity)
// replaced by their Rauch-Tung-Striebel smoothed values given every detection up to the
// newest scan, the processing counters the newest step's; with lag 0 the newest step's.
// Allocates at construction only; the rest is noexcept.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/leg_tracker/base_odometry.hpp"
#include "dtr/leg_tracker/leg_kalman.hpp"
#include "dtr/leg_tracker/leg_smoother.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"
#include "dtr/leg_tracker/leg_tracker_output.hpp"

namespace dtr::leg_tracker {

class FixedLagPublisher {
 public:
  FixedLagPublisher(const LegTrackerConfig& config, const LegImmParams& imm);
  void reset() noexcept;
  bool enabled() const noexcept { return lag_ns_ > 0; }

  // The base-frame CA chain of leg `side` (0 left, 1 right): a new chain when its track
  // starts (only with velocity_jerk_sigma > 0), a node per prediction to `t_ns`, the newest
  // node's posterior after an update.
  void ca_start(int side, std::int64_t t_ns, const LegKalmanCA& ca) noexcept;
  void ca_predict(int side, std::int64_t t_ns, double dt, double decay,
                  const LegKalmanCA& ca) noexcept;
  void ca_update(int side, const LegKalmanCA& ca) noexcept;
  // The odometry-frame chain (not with smoother.frame base), each node with the base's pose
  // and twist; `updates` the detections into the filter so far.
  void world_start(int side, std::int64_t t_ns, const LegImm& world,
                   const BaseOdometry& odometry) noexcept;
  void world_predict(int side, std::int64_t t_ns, double dt, double decay, const LegImm& world,
                     const BaseOdometry& odometry) noexcept;
  void world_update(int side, const LegImm& world, int updates) noexcept;

  // The newest step's output in; the published output out (see above).
  const LegTrackerOutput& publish(const LegTrackerOutput& newest) noexcept;
  const LegTrackerOutput& output() const noexcept { return pub_; }

 private:
  void smooth_leg(int side, LegEstimate& e) const noexcept;

  SmootherFrame frame_;
  int warmup_updates_;
  bool ca_enabled_;  // tracking.velocity_jerk_sigma > 0
  LegImmParams imm_;
  std::int64_t lag_ns_ = 0;
  std::array<SmootherChain, 2> ca_chain_, world_chain_;
  std::vector<LegTrackerOutput> steps_;
  std::size_t steps_head_ = 0, steps_size_ = 0;
  LegTrackerOutput pub_;
};

}  // namespace dtr::leg_tracker
