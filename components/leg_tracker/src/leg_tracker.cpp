#include "dtr/leg_tracker/leg_tracker.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace dtr::leg_tracker {
namespace {

constexpr double kNs = 1e-9;
constexpr double kInitialAccelerationSigma = 10.0;  // m/s^2: a swing's peak
// Fixed-lag smoother: nodes per chain (a node per scan and step: ~3 per 25 ms step, so
// 96 cover 0.8 s, far beyond the 0.1 s lag allowed) and steps kept (32: 0.8 s at 40 Hz).
constexpr std::size_t kChainCapacity = 96;
constexpr std::size_t kStepCapacity = 32;

const char* side_name(int s) noexcept { return s == 0 ? "left" : "right"; }

}  // namespace

const char* leg_state_name(LegState s) noexcept {
  switch (s) {
    case LegState::kLost: return "lost";
    case LegState::kTracked: return "tracked";
    case LegState::kGuided: return "guided";
    case LegState::kOccluded: return "occluded";
    case LegState::kMissing: return "missing";
  }
  return "?";
}

const char* odometry_status_name(OdometryStatus s) noexcept {
  switch (s) {
    case OdometryStatus::kDisabled: return "disabled";
    case OdometryStatus::kMissing: return "missing";
    case OdometryStatus::kStale: return "stale";
    case OdometryStatus::kInvalid: return "not finite";
    case OdometryStatus::kUsed: return "used";
  }
  return "?";
}

const char* tracker_status_name(TrackerStatus s) noexcept {
  switch (s) {
    case TrackerStatus::kSearching: return "searching";
    case TrackerStatus::kTracking: return "tracking";
    case TrackerStatus::kPredicting: return "predicting";
    case TrackerStatus::kDegraded: return "degraded";
  }
  return "?";
}

LegTracker::LegTracker(const LegTrackerConfig& config, std::vector<MountPose> mounts,
                       std::size_t max_points_per_scan)
    : config_(config),
      area_(config.dance_area),
      projector_(mounts, area_, config.segmentation.max_range, max_points_per_scan),
      detector_(config, mounts, max_points_per_scan) {
  if (mounts.empty()) throw std::invalid_argument("leg tracker: no sensors");
  imm_.stance_sigma = config.odometry.stance_sigma;
  imm_.swing_jerk_sigma = config.odometry.swing_jerk_sigma;
  imm_.mean_stance_s = config.odometry.mean_stance_s;
  imm_.mean_swing_s = config.odometry.mean_swing_s;
  points_.resize(mounts.size() * max_points_per_scan);
  lag_ns_ = static_cast<std::int64_t>(std::llround(config.smoother.lag_s * 1e9));
  if (lag_ns_ > 0) {
    for (int s = 0; s < 2; ++s) {
      ca_chain_[s] = SmootherChain(kChainCapacity);
      if (config.smoother.frame != SmootherFrame::kBase) world_chain_[s] = SmootherChain(kChainCapacity);
    }
    steps_.resize(kStepCapacity);
  }
  reset();
}

void LegTracker::reset() noexcept {
  tracks_ = {};
  started_ = false;
  last_time_ns_ = last_scan_ns_ = filter_time_ns_ = 0;
  n_segments_ = 0;
  n_candidates_ = n_points_ = 0;
  out_ = LegTrackerOutput{};
  loss_reason_[0] = 0;
  odom_ok_ = false;
  base_.reset();
  base_time_ns_ = 0;
  twist_ = BaseTwist{};
  for (int s = 0; s < 2; ++s) {
    ca_chain_[s].clear();
    world_chain_[s].clear();
  }
  steps_head_ = steps_size_ = 0;
  pub_ = LegTrackerOutput{};
}

OdometryStatus LegTracker::check_odometry(std::int64_t time_ns, const BaseTwist* o) const noexcept {
  if (!config_.odometry.enabled) return OdometryStatus::kDisabled;
  if (o == nullptr) return OdometryStatus::kMissing;
  if (!std::isfinite(o->vx) || !std::isfinite(o->vy) || !std::isfinite(o->wz)) {
    return OdometryStatus::kInvalid;
  }
  const double age = static_cast<double>(time_ns - o->stamp_ns) * kNs;
  if (!(std::abs(age) <= config_.odometry.max_age_s)) return OdometryStatus::kStale;
  return OdometryStatus::kUsed;
}

void LegTracker::advance_base(std::int64_t time_ns) noexcept {
  if (time_ns <= base_time_ns_) return;
  const double dt = std::min(static_cast<double>(time_ns - base_time_ns_) * kNs,
                             config_.tracking.max_dt_s);
  base_time_ns_ = time_ns;
  base_.advance(twist_.vx, twist_.vy, twist_.wz, dt);
}

Eigen::Vector2d LegTracker::to_world(const Eigen::Vector2d& p) const noexcept {
  const std::array<double, 2> w = base_.to_world(p.x(), p.y());
  return {w[0], w[1]};
}

void LegTracker::update_world(Track& t, const Eigen::Vector2d& z, double sigma) noexcept {
  if (!odom_ok_) return;
  if (!t.world_ok) {
    // Started from the base-frame CA filter (or the CV filter's state): position and
    // velocity into the odometry frame, v_w = R (v_b + w x r_b) + R v_base.
    const Eigen::Vector2d pb = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.position() : t.kf.position();
    const Eigen::Vector2d vb = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.velocity() : t.kf.velocity();
    const Eigen::Vector2d ab = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.acceleration()
                                                                          : Eigen::Vector2d::Zero();
    const Eigen::Rotation2Dd R(base_.heading());
    const Eigen::Vector2d vrel = vb + Eigen::Vector2d(twist_.vx - twist_.wz * pb.y(),
                                                      twist_.vy + twist_.wz * pb.x());
    LegImm::State x;
    x.row(0) = to_world(pb).transpose();
    x.row(1) = (R * vrel).transpose();
    x.row(2) = (R * ab).transpose();
    LegImm::Matrix3 P = LegImm::Matrix3::Zero();
    if (config_.tracking.velocity_jerk_sigma > 0.0) {
      P = t.ca.covariance();
    } else {
      P(0, 0) = t.kf.covariance()(0, 0);
      P(1, 1) = t.kf.covariance()(2, 2);
      P(2, 2) = 100.0;
    }
    t.world.reset(x, P, 0.5);
    t.world_ok = true;
    t.world_updates = 0;
    chain_world_start(&t == &tracks_[0] ? 0 : 1);
  }
  t.world.update(to_world(z), sigma);
  ++t.world_updates;
  chain_world_update(&t == &tracks_[0] ? 0 : 1);
}

void LegTracker::chain_ca_start(int side) noexcept {
  if (lag_ns_ <= 0 || !(config_.tracking.velocity_jerk_sigma > 0.0)) return;
  SmootherChain& c = ca_chain_[side];
  c.clear();
  ChainNode& n = c.push();
  n.t_ns = filter_time_ns_;
  const LegKalmanCA& ca = tracks_[side].ca;
  ChainModel& m = n.m[LegImm::kSwing];
  m.from = m.prior = m.post = ca.state();
  for (int a = 0; a < 2; ++a) m.Pfrom[a] = m.Pprior[a] = m.Ppost[a] = ca.covariance();
}

void LegTracker::chain_ca_predict(int side, double dt, double decay) noexcept {
  SmootherChain& c = ca_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  const ChainNode& b = c.newest();
  ChainNode& n = c.push();
  n.t_ns = filter_time_ns_;
  n.dt = dt;
  n.decay = decay;
  n.updates = b.updates;
  const LegKalmanCA& ca = tracks_[side].ca;
  ChainModel& m = n.m[LegImm::kSwing];
  m.from = b.m[LegImm::kSwing].post;
  m.prior = m.post = ca.state();
  for (int a = 0; a < 2; ++a) {
    m.Pfrom[a] = b.m[LegImm::kSwing].Ppost[a];
    m.Pprior[a] = m.Ppost[a] = ca.covariance();
  }
}

void LegTracker::chain_ca_update(int side) noexcept {
  SmootherChain& c = ca_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  ChainNode& n = c.newest();
  const LegKalmanCA& ca = tracks_[side].ca;
  ChainModel& m = n.m[LegImm::kSwing];
  m.post = ca.state();
  for (int a = 0; a < 2; ++a) m.Ppost[a] = ca.covariance();
  ++n.updates;
}

namespace {

void world_node(ChainNode& n, const LegImm& w, bool post_only) noexcept {
  for (int k = 0; k < 2; ++k) {
    ChainModel& m = n.m[k];
    m.post = w.model_state(k);
    for (int a = 0; a < 2; ++a) m.Ppost[a] = w.model_covariance(k, a);
    if (post_only) continue;
    m.prior = m.post;
    m.from = w.mixed_state(k);
    for (int a = 0; a < 2; ++a) {
      m.Pprior[a] = m.Ppost[a];
      m.Pfrom[a] = w.mixed_covariance(k, a);
    }
  }
  n.mu[0] = w.probability(0);
  n.mu[1] = w.probability(1);
}

}  // namespace

void LegTracker::chain_world_start(int side) noexcept {
  if (lag_ns_ <= 0 || config_.smoother.frame == SmootherFrame::kBase) return;
  SmootherChain& c = world_chain_[side];
  c.clear();
  ChainNode& n = c.push();
  n.t_ns = filter_time_ns_;
  world_node(n, tracks_[side].world, false);
  for (int k = 0; k < 2; ++k) {  // the first node: nothing before it
    n.m[k].from = n.m[k].post;
    for (int a = 0; a < 2; ++a) n.m[k].Pfrom[a] = n.m[k].Ppost[a];
  }
  set_base(n);
}

// The base pose and twist at the node's time (to publish it back in the base frame).
void LegTracker::set_base(ChainNode& n) const noexcept {
  n.base_x = base_.x();
  n.base_y = base_.y();
  n.base_yaw = base_.heading();
  n.vx = twist_.vx;
  n.vy = twist_.vy;
  n.wz = twist_.wz;
}

void LegTracker::chain_world_predict(int side, double dt, double decay) noexcept {
  SmootherChain& c = world_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  const int updates = c.newest().updates;
  ChainNode& n = c.push();
  n.t_ns = filter_time_ns_;
  n.dt = dt;
  n.decay = decay;
  n.updates = updates;
  world_node(n, tracks_[side].world, false);
  set_base(n);
}

void LegTracker::chain_world_update(int side) noexcept {
  SmootherChain& c = world_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  ChainNode& n = c.newest();
  world_node(n, tracks_[side].world, true);
  n.updates = tracks_[side].world_updates;
}

void LegTracker::smooth_leg(int side, LegEstimate& e) const noexcept {
  if (!e.active()) return;
  const std::int64_t T = pub_.stamp_ns;
  const SmootherFrame frame = config_.smoother.frame;
  LegImm::State xs[2];
  double mus[2];
  // The odometry-frame IMM chains (frame odometry or both, the odometry used at T).
  bool world = false;
  Eigen::Vector2d pw_b, vw_b;
  if (frame != SmootherFrame::kBase && pub_.odometry == OdometryStatus::kUsed) {
    const SmootherChain& c = world_chain_[side];
    const long i = c.size() > 0 ? c.find(T) : -1;
    if (i >= 0 && c.at(static_cast<std::size_t>(i)).updates >= config_.odometry.warmup_updates) {
      const ChainNode& n = c.at(static_cast<std::size_t>(i));
      c.smooth(static_cast<std::size_t>(i), true, imm_, xs, mus);
      const Eigen::Vector2d pw = (mus[0] * xs[0].row(0) + mus[1] * xs[1].row(0)).transpose();
      const Eigen::Vector2d vw = (mus[0] * xs[0].row(1) + mus[1] * xs[1].row(1)).transpose();
      // Back into the base frame at T: r_b = R^T (p_w - b), v_b = R^T v_w - v_base - w x r_b.
      const Eigen::Rotation2Dd Rt(-n.base_yaw);
      pw_b = Rt * (pw - Eigen::Vector2d(n.base_x, n.base_y));
      vw_b = Rt * vw - Eigen::Vector2d(n.vx - n.wz * pw_b.y(), n.vy + n.wz * pw_b.x());
      world = true;
    }
  }
  // The base-frame CA chain (not with velocity_jerk_sigma 0: the CV filter's is published).
  bool base = false;
  Eigen::Vector2d pb, vb;
  if (frame != SmootherFrame::kOdometry || !world) {
    const SmootherChain& c = ca_chain_[side];
    const long i = c.size() > 0 ? c.find(T) : -1;
    if (i >= 0 && config_.tracking.velocity_jerk_sigma > 0.0) {
      c.smooth(static_cast<std::size_t>(i), false, imm_, xs, mus);
      pb = xs[LegImm::kSwing].row(0).transpose();
      vb = xs[LegImm::kSwing].row(1).transpose();
      base = true;
    }
  }
  if (world && base) {  // frame both
    e.position = 0.5 * (pw_b + pb);
    e.velocity = 0.5 * (vw_b + vb);
  } else if (world) {
    e.position = pw_b;
    e.velocity = vw_b;
  } else if (base) {
    e.position = pb;
    e.velocity = vb;
  }
  // Neither (the track started after T): the step's output as it was.
}

void LegTracker::publish() noexcept {
  if (lag_ns_ <= 0) {
    pub_ = out_;
    return;
  }
  const std::size_t cap = steps_.size();
  if (steps_size_ == cap) {
    steps_head_ = (steps_head_ + 1) % cap;
  } else {
    ++steps_size_;
  }
  steps_[(steps_head_ + steps_size_ - 1) % cap] = out_;
  // The step nearest to lag before the newest (ties: the older one).
  const std::int64_t target = out_.stamp_ns - lag_ns_;
  std::size_t best = steps_size_ - 1;
  std::int64_t best_d = -1;
  for (std::size_t i = 0; i < steps_size_; ++i) {
    const std::int64_t st = steps_[(steps_head_ + i) % cap].stamp_ns;
    const std::int64_t d = st > target ? st - target : target - st;
    if (best_d < 0 || d < best_d) {
      best_d = d;
      best = i;
    }
  }
  pub_ = steps_[(steps_head_ + best) % cap];
  // The processing counters are this step's (the node sums them per step).
  pub_.scans_used = out_.scans_used;
  pub_.scans_stale = out_.scans_stale;
  pub_.points = out_.points;
  pub_.segments = out_.segments;
  pub_.candidates = out_.candidates;
  smooth_leg(0, pub_.left);
  smooth_leg(1, pub_.right);
  if (pub_.left.active() && pub_.right.active()) {
    pub_.partner_position = 0.5 * (pub_.left.position + pub_.right.position);
    pub_.partner_velocity = 0.5 * (pub_.left.velocity + pub_.right.velocity);
  }
}

void LegTracker::set_reason(char* buf, const char* fmt, ...) noexcept {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof out_.reason, fmt, ap);
  va_end(ap);
}

void LegTracker::detect(const ScanInput& s) noexcept {
  const std::size_t c0 = n_candidates_;
  const std::size_t begin = n_points_;
  n_points_ += projector_.project(s, points_.data() + begin, points_.size() - begin);
  const std::size_t first_segment = n_segments_;
  n_segments_ += detector_.segment(points_.data() + begin, n_points_ - begin, s.angle_increment,
                                   segments_.data() + n_segments_, kMaxSegments - n_segments_);
  for (std::size_t k = first_segment; k < n_segments_; ++k) {
    segments_[k].begin += begin;
    segments_[k].end += begin;
    const std::size_t n = detector_.detect(points_.data(), segments_[k], s.angle_increment,
                                           candidates_.data() + n_candidates_,
                                           kMaxCandidates - n_candidates_);
    for (std::size_t j = n_candidates_; j < n_candidates_ + n; ++j) used_[j] = false;
    n_candidates_ += n;
  }
  // Two candidates of one scan closer than 1.4 radii are one leg seen in pieces (legs do not
  // overlap): keep the one with more points.
  for (std::size_t a = c0; a < n_candidates_; ++a) {
    for (std::size_t b = a + 1; b < n_candidates_;) {
      if ((candidates_[a].centre - candidates_[b].centre).norm() < 1.4 * config_.legs.radius) {
        if (candidates_[b].points > candidates_[a].points) candidates_[a] = candidates_[b];
        candidates_[b] = candidates_[--n_candidates_];
      } else {
        ++b;
      }
    }
  }
}

std::int64_t LegTracker::scan_time(const ScanInput& s) const noexcept {
  // When the beam passed the partner (or the one leg tracked); the middle step otherwise.
  const bool la = tracks_[0].state != LegState::kLost, ra = tracks_[1].state != LegState::kLost;
  if ((la || ra) && s.sensor < projector_.mounts().size() && s.angle_increment != 0.0 && s.count > 0) {
    const Eigen::Vector2d p = la && ra ? Eigen::Vector2d(0.5 * (tracks_[0].kf.position() + tracks_[1].kf.position()))
                                       : (la ? tracks_[0].kf.position() : tracks_[1].kf.position());
    const Eigen::Vector2d q = projector_.mounts()[s.sensor].to_sensor(p);
    const double fi = (std::atan2(q.y(), q.x()) - s.angle_min) / s.angle_increment;
    if (fi >= 0.0 && fi <= static_cast<double>(s.count - 1)) {
      return s.stamp_ns + static_cast<std::int64_t>(fi * s.time_increment_s * 1e9);
    }
  }
  return scan_mid_time_ns(s);
}

void LegTracker::predict_to(std::int64_t time_ns) noexcept {
  const TrackingConfig& k = config_.tracking;
  if (time_ns <= filter_time_ns_) return;
  if (odom_ok_) advance_base(time_ns);
  const double dt = std::min(static_cast<double>(time_ns - filter_time_ns_) * kNs, k.max_dt_s);
  filter_time_ns_ = time_ns;
  for (int side = 0; side < 2; ++side) {
    Track& t = tracks_[side];
    if (t.state == LegState::kLost) continue;
    const double decay = t.hidden_last_step && k.occluded_velocity_decay_s > 0.0
                             ? std::exp(-dt / k.occluded_velocity_decay_s)
                             : 1.0;
    double accel = k.acceleration_sigma + k.acceleration_sigma_per_speed * t.kf.velocity().norm();
    if (k.acceleration_sigma_max > k.acceleration_sigma) {
      // Manoeuvre: innovations larger than the filter expects (a foot starting or ending a
      // swing) raise the process noise towards acceleration_sigma_max; a consistent filter
      // (NIS ~ 2, a standing or steadily moving foot) keeps the low one.
      const double m = std::clamp((t.nis - 2.0) / k.maneuver_nis_span, 0.0, 1.0);
      accel += (k.acceleration_sigma_max - k.acceleration_sigma) * m;
    }
    t.kf.predict(dt, accel, decay);
    if (k.velocity_jerk_sigma > 0.0) {
      t.ca.predict(dt, k.velocity_jerk_sigma, decay);
      chain_ca_predict(side, dt, decay);
    }
    if (odom_ok_ && t.world_ok) {
      t.world.predict(dt, imm_, decay);
      chain_world_predict(side, dt, decay);
    }
  }
}

void LegTracker::associate(std::size_t begin, std::size_t end) noexcept {
  match_ = {-1, -1};
  const TrackingConfig& k = config_.tracking;
  double cost[2][kMaxCandidates];
  bool ok[2][kMaxCandidates];
  // The gate's innovation covariance has a floor (gate_sigma_floor): a confident track that
  // lags a fast swing by a few centimetres still takes its leg.
  const double floor2 = k.gate_sigma_floor * k.gate_sigma_floor;
  for (int s = 0; s < 2; ++s) {
    const Track& t = tracks_[s];
    for (std::size_t j = begin; j < end; ++j) ok[s][j] = false;
    if (t.state == LegState::kLost) continue;
    for (std::size_t j = begin; j < end; ++j) {
      const LegCandidate& c = candidates_[j];
      const double sigma = std::sqrt(c.sigma * c.sigma + floor2);
      const double d2 = t.kf.mahalanobis2(c.centre, sigma);
      if (d2 <= k.gate_chi2 && (c.centre - t.kf.position()).norm() <= k.gate_distance) {
        ok[s][j] = true;
        cost[s][j] = d2 - k.gate_chi2;  // against leaving the track without a detection
      }
    }
  }
  const bool la = tracks_[0].state != LegState::kLost, ra = tracks_[1].state != LegState::kLost;
  // A candidate nearer to the other leg's prediction is not given to this leg while the
  // other one goes without, nor while this leg is coming back from being hidden and the other
  // is seen (a hidden leg's grown covariance must not steal its neighbour's detection).
  const auto nearer_other = [&](int s, std::size_t j) noexcept {
    const int o = 1 - s;
    if (tracks_[o].state == LegState::kLost) return false;
    return (candidates_[j].centre - tracks_[o].kf.position()).norm() <
           (candidates_[j].centre - tracks_[s].kf.position()).norm();
  };
  const auto steals = [&](int s, std::size_t j) noexcept {
    return tracks_[s].hidden_last_step && !tracks_[1 - s].hidden_last_step && nearer_other(s, j);
  };
  double best = 0.0;  // both without a detection
  for (std::size_t j = begin; j < end; ++j) {
    if (la && ok[0][j] && !nearer_other(0, j) && cost[0][j] < best) {
      best = cost[0][j];
      match_ = {static_cast<int>(j), -1};
    }
    if (ra && ok[1][j] && !nearer_other(1, j) && cost[1][j] < best) {
      best = cost[1][j];
      match_ = {-1, static_cast<int>(j)};
    }
  }
  if (la && ra) {
    for (std::size_t j = begin; j < end; ++j) {
      if (!ok[0][j] || steals(0, j)) continue;
      for (std::size_t m = begin; m < end; ++m) {
        if (m == j || !ok[1][m] || steals(1, m)) continue;
        // Two legs: not farther apart than one person's, not overlapping.
        const double sep = (candidates_[j].centre - candidates_[m].centre).norm();
        if (sep > k.max_leg_separation || sep < 1.4 * config_.legs.radius) continue;
        const double c = cost[0][j] + cost[1][m];
        if (c < best) {
          best = c;
          match_ = {static_cast<int>(j), static_cast<int>(m)};
        }
      }
    }
  }
}

LegState LegTracker::classify_unseen(const Track& t, const ScanInput* scans,
                                     std::size_t count) const noexcept {
  const Eigen::Vector2d p = t.kf.position();
  const double r0 = config_.legs.radius;
  const auto max_age_ns = static_cast<std::int64_t>(config_.tracking.max_scan_age_s * 1e9);
  bool any_scan = false, in_view = false;
  for (std::size_t i = 0; i < count; ++i) {
    const ScanInput& s = scans[i];
    if (s.sensor >= projector_.mounts().size() || s.count == 0 || s.angle_increment == 0.0 ||
        last_time_ns_ - scan_mid_time_ns(s) > max_age_ns) {
      continue;
    }
    any_scan = true;
    const Eigen::Vector2d q = projector_.mounts()[s.sensor].to_sensor(p);
    const double dist = q.norm();
    if (dist < r0) continue;
    const double fi = (std::atan2(q.y(), q.x()) - s.angle_min) / s.angle_increment;
    if (!(fi >= 0.0 && fi <= static_cast<double>(s.count - 1))) continue;
    in_view = true;
    const int w = std::clamp(static_cast<int>(std::asin(std::min(1.0, r0 / dist)) /
                                              std::abs(s.angle_increment)),
                             1, 60);
    const int c = static_cast<int>(std::lround(fi));
    int total = 0, front = 0, near = 0;
    for (int k = std::max(0, c - w); k <= std::min(static_cast<int>(s.count) - 1, c + w); ++k) {
      ++total;
      const double r = s.ranges[k];
      if (!(r >= s.range_min)) continue;  // no return: free beyond
      if (r < dist - 1.2 * r0) {
        ++front;
      } else if (r < dist + r0) {
        ++near;
      }
    }
    // Something in front of it, or something where it should be that the detector did not
    // resolve (merged with the other leg): it is probably there, hidden.
    if (total > 0 && (2 * front > total || 3 * near > total || 2 * (front + near) > total)) {
      return LegState::kOccluded;
    }
  }
  if (!any_scan) return LegState::kOccluded;  // no data this step: no evidence either way
  (void)in_view;
  return LegState::kMissing;
}

void LegTracker::drop(Side side, const char* why) noexcept {
  Track& t = tracks_[side];
  if (t.state == LegState::kLost) return;
  const Eigen::Vector2d p = t.kf.position();
  set_reason(loss_reason_, "%s leg lost: %s (last at x=%.2f y=%.2f m)", side_name(side), why, p.x(),
             p.y());
  t.state = LegState::kLost;
  t.confidence = 0.0;
  ++out_.track_losses;
}

void LegTracker::start_track(Side side, const LegCandidate& c, std::int64_t time_ns) noexcept {
  Track& t = tracks_[side];
  t.kf.reset(c.centre, std::max(c.sigma, config_.tracking.measurement_sigma),
             config_.tracking.initial_velocity_sigma);
  t.ca.reset(c.centre, std::max(c.sigma, config_.tracking.measurement_sigma),
             config_.tracking.initial_velocity_sigma, kInitialAccelerationSigma);
  t.state = LegState::kTracked;
  t.confidence = config_.tracking.initial_confidence;
  t.last_seen_ns = time_ns;
  t.hidden_last_step = false;
  t.nis = 2.0;
  t.world_ok = false;
  t.world_updates = 0;
  ++out_.acquisitions;
  chain_ca_start(side);
}

void LegTracker::acquire(std::int64_t time_ns) noexcept {
  const TrackingConfig& k = config_.tracking;
  const bool la = tracks_[0].state != LegState::kLost, ra = tracks_[1].state != LegState::kLost;
  if (la && ra) return;
  if (!la && !ra) {
    int bj = -1, bm = -1;
    double best = 1e300;
    for (std::size_t j = 0; j < n_candidates_; ++j) {
      if (used_[j]) continue;
      for (std::size_t m = j + 1; m < n_candidates_; ++m) {
        if (used_[m]) continue;
        const double sep = (candidates_[j].centre - candidates_[m].centre).norm();
        if (sep < k.init_min_separation || sep > k.init_max_separation) continue;
        const Eigen::Vector2d mid = 0.5 * (candidates_[j].centre + candidates_[m].centre);
        const double d = (mid - k.expected_partner).norm();
        if (d > k.init_max_distance || d >= best) continue;
        best = d;
        bj = static_cast<int>(j);
        bm = static_cast<int>(m);
      }
    }
    if (bj < 0) return;
    const LegCandidate& a = candidates_[static_cast<std::size_t>(bj)];
    const LegCandidate& b = candidates_[static_cast<std::size_t>(bm)];
    const bool a_lower = a.centre.y() < b.centre.y();
    const bool a_left = k.left_negative_y ? a_lower : !a_lower;
    start_track(kLeft, a_left ? a : b, time_ns);
    start_track(kRight, a_left ? b : a, time_ns);
    used_[static_cast<std::size_t>(bj)] = used_[static_cast<std::size_t>(bm)] = true;
    return;
  }
  // One leg lost: the unused candidate nearest to where it was, at a plausible distance from
  // the other leg.
  const Side lost = la ? kRight : kLeft;
  const Eigen::Vector2d other = tracks_[lost == kLeft ? kRight : kLeft].kf.position();
  const Eigen::Vector2d last = tracks_[lost].kf.position();
  int bj = -1;
  double best = 1e300;
  for (std::size_t j = 0; j < n_candidates_; ++j) {
    if (used_[j]) continue;
    const double sep = (candidates_[j].centre - other).norm();
    if (sep < k.init_min_separation || sep > k.init_max_separation) continue;
    const double d = (candidates_[j].centre - last).norm();
    if (d < best) {
      best = d;
      bj = static_cast<int>(j);
    }
  }
  if (bj < 0) return;
  start_track(lost, candidates_[static_cast<std::size_t>(bj)], time_ns);
  used_[static_cast<std::size_t>(bj)] = true;
}

const LegTrackerOutput& LegTracker::step(std::int64_t time_ns, const ScanInput* scans,
                                         std::size_t count, const BaseTwist* odometry) noexcept {
  const TrackingConfig& k = config_.tracking;
  if (!started_) {
    started_ = true;
    last_time_ns_ = last_scan_ns_ = filter_time_ns_ = time_ns;
  }
  if (time_ns < last_time_ns_) time_ns = last_time_ns_;
  // Odometry: with a valid twist the base pose is integrated from the filters' time on (the
  // odometry frame starts wherever the base is when it (re)starts); without one the world
  // filters stop and are restarted from the base-frame ones when it comes back.
  out_.odometry = check_odometry(time_ns, odometry);
  if (out_.odometry == OdometryStatus::kUsed) {
    if (!odom_ok_) {
      base_time_ns_ = filter_time_ns_;
      for (Track& t : tracks_) t.world_ok = false;
    }
    odom_ok_ = true;
    twist_ = *odometry;
  } else {
    odom_ok_ = false;
    for (Track& t : tracks_) t.world_ok = false;
  }
  const double dt = std::min(static_cast<double>(time_ns - last_time_ns_) * kNs, k.max_dt_s);
  last_time_ns_ = time_ns;
  out_.scans_used = out_.scans_stale = 0;
  n_points_ = n_segments_ = n_candidates_ = 0;
  seen_ = {false, false};
  detected_ = {false, false};

  // The usable scans in the order they saw the partner.
  constexpr std::size_t kMaxScans = 16;
  std::array<std::size_t, kMaxScans> order{};
  std::array<std::int64_t, kMaxScans> when{};
  std::size_t n = 0;
  const auto max_age_ns = static_cast<std::int64_t>(k.max_scan_age_s * 1e9);
  for (std::size_t i = 0; i < count; ++i) {
    const ScanInput& s = scans[i];
    if (n == kMaxScans || s.sensor >= projector_.mounts().size() ||
        time_ns - scan_mid_time_ns(s) > max_age_ns) {
      ++out_.scans_stale;
      continue;
    }
    // Not clamped to time_ns: a scan's beam may pass the partner after the time asked for;
    // the output is then stamped at that later time.
    const std::int64_t t = std::max(scan_time(s), filter_time_ns_);
    std::size_t at = n++;
    while (at > 0 && when[at - 1] > t) {
      order[at] = order[at - 1];
      when[at] = when[at - 1];
      --at;
    }
    order[at] = i;
    when[at] = t;
  }

  for (std::size_t o = 0; o < n; ++o) {
    const ScanInput& s = scans[order[o]];
    ++out_.scans_used;
    last_scan_ns_ = std::max(last_scan_ns_, std::min(time_ns, scan_mid_time_ns(s)));
    predict_to(when[o]);
    const std::size_t p0 = n_points_, c0 = n_candidates_;
    detect(s);
    associate(c0, n_candidates_);
    for (int side = 0; side < 2; ++side) {
      if (match_[side] < 0) continue;
      const LegCandidate& c = candidates_[static_cast<std::size_t>(match_[side])];
      Track& tr = tracks_[side];
      const double nis = tr.kf.mahalanobis2(c.centre, c.sigma);
      tr.nis += k.maneuver_gain * (std::min(nis, 100.0) - tr.nis);
      tr.kf.update(c.centre, c.sigma);
      if (k.velocity_jerk_sigma > 0.0) {
        tr.ca.update(c.centre, c.sigma);
        chain_ca_update(side);
      }
      update_world(tr, c.centre, c.sigma);
      used_[static_cast<std::size_t>(match_[side])] = true;
      seen_[side] = detected_[side] = true;
    }
    // Guided fit of a leg without a detection in this scan.
    for (int side = 0; side < 2; ++side) {
      Track& t = tracks_[side];
      if (t.state == LegState::kLost || match_[side] >= 0) continue;
      const Track& other = tracks_[1 - side];
      const Eigen::Vector2d op = other.kf.position();
      LegCandidate c;
      if (!detector_.fit_near(points_.data() + p0, n_points_ - p0, t.kf.position(),
                              other.state != LegState::kLost ? &op : nullptr, k.guided_margin,
                              k.guided_min_points, c)) {
        continue;
      }
      const double sigma = std::max(c.sigma, k.guided_sigma);
      if (t.kf.mahalanobis2(c.centre, sigma) <= k.gate_chi2 &&
          (c.centre - t.kf.position()).norm() <= k.gate_distance) {
        t.kf.update(c.centre, sigma);
        if (k.velocity_jerk_sigma > 0.0) {
          t.ca.update(c.centre, sigma);
          chain_ca_update(side);
        }
        update_world(t, c.centre, sigma);
        seen_[side] = true;
      }
    }
  }
  predict_to(time_ns);
  time_ns = std::max(time_ns, filter_time_ns_);
  last_time_ns_ = time_ns;
  out_.points = static_cast<std::uint32_t>(n_points_);
  out_.segments = static_cast<std::uint32_t>(n_segments_);
  out_.candidates = static_cast<std::uint32_t>(n_candidates_);

  for (int s = 0; s < 2; ++s) {
    Track& t = tracks_[s];
    if (t.state == LegState::kLost) continue;
    if (seen_[s]) {
      t.state = detected_[s] ? LegState::kTracked : LegState::kGuided;
      t.confidence += k.confidence_gain * (1.0 - t.confidence);
      t.last_seen_ns = time_ns;
      t.hidden_last_step = false;
      continue;
    }
    const Track& o = tracks_[1 - s];
    const Eigen::Vector2d other = o.kf.position();
    t.state = classify_unseen(t, scans, count);
    const double tau = t.state == LegState::kOccluded ? k.occluded_decay_s : k.missing_decay_s;
    t.confidence *= std::exp(-dt / tau);
    t.hidden_last_step = true;
    const double unseen = static_cast<double>(time_ns - t.last_seen_ns) * kNs;
    const Eigen::Vector2d p = t.kf.position();
    char why[96];
    if (!area_.contains(p)) {
      std::snprintf(why, sizeof why, "left the dance area");
      drop(static_cast<Side>(s), why);
    } else if (t.state == LegState::kOccluded && unseen > k.max_occluded_s) {
      std::snprintf(why, sizeof why, "hidden for %.2f s", unseen);
      drop(static_cast<Side>(s), why);
    } else if (t.state == LegState::kMissing && unseen > k.max_missing_s) {
      std::snprintf(why, sizeof why, "not seen for %.2f s although in view", unseen);
      drop(static_cast<Side>(s), why);
    } else if (t.kf.position_sigma() > k.max_position_sigma) {
      std::snprintf(why, sizeof why, "position uncertainty %.2f m", t.kf.position_sigma());
      drop(static_cast<Side>(s), why);
    } else if (o.state != LegState::kLost && (p - other).norm() > k.max_leg_separation + 0.2) {
      std::snprintf(why, sizeof why, "%.2f m from the other leg", (p - other).norm());
      drop(static_cast<Side>(s), why);
    }
  }
  if (static_cast<double>(time_ns - last_scan_ns_) * kNs > k.no_scan_timeout_s) {
    char why[96];
    std::snprintf(why, sizeof why, "no laser scans for %.2f s",
                  static_cast<double>(time_ns - last_scan_ns_) * kNs);
    drop(kLeft, why);
    drop(kRight, why);
  }
  acquire(time_ns);
  fill_output(time_ns);
  publish();
  return pub_;
}

void LegTracker::fill_output(std::int64_t time_ns) noexcept {
  out_.stamp_ns = time_ns;
  LegEstimate* est[2] = {&out_.left, &out_.right};
  for (int s = 0; s < 2; ++s) {
    const Track& t = tracks_[s];
    LegEstimate& e = *est[s];
    e.state = t.state;
    if (t.state == LegState::kLost) {
      e.confidence = 0.0;
      continue;  // keep the last position and velocity (finite) for the message
    }
    e.position = t.kf.position();
    e.velocity = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.velocity() : t.kf.velocity();
    if (odom_ok_ && t.world_ok && t.world_updates >= config_.odometry.warmup_updates) {
      // Back into the base frame: r_b = R^T (p_w - b), v_b = R^T v_w - v_base - w x r_b.
      const Eigen::Rotation2Dd Rt(-base_.heading());
      const Eigen::Vector2d rb = Rt * (t.world.position() - Eigen::Vector2d(base_.x(), base_.y()));
      e.position = rb;
      e.velocity = Rt * t.world.velocity() -
                   Eigen::Vector2d(twist_.vx - twist_.wz * rb.y(), twist_.vy + twist_.wz * rb.x());
    }
    e.covariance = t.kf.position_covariance();
    e.confidence = std::clamp(t.confidence, 0.0, 1.0);
    e.unseen_s = static_cast<double>(time_ns - t.last_seen_ns) * kNs;
  }
  const bool la = out_.left.active(), ra = out_.right.active();
  if (la && ra) {
    out_.partner_position = 0.5 * (out_.left.position + out_.right.position);
    out_.partner_velocity = 0.5 * (out_.left.velocity + out_.right.velocity);
    out_.confidence = std::sqrt(out_.left.confidence * out_.right.confidence);
    const bool both_seen = out_.left.visible() && out_.right.visible();
    out_.status = both_seen ? TrackerStatus::kTracking : TrackerStatus::kPredicting;
  } else {
    out_.confidence = 0.0;
    out_.status = (la || ra) ? TrackerStatus::kDegraded : TrackerStatus::kSearching;
  }
  switch (out_.status) {
    case TrackerStatus::kTracking:
      out_.reason[0] = 0;
      loss_reason_[0] = 0;
      break;
    case TrackerStatus::kPredicting: {
      const int s = out_.left.visible() ? 1 : 0;
      const LegEstimate& e = *est[s];
      set_reason(out_.reason, "%s leg %s for %.2f s, predicted", side_name(s),
                 e.state == LegState::kOccluded ? "hidden" : "not seen", e.unseen_s);
      break;
    }
    case TrackerStatus::kDegraded:
    case TrackerStatus::kSearching:
      if (loss_reason_[0] != 0) {
        std::snprintf(out_.reason, sizeof out_.reason, "%s", loss_reason_);
      } else {
        set_reason(out_.reason, "searching for the partner's legs near x=%.2f y=%.2f m",
                   config_.tracking.expected_partner.x(), config_.tracking.expected_partner.y());
      }
      break;
  }
}

}  // namespace dtr::leg_tracker
