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
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/common/se2_integrator.hpp"
#include "dtr/leg_tracker/leg_detector.hpp"
#include "dtr/leg_tracker/leg_kalman.hpp"
#include "dtr/leg_tracker/leg_smoother.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"
#include "dtr/leg_tracker/mount_pose.hpp"
#include "dtr/leg_tracker/scan_input.hpp"
#include "dtr/leg_tracker/scan_projector.hpp"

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

// The base's motion from its odometry (the three omni wheels' speeds through
// RobotModel::wheels_to_base()): its twist in the base frame at `stamp_ns`.
struct BaseTwist {
  std::int64_t stamp_ns = 0;  // when the wheel speeds were measured (host time base)
  double vx = 0.0, vy = 0.0;  // m/s, base frame
  double wz = 0.0;            // rad/s
};

enum class OdometryStatus : std::uint8_t {
  kDisabled,  // odometry.enabled false
  kMissing,   // no twist given
  kStale,     // older than odometry.max_age_s (or from the future by more)
  kInvalid,   // not finite
  kUsed,      // the legs are filtered in the odometry frame
};
const char* odometry_status_name(OdometryStatus s) noexcept;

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

class LegTracker {
 public:
  static constexpr std::size_t kMaxCandidates = 64;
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
  const LegTrackerOutput& output() const noexcept { return pub_; }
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

  // Candidates of one scan appended to candidates_ (points to points_); returns false when
  // the scan gives no points.
  void detect(const ScanInput& scan) noexcept;
  void predict_to(std::int64_t time_ns) noexcept;
  std::int64_t scan_time(const ScanInput& scan) const noexcept;
  void associate(std::size_t begin, std::size_t end) noexcept;
  LegState classify_unseen(const Track& t, const ScanInput* scans, std::size_t count) const noexcept;
  void drop(Side side, const char* why) noexcept;
  void acquire(std::int64_t time_ns) noexcept;
  void start_track(Side side, const LegCandidate& c, std::int64_t time_ns) noexcept;
  void fill_output(std::int64_t time_ns) noexcept;
  // Odometry: the twist of this step checked; the base pose integrated to `time_ns`.
  OdometryStatus check_odometry(std::int64_t time_ns, const BaseTwist* odometry) const noexcept;
  void advance_base(std::int64_t time_ns) noexcept;
  // A detection (base frame) into the leg's world filter (started from the base-frame CA
  // filter when not running).
  void update_world(Track& t, const Eigen::Vector2d& z, double sigma) noexcept;
  Eigen::Vector2d to_world(const Eigen::Vector2d& p) const noexcept;
  void set_reason(char* buf, const char* fmt, ...) noexcept __attribute__((format(printf, 3, 4)));
  // Fixed-lag smoother: the chains recorded as the filters run, and the published output.
  void chain_ca_start(int side) noexcept;
  void chain_ca_predict(int side, double dt, double decay) noexcept;
  void chain_ca_update(int side) noexcept;
  void chain_world_start(int side) noexcept;
  void chain_world_predict(int side, double dt, double decay) noexcept;
  void set_base(ChainNode& n) const noexcept;
  void chain_world_update(int side) noexcept;
  void publish() noexcept;
  void smooth_leg(int side, LegEstimate& e) const noexcept;

  LegTrackerConfig config_;
  Polygon area_;
  ScanProjector projector_;
  LegDetector detector_;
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
  // Odometry: the base's pose in the odometry frame at base_time_ns_, and the twist in use.
  bool odom_ok_ = false;
  Se2Integrator base_;
  std::int64_t base_time_ns_ = 0;
  BaseTwist twist_;
  LegImmParams imm_;
  // Fixed-lag smoother (lag_ns_ > 0): per leg the base-frame CA chain and the odometry-frame
  // IMM chain; the last steps' outputs (a ring); the published output.
  std::int64_t lag_ns_ = 0;
  std::array<SmootherChain, 2> ca_chain_, world_chain_;
  std::vector<LegTrackerOutput> steps_;
  std::size_t steps_head_ = 0, steps_size_ = 0;
  LegTrackerOutput pub_;
};

}  // namespace dtr::leg_tracker
