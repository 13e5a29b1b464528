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

const char* side_name(int s) noexcept { return s == 0 ? "left" : "right"; }

LegImmParams imm_params(const OdometryConfig& o) noexcept {
  LegImmParams p;
  p.stance_sigma = o.stance_sigma;
  p.swing_jerk_sigma = o.swing_jerk_sigma;
  p.mean_stance_s = o.mean_stance_s;
  p.mean_swing_s = o.mean_swing_s;
  return p;
}

void set_reason(char* buf, const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3)));
void set_reason(char* buf, const char* fmt, ...) noexcept {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof LegTrackerOutput::reason, fmt, ap);
  va_end(ap);
}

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
      detector_(config, mounts, max_points_per_scan),
      association_(config),
      odometry_(config.odometry, config.tracking.max_dt_s),
      imm_(imm_params(config.odometry)),
      publisher_(config, imm_) {
  if (mounts.empty()) throw std::invalid_argument("leg tracker: no sensors");
  points_.resize(mounts.size() * max_points_per_scan);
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
  odometry_.reset();
  publisher_.reset();
}

const LegTrackerOutput& LegTracker::step(std::int64_t time_ns, const ScanInput* scans,
                                         std::size_t count, const BaseTwist* odometry) noexcept {
  const TrackingConfig& k = config_.tracking;
  if (!started_) {
    started_ = true;
    last_time_ns_ = last_scan_ns_ = filter_time_ns_ = time_ns;
  }
  if (time_ns < last_time_ns_) time_ns = last_time_ns_;
  begin_odometry(time_ns, odometry);
  const double dt = std::min(static_cast<double>(time_ns - last_time_ns_) * kNs, k.max_dt_s);
  last_time_ns_ = time_ns;
  out_.scans_used = out_.scans_stale = 0;
  n_points_ = n_segments_ = n_candidates_ = 0;
  seen_ = {false, false};
  detected_ = {false, false};

  ScanOrder order;
  order_scans(time_ns, scans, count, order);
  for (std::size_t o = 0; o < order.n; ++o) process_scan(scans[order.index[o]], order.when[o], time_ns);
  predict_to(time_ns);
  time_ns = std::max(time_ns, filter_time_ns_);
  last_time_ns_ = time_ns;
  out_.points = static_cast<std::uint32_t>(n_points_);
  out_.segments = static_cast<std::uint32_t>(n_segments_);
  out_.candidates = static_cast<std::uint32_t>(n_candidates_);

  update_unseen(time_ns, dt, scans, count);
  if (static_cast<double>(time_ns - last_scan_ns_) * kNs > k.no_scan_timeout_s) {
    char why[96];
    std::snprintf(why, sizeof why, "no laser scans for %.2f s",
                  static_cast<double>(time_ns - last_scan_ns_) * kNs);
    drop(kLeft, why);
    drop(kRight, why);
  }
  acquire(time_ns);
  fill_output(time_ns);
  return publisher_.publish(out_);
}

void LegTracker::begin_odometry(std::int64_t time_ns, const BaseTwist* odometry) noexcept {
  // With a valid twist the base pose is integrated from the filters' time on (the odometry
  // frame starts wherever the base is when it (re)starts); without one the world filters
  // stop and are restarted from the base-frame ones when it comes back.
  out_.odometry = odometry_.check(time_ns, odometry);
  if (odometry_.begin_step(out_.odometry, odometry, filter_time_ns_)) {
    for (Track& t : tracks_) t.world_ok = false;
  }
}

void LegTracker::order_scans(std::int64_t time_ns, const ScanInput* scans, std::size_t count,
                             ScanOrder& order) noexcept {
  const TrackingConfig& k = config_.tracking;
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
    while (at > 0 && order.when[at - 1] > t) {
      order.index[at] = order.index[at - 1];
      order.when[at] = order.when[at - 1];
      --at;
    }
    order.index[at] = i;
    order.when[at] = t;
  }
  order.n = n;
}

void LegTracker::process_scan(const ScanInput& s, std::int64_t when_ns, std::int64_t time_ns) noexcept {
  const TrackingConfig& k = config_.tracking;
  ++out_.scans_used;
  last_scan_ns_ = std::max(last_scan_ns_, std::min(time_ns, scan_mid_time_ns(s)));
  predict_to(when_ns);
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
      publisher_.ca_update(side, tr.ca);
    }
    update_world(tr, c.centre, c.sigma);
    used_[static_cast<std::size_t>(match_[side])] = true;
    seen_[side] = detected_[side] = true;
  }
  // Guided fit of a leg without a detection in this scan.
  for (int side = 0; side < 2; ++side) guided_fit(side, p0);
}

void LegTracker::guided_fit(int side, std::size_t p0) noexcept {
  const TrackingConfig& k = config_.tracking;
  Track& t = tracks_[side];
  if (t.state == LegState::kLost || match_[side] >= 0) return;
  const Track& other = tracks_[1 - side];
  const Eigen::Vector2d op = other.kf.position();
  LegCandidate c;
  if (!detector_.fit_near(points_.data() + p0, n_points_ - p0, t.kf.position(),
                          other.state != LegState::kLost ? &op : nullptr, k.guided_margin,
                          k.guided_min_points, c)) {
    return;
  }
  const double sigma = std::max(c.sigma, k.guided_sigma);
  if (t.kf.mahalanobis2(c.centre, sigma) <= k.gate_chi2 &&
      (c.centre - t.kf.position()).norm() <= k.gate_distance) {
    t.kf.update(c.centre, sigma);
    if (k.velocity_jerk_sigma > 0.0) {
      t.ca.update(c.centre, sigma);
      publisher_.ca_update(side, t.ca);
    }
    update_world(t, c.centre, sigma);
    seen_[side] = true;
  }
}

void LegTracker::update_unseen(std::int64_t time_ns, double dt, const ScanInput* scans,
                               std::size_t count) noexcept {
  const TrackingConfig& k = config_.tracking;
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
    if (odometry_.ok() && t.world_ok && t.world_updates >= config_.odometry.warmup_updates) {
      // Back into the base frame: r_b = R^T (p_w - b), v_b = R^T v_w - v_base - w x r_b.
      odometry_.to_base(t.world.position(), t.world.velocity(), e.position, e.velocity);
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

void LegTracker::update_world(Track& t, const Eigen::Vector2d& z, double sigma) noexcept {
  if (!odometry_.ok()) return;
  if (!t.world_ok) {
    // Started from the base-frame CA filter (or the CV filter's state): position and
    // velocity into the odometry frame, v_w = R (v_b + w x r_b) + R v_base.
    const Eigen::Vector2d pb = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.position() : t.kf.position();
    const Eigen::Vector2d vb = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.velocity() : t.kf.velocity();
    const Eigen::Vector2d ab = config_.tracking.velocity_jerk_sigma > 0.0 ? t.ca.acceleration()
                                                                          : Eigen::Vector2d::Zero();
    LegImm::State x;
    x.row(0) = odometry_.to_world(pb).transpose();
    x.row(1) = odometry_.velocity_to_world(pb, vb).transpose();
    x.row(2) = odometry_.rotate_to_world(ab).transpose();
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
    publisher_.world_start(&t == &tracks_[0] ? 0 : 1, filter_time_ns_, t.world, odometry_);
  }
  t.world.update(odometry_.to_world(z), sigma);
  ++t.world_updates;
  publisher_.world_update(&t == &tracks_[0] ? 0 : 1, t.world, t.world_updates);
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
  if (odometry_.ok()) odometry_.advance(time_ns);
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
      publisher_.ca_predict(side, filter_time_ns_, dt, decay, t.ca);
    }
    if (odometry_.ok() && t.world_ok) {
      t.world.predict(dt, imm_, decay);
      publisher_.world_predict(side, filter_time_ns_, dt, decay, t.world, odometry_);
    }
  }
}

void LegTracker::associate(std::size_t begin, std::size_t end) noexcept {
  std::array<LegAssociation::Track, 2> view;
  for (int s = 0; s < 2; ++s) {
    view[s].kf = &tracks_[s].kf;
    view[s].active = tracks_[s].state != LegState::kLost;
    view[s].hidden_last_step = tracks_[s].hidden_last_step;
  }
  match_ = association_.associate(view, candidates_.data(), begin, end);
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
  publisher_.ca_start(side, filter_time_ns_, t.ca);
}

void LegTracker::acquire(std::int64_t time_ns) noexcept {
  const bool la = tracks_[0].state != LegState::kLost, ra = tracks_[1].state != LegState::kLost;
  if (la && ra) return;
  if (!la && !ra) {
    int left = -1, right = -1;
    if (!association_.find_pair(candidates_.data(), used_.data(), n_candidates_, left, right)) return;
    start_track(kLeft, candidates_[static_cast<std::size_t>(left)], time_ns);
    start_track(kRight, candidates_[static_cast<std::size_t>(right)], time_ns);
    used_[static_cast<std::size_t>(left)] = used_[static_cast<std::size_t>(right)] = true;
    return;
  }
  // One leg lost: the unused candidate nearest to where it was, at a plausible distance from
  // the other leg.
  const Side lost = la ? kRight : kLeft;
  const Eigen::Vector2d other = tracks_[lost == kLeft ? kRight : kLeft].kf.position();
  const Eigen::Vector2d last = tracks_[lost].kf.position();
  const int bj = association_.find_leg(candidates_.data(), used_.data(), n_candidates_, other, last);
  if (bj < 0) return;
  start_track(lost, candidates_[static_cast<std::size_t>(bj)], time_ns);
  used_[static_cast<std::size_t>(bj)] = true;
}

}  // namespace dtr::leg_tracker
