#pragma once
// Fixed-lag smoothing (Rauch-Tung-Striebel) of the tracker's per-axis constant-acceleration
// chains: the base-frame LegKalmanCA and the odometry-frame LegImm (each model's own chain,
// with Kim's smoothed model probabilities). A chain records, per filter time, the state the
// filter was predicted from (the previous posterior; for the IMM the mixed state), the
// prediction and the posterior; smooth() runs the backward pass from the newest node to a
// given one. A ring of fixed capacity allocated at construction: nothing allocated after.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/leg_tracker/leg_kalman.hpp"

namespace dtr::leg_tracker {

struct ChainModel {
  LegImm::State from, prior, post;                 // rows p, v, a; columns x, y
  LegImm::Matrix3 Pfrom[2], Pprior[2], Ppost[2];   // per axis
};

struct ChainNode {
  std::int64_t t_ns = 0;
  double dt = 0.0;     // of the prediction from the previous node (0: the chain's first)
  double decay = 1.0;  // velocity decay of that prediction
  ChainModel m[2];     // [LegImm::kStance, LegImm::kSwing]; a CA chain uses kSwing only
  double mu[2] = {0.0, 1.0};  // model probabilities after this node's updates (IMM)
  int updates = 0;     // detections into the chain up to this node
  // World chains: the base pose in the odometry frame at t_ns and the twist in use.
  double base_x = 0.0, base_y = 0.0, base_yaw = 0.0;
  double vx = 0.0, vy = 0.0, wz = 0.0;
};

class SmootherChain {
 public:
  explicit SmootherChain(std::size_t capacity = 0);
  void clear() noexcept { head_ = size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  // A new newest node (default values; the oldest is dropped when full). Capacity > 0.
  ChainNode& push() noexcept;
  ChainNode& newest() noexcept { return nodes_[index(size_ - 1)]; }
  const ChainNode& at(std::size_t i) const noexcept { return nodes_[index(i)]; }  // 0: oldest
  // Index of the node at exactly t_ns, or -1.
  long find(std::int64_t t_ns) const noexcept;
  // The smoothed state at node i given every node up to the newest: per model (rows p, v, a)
  // and the model probabilities. `imm` false: a CA chain (kSwing only, mus = {0, 1}).
  void smooth(std::size_t i, bool imm, const LegImmParams& p, LegImm::State xs[2],
              double mus[2]) const noexcept;

 private:
  std::size_t index(std::size_t i) const noexcept { return (head_ + i) % nodes_.size(); }
  std::vector<ChainNode> nodes_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace dtr::leg_tracker
