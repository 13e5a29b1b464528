#include "dtr/leg_tracker/leg_smoother.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace dtr::leg_tracker {

SmootherChain::SmootherChain(std::size_t capacity) : nodes_(capacity) {}

ChainNode& SmootherChain::push() noexcept {
  if (size_ == nodes_.size()) {
    head_ = (head_ + 1) % nodes_.size();
  } else {
    ++size_;
  }
  ChainNode& n = nodes_[index(size_ - 1)];
  n = ChainNode{};
  return n;
}

long SmootherChain::find(std::int64_t t_ns) const noexcept {
  for (std::size_t k = size_; k-- > 0;) {
    const std::int64_t t = at(k).t_ns;
    if (t == t_ns) return static_cast<long>(k);
    if (t < t_ns) break;
  }
  return -1;
}

void SmootherChain::smooth(std::size_t i, bool imm, const LegImmParams& p, LegImm::State xs[2],
                           double mus[2]) const noexcept {
  const ChainNode& last = at(size_ - 1);
  const int m0 = imm ? LegImm::kStance : LegImm::kSwing;
  for (int m = m0; m < 2; ++m) xs[m] = last.m[m].post;
  mus[0] = imm ? last.mu[0] : 0.0;
  mus[1] = imm ? last.mu[1] : 1.0;
  for (std::size_t k = size_ - 1; k > i; --k) {
    const ChainNode& n = at(k);      // predicted from node k - 1
    const ChainNode& b = at(k - 1);
    // Rauch-Tung-Striebel per model and axis: x_s(k-1) = x_from + C (x_s(k) - x_prior(k)),
    // C = P_from F' P_prior^-1 (for the IMM: from the mixed state the model was predicted from).
    for (int m = m0; m < 2; ++m) {
      LegImm::Matrix3 F = LegImm::Matrix3::Zero();
      if (m == LegImm::kStance) {
        F(0, 0) = 1.0;
      } else {
        const double dt = n.dt, d = n.decay;
        F = LegImm::Matrix3::Identity();
        F(0, 1) = dt * d;
        F(0, 2) = 0.5 * dt * dt * d;
        F(1, 1) = d;
        F(1, 2) = dt * d;
        F(2, 2) = d;
      }
      const ChainModel& c = n.m[m];
      LegImm::State x = c.from;
      for (int a = 0; a < 2; ++a) {
        const LegImm::Matrix3 C = c.Pfrom[a] * F.transpose() * c.Pprior[a].inverse();
        x.col(a) += C * (xs[m].col(a) - c.prior.col(a));
      }
      xs[m] = x;
    }
    if (imm) {
      // Kim's smoothed model probabilities: mu_s(k-1)_j = mu(k-1)_j sum_l pi_jl mu_s(k)_l /
      // mu_pred(k)_l, pi the switching over the prediction's dt (as LegImm::predict).
      const double p_ss = 1.0 - std::exp(-n.dt / p.mean_stance_s);
      const double p_ws = 1.0 - std::exp(-n.dt / p.mean_swing_s);
      const double pi[2][2] = {{1.0 - p_ss, p_ss}, {p_ws, 1.0 - p_ws}};
      double pred[2];
      for (int l = 0; l < 2; ++l) pred[l] = pi[0][l] * b.mu[0] + pi[1][l] * b.mu[1];
      double s[2];
      for (int j = 0; j < 2; ++j) {
        double r = 0.0;
        for (int l = 0; l < 2; ++l) r += pi[j][l] * mus[l] / std::max(pred[l], 1e-300);
        s[j] = b.mu[j] * r;
      }
      const double tot = s[0] + s[1];
      if (tot > 0.0 && std::isfinite(tot)) {
        mus[0] = std::clamp(s[0] / tot, 0.0, 1.0);
        mus[1] = 1.0 - mus[0];
      } else {
        mus[0] = b.mu[0];
        mus[1] = b.mu[1];
      }
    }
  }
}

}  // namespace dtr::leg_tracker
