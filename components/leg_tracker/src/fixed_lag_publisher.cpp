#include "dtr/leg_tracker/fixed_lag_publisher.hpp"

#include <cmath>

namespace dtr::leg_tracker {
namespace {

// Fixed-lag smoother: nodes per chain (a node per scan and step: ~3 per 25 ms step, so
// 96 cover 0.8 s, far beyond the 0.1 s lag allowed) and steps kept (32: 0.8 s at 40 Hz).
constexpr std::size_t kChainCapacity = 96;
constexpr std::size_t kStepCapacity = 32;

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

// The base pose and twist at the node's time (to publish it back in the base frame).
void set_base(ChainNode& n, const BaseOdometry& odometry) noexcept {
  n.base_x = odometry.base().x();
  n.base_y = odometry.base().y();
  n.base_yaw = odometry.base().heading();
  n.vx = odometry.twist().vx;
  n.vy = odometry.twist().vy;
  n.wz = odometry.twist().wz;
}

}  // namespace

FixedLagPublisher::FixedLagPublisher(const LegTrackerConfig& config, const LegImmParams& imm)
    : frame_(config.smoother.frame),
      warmup_updates_(config.odometry.warmup_updates),
      ca_enabled_(config.tracking.velocity_jerk_sigma > 0.0),
      imm_(imm) {
  lag_ns_ = static_cast<std::int64_t>(std::llround(config.smoother.lag_s * 1e9));
  if (lag_ns_ > 0) {
    for (int s = 0; s < 2; ++s) {
      ca_chain_[s] = SmootherChain(kChainCapacity);
      if (config.smoother.frame != SmootherFrame::kBase) world_chain_[s] = SmootherChain(kChainCapacity);
    }
    steps_.resize(kStepCapacity);
  }
}

void FixedLagPublisher::reset() noexcept {
  for (int s = 0; s < 2; ++s) {
    ca_chain_[s].clear();
    world_chain_[s].clear();
  }
  steps_head_ = steps_size_ = 0;
  pub_ = LegTrackerOutput{};
}

void FixedLagPublisher::ca_start(int side, std::int64_t t_ns, const LegKalmanCA& ca) noexcept {
  if (lag_ns_ <= 0 || !ca_enabled_) return;
  SmootherChain& c = ca_chain_[side];
  c.clear();
  ChainNode& n = c.push();
  n.t_ns = t_ns;
  ChainModel& m = n.m[LegImm::kSwing];
  m.from = m.prior = m.post = ca.state();
  for (int a = 0; a < 2; ++a) m.Pfrom[a] = m.Pprior[a] = m.Ppost[a] = ca.covariance();
}

void FixedLagPublisher::ca_predict(int side, std::int64_t t_ns, double dt, double decay,
                                   const LegKalmanCA& ca) noexcept {
  SmootherChain& c = ca_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  const ChainNode& b = c.newest();
  ChainNode& n = c.push();
  n.t_ns = t_ns;
  n.dt = dt;
  n.decay = decay;
  n.updates = b.updates;
  ChainModel& m = n.m[LegImm::kSwing];
  m.from = b.m[LegImm::kSwing].post;
  m.prior = m.post = ca.state();
  for (int a = 0; a < 2; ++a) {
    m.Pfrom[a] = b.m[LegImm::kSwing].Ppost[a];
    m.Pprior[a] = m.Ppost[a] = ca.covariance();
  }
}

void FixedLagPublisher::ca_update(int side, const LegKalmanCA& ca) noexcept {
  SmootherChain& c = ca_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  ChainNode& n = c.newest();
  ChainModel& m = n.m[LegImm::kSwing];
  m.post = ca.state();
  for (int a = 0; a < 2; ++a) m.Ppost[a] = ca.covariance();
  ++n.updates;
}

void FixedLagPublisher::world_start(int side, std::int64_t t_ns, const LegImm& world,
                                    const BaseOdometry& odometry) noexcept {
  if (lag_ns_ <= 0 || frame_ == SmootherFrame::kBase) return;
  SmootherChain& c = world_chain_[side];
  c.clear();
  ChainNode& n = c.push();
  n.t_ns = t_ns;
  world_node(n, world, false);
  for (int k = 0; k < 2; ++k) {  // the first node: nothing before it
    n.m[k].from = n.m[k].post;
    for (int a = 0; a < 2; ++a) n.m[k].Pfrom[a] = n.m[k].Ppost[a];
  }
  set_base(n, odometry);
}

void FixedLagPublisher::world_predict(int side, std::int64_t t_ns, double dt, double decay,
                                      const LegImm& world, const BaseOdometry& odometry) noexcept {
  SmootherChain& c = world_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  const int updates = c.newest().updates;
  ChainNode& n = c.push();
  n.t_ns = t_ns;
  n.dt = dt;
  n.decay = decay;
  n.updates = updates;
  world_node(n, world, false);
  set_base(n, odometry);
}

void FixedLagPublisher::world_update(int side, const LegImm& world, int updates) noexcept {
  SmootherChain& c = world_chain_[side];
  if (lag_ns_ <= 0 || c.size() == 0) return;
  ChainNode& n = c.newest();
  world_node(n, world, true);
  n.updates = updates;
}

void FixedLagPublisher::smooth_leg(int side, LegEstimate& e) const noexcept {
  if (!e.active()) return;
  const std::int64_t T = pub_.stamp_ns;
  const SmootherFrame frame = frame_;
  LegImm::State xs[2];
  double mus[2];
  // The odometry-frame IMM chains (frame odometry or both, the odometry used at T).
  bool world = false;
  Eigen::Vector2d pw_b, vw_b;
  if (frame != SmootherFrame::kBase && pub_.odometry == OdometryStatus::kUsed) {
    const SmootherChain& c = world_chain_[side];
    const long i = c.size() > 0 ? c.find(T) : -1;
    if (i >= 0 && c.at(static_cast<std::size_t>(i)).updates >= warmup_updates_) {
      const ChainNode& n = c.at(static_cast<std::size_t>(i));
      c.smooth(static_cast<std::size_t>(i), true, imm_, xs, mus);
      const Eigen::Vector2d pw = (mus[0] * xs[0].row(0) + mus[1] * xs[1].row(0)).transpose();
      const Eigen::Vector2d vw = (mus[0] * xs[0].row(1) + mus[1] * xs[1].row(1)).transpose();
      // Back into the base frame at T: r_b = R^T (p_w - b), v_b = R^T v_w - v_base - w x r_b.
      BaseOdometry::to_base(pw, vw, n.base_x, n.base_y, n.base_yaw, n.vx, n.vy, n.wz, pw_b, vw_b);
      world = true;
    }
  }
  // The base-frame CA chain (not with velocity_jerk_sigma 0: the CV filter's is published).
  bool base = false;
  Eigen::Vector2d pb, vb;
  if (frame != SmootherFrame::kOdometry || !world) {
    const SmootherChain& c = ca_chain_[side];
    const long i = c.size() > 0 ? c.find(T) : -1;
    if (i >= 0 && ca_enabled_) {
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

const LegTrackerOutput& FixedLagPublisher::publish(const LegTrackerOutput& newest) noexcept {
  if (lag_ns_ <= 0) {
    pub_ = newest;
    return pub_;
  }
  const std::size_t cap = steps_.size();
  if (steps_size_ == cap) {
    steps_head_ = (steps_head_ + 1) % cap;
  } else {
    ++steps_size_;
  }
  steps_[(steps_head_ + steps_size_ - 1) % cap] = newest;
  // The step nearest to lag before the newest (ties: the older one).
  const std::int64_t target = newest.stamp_ns - lag_ns_;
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
  pub_.scans_used = newest.scans_used;
  pub_.scans_stale = newest.scans_stale;
  pub_.points = newest.points;
  pub_.segments = newest.segments;
  pub_.candidates = newest.candidates;
  smooth_leg(0, pub_.left);
  smooth_leg(1, pub_.right);
  if (pub_.left.active() && pub_.right.active()) {
    pub_.partner_position = 0.5 * (pub_.left.position + pub_.right.position);
    pub_.partner_velocity = 0.5 * (pub_.left.velocity + pub_.right.velocity);
  }
  return pub_;
}

}  // namespace dtr::leg_tracker
