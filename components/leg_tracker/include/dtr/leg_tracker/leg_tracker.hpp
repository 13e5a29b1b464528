#pragma once
// The leg tracker core: a deterministic step(time, scans) -> estimate that never reads a
// clock, a socket or DDS, and allocates nothing after construction.
//
// Per step, for each scan in the order it was measured (the sensors are not synchronised:
// each scan is used at the time its beam passed the partner, step 0's time plus the steps to
// the partner's bearing times the time per step):
//  1. the scan into the base frame (URDF mount pose), points outside the dance area dropped
//     (ScanProjector); segments and leg candidates (LegDetector);
//  2. both legs' constant-velocity Kalman filters predicted to the scan's time (LegKalman);
//  3. global-nearest-neighbour association of the two tracks to the candidates: the joint
//     assignment (left, right, or none each) of least total cost d^2 + ln det S within the
//     gates, both legs no farther apart than max_leg_separation;
//  4. a leg without a candidate gets a guided fit: the points near its prediction (and
//     nearer to it than to the other leg) fitted as a circle, which recovers a leg merged
//     into the other's segment or half hidden.
// Then, predicted to the step time:
//  5. a leg seen by no scan is predicted through: "occluded" when its sensor's ray towards
//     it stops short (something in front), "missing" when the ray sees past it or it is
//     outside every field of view. Its velocity decays (a hidden leg stands), its
//     covariance grows, its confidence decays with occluded_decay_s or missing_decay_s;
//     it is lost after max_occluded_s / max_missing_s, beyond max_position_sigma, or when
//     it leaves the dance area, with a reason;
//  6. a new pair is looked for near expected_partner when both legs are lost (left = the
//     one on the configured side), a single lost leg near the remaining one;
//  7. the partner's centre (mid-point) and velocity (mean of the legs') and a confidence
//     (geometric mean of the legs').
// With the base's odometry (a BaseTwist per step, see OdometryConfig) each leg is also
// filtered in the odometry frame (LegImm: stance / swing), and the published position and
// velocity come from it, back in the base frame; without it the base-frame filters publish.
// Left and right keep their identities through crossings because association uses each
// track's predicted position and covariance, never the current left-right order.
// Fixed-lag smoother (smoother.lag_s > 0): the published output is the one of the step
// nearest to lag_s before the newest (its stamp, states, confidences, covariances, reason,
// odometry status, track_losses / acquisitions; scans_used .. candidates are the newest
// step's), with the positions and velocities (and the partner's centre and velocity)
// replaced by their Rauch-Tung-Striebel smoothed values at that step's time given every
// detection up to the newest scan (the CA chain in the base frame, or each LegImm model's
// chain in the odometry frame with Kim's smoothed model probabilities). filtered_output() is
// the newest step's output as with lag 0.
//
// The class composes the jobs: LegAssociation (3, 6: track-to-detection matching),
// BaseOdometry (the base's pose in the odometry frame, dtr::Se2Integrator) and
// FixedLagPublisher (the smoother's chains and what is published when); it runs the filters
// and the per-leg state machine (4, 5, 7).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/leg_tracker/base_odometry.hpp"
#include "dtr/leg_tracker/fixed_lag_publisher.hpp"
#include "dtr/leg_tracker/leg_association.hpp"
#include "dtr/leg_tracker/leg_detector.hpp"
#include "dtr/leg_tracker/leg_kalman.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"
#include "dtr/leg_tracker/leg_tracker_output.hpp"
#include "dtr/leg_tracker/mount_pose.hpp"
#include "dtr/leg_tracker/scan_input.hpp"
#include "dtr/leg_tracker/scan_projector.hpp"

namespace dtr::leg_tracker {

class LegTracker {
 public:
  static constexpr std::size_t kMaxCandidates = LegAssociation::kMaxCandidates;
  static constexpr std::size_t kMaxSegments = 512;

  // `mounts[i]` is the pose of the sensor ScanInput::sensor == i; `max_points_per_scan`
  // (1081 for a UST-10LX) sizes the buffers. Throws std::invalid_argument on an empty
  // mount list (set-up).
  LegTracker(const LegTrackerConfig& config, std::vector<MountPose> mounts,
             std::size_t max_points_per_scan = 1081);

  // Advances to `time_ns` with the scans received since the last step (any number, any
  // sensor; those older than max_scan_age_s are ignored). A time earlier than the last step
  // is treated as the last step's time; the output is stamped at `time_ns`, or later when a
  // scan's beam passed the partner after it. No allocation, no exception.
  // `odometry` (may be null: missing) is the base's latest twist; see OdometryConfig.
  const LegTrackerOutput& step(std::int64_t time_ns, const ScanInput* scans, std::size_t count,
                               const BaseTwist* odometry = nullptr) noexcept;

  // The published output (smoother.lag_s before the newest step; the newest with lag 0).
  const LegTrackerOutput& output() const noexcept { return publisher_.output(); }
  // The filters' output at the newest step (= output() with lag 0).
  const LegTrackerOutput& filtered_output() const noexcept { return out_; }
  const LegTrackerConfig& config() const noexcept { return config_; }
  // Candidates of the last step (for tests and diagnostics).
  std::size_t candidate_count() const noexcept { return n_candidates_; }
  const LegCandidate& candidate(std::size_t i) const noexcept { return candidates_[i]; }
  void reset() noexcept;

 private:
  struct Track {
    LegKalman kf;
    LegKalmanCA ca;  // the velocity output when tracking.velocity_jerk_sigma > 0
    LegState state = LegState::kLost;
    double confidence = 0.0;
    std::int64_t last_seen_ns = 0;
    bool hidden_last_step = false;
    double nis = 2.0;  // moving average of the normalised innovation squared (2 when consistent)
    LegImm world;      // in the odometry frame, while world_ok
    bool world_ok = false;
    int world_updates = 0;
  };
  enum Side { kLeft = 0, kRight = 1 };
  // The usable scans of a step in the order they saw the partner, and when.
  static constexpr std::size_t kMaxScans = 16;
  struct ScanOrder {
    std::array<std::size_t, kMaxScans> index{};
    std::array<std::int64_t, kMaxScans> when{};
    std::size_t n = 0;
  };

  // step(), in order: the twist checked and the base pose's integration (re)started; the
  // scans ordered; each scan processed (predict, detect, associate, update, guided fit);
  // each leg's state after the step (seen, or predicted through and maybe dropped); new
  // tracks; the output.
  void begin_odometry(std::int64_t time_ns, const BaseTwist* odometry) noexcept;
  void order_scans(std::int64_t time_ns, const ScanInput* scans, std::size_t count,
                   ScanOrder& order) noexcept;
  void process_scan(const ScanInput& scan, std::int64_t when_ns, std::int64_t time_ns) noexcept;
  void guided_fit(int side, std::size_t first_point) noexcept;
  void update_unseen(std::int64_t time_ns, double dt, const ScanInput* scans,
                     std::size_t count) noexcept;
  // Candidates of one scan appended to candidates_ (points to points_).
  void detect(const ScanInput& scan) noexcept;
  void predict_to(std::int64_t time_ns) noexcept;
  std::int64_t scan_time(const ScanInput& scan) const noexcept;
  void associate(std::size_t begin, std::size_t end) noexcept;
  LegState classify_unseen(const Track& t, const ScanInput* scans, std::size_t count) const noexcept;
  void drop(Side side, const char* why) noexcept;
  void acquire(std::int64_t time_ns) noexcept;
  void start_track(Side side, const LegCandidate& c, std::int64_t time_ns) noexcept;
  void fill_output(std::int64_t time_ns) noexcept;
  // A detection (base frame) into the leg's world filter (started from the base-frame CA
  // filter when not running).
  void update_world(Track& t, const Eigen::Vector2d& z, double sigma) noexcept;

  LegTrackerConfig config_;
  Polygon area_;
  ScanProjector projector_;
  LegDetector detector_;
  LegAssociation association_;
  BaseOdometry odometry_;
  LegImmParams imm_;
  FixedLagPublisher publisher_;
  std::vector<ScanPoint> points_;
  std::size_t n_points_ = 0;
  std::array<Segment, kMaxSegments> segments_{};
  std::array<LegCandidate, kMaxCandidates> candidates_{};
  std::array<bool, kMaxCandidates> used_{};
  std::size_t n_candidates_ = 0;
  std::array<Track, 2> tracks_{};
  std::array<int, 2> match_{{-1, -1}};
  bool started_ = false;
  std::int64_t last_time_ns_ = 0;
  std::int64_t last_scan_ns_ = 0;
  std::int64_t filter_time_ns_ = 0;  // time the filters are predicted to
  std::size_t n_segments_ = 0;
  std::array<bool, 2> seen_{};
  std::array<bool, 2> detected_{};
  LegTrackerOutput out_;
  char loss_reason_[128] = {0};
};

}  // namespace dtr::leg_tracker
