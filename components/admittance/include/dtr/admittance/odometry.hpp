#pragma once
// Odometry from the joint states: the base pose (x, y, phi) in the frame of its first
// sample, integrated from wheel position increments (wheels_to_base, exact SE(2)
// exponential of the constant twist over each increment: dtr::Se2Integrator), and the
// joint positions q1..q4.
// noexcept, allocation-free.
#include <array>

#include "dtr/admittance/axes.hpp"
#include "dtr/admittance/motion_kinematics.hpp"
#include "dtr/common/se2_integrator.hpp"

namespace dtr::admittance {

class Odometry {
 public:
  explicit Odometry(const MotionKinematics& kin) noexcept : kin_(kin) {}
  void reset() noexcept { started_ = false; pose_ = {0.0, 0.0, 0.0}; }
  // Drive positions (wheel angles rad, q1 m, q2..q4 rad) in joint order.
  void update(const Axes& drive_position) noexcept;
  // [x, y, phi] (m, m, rad; phi unwrapped).
  const std::array<double, 3>& pose() const noexcept { return pose_; }
  bool started() const noexcept { return started_; }

 private:
  const MotionKinematics& kin_;
  bool started_ = false;
  Axes last_{};
  std::array<double, 3> pose_{0.0, 0.0, 0.0};
};

}  // namespace dtr::admittance
