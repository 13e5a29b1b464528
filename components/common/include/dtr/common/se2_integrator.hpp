#pragma once
// A planar pose (x, y, heading) integrated from body twists: the exact SE(2) exponential of
// a twist (vx, vy in the body frame, wz) held constant over each increment. The one
// integrator of the base's odometry: the controller's (components/admittance Odometry, from
// the wheels' position increments) and the leg tracker's (its odometry frame, from the
// wheels' speeds). noexcept, allocation-free, no DDS.
#include <array>

namespace dtr {

class Se2Integrator {
 public:
  // [x, y, heading] (m, m, rad; the heading unwrapped).
  using Pose = std::array<double, 3>;

  // `pose` moved by the twist (vx, vy, wz) held for dt: the body displacement
  // [sin(a)/a, -(1 - cos a)/a; (1 - cos a)/a, sin(a)/a] (vx, vy) dt with a = wz dt (its
  // series below |a| = 1e-9) rotated by the heading, and the heading advanced by a.
  static Pose integrate(const Pose& pose, double vx, double vy, double wz, double dt) noexcept;

  Se2Integrator() noexcept = default;
  explicit Se2Integrator(const Pose& pose) noexcept : pose_(pose) {}

  void reset(const Pose& pose = {0.0, 0.0, 0.0}) noexcept { pose_ = pose; }
  void advance(double vx, double vy, double wz, double dt) noexcept {
    pose_ = integrate(pose_, vx, vy, wz, dt);
  }
  // A point of the body frame in the frame the pose is in.
  std::array<double, 2> to_world(double bx, double by) const noexcept;

  const Pose& pose() const noexcept { return pose_; }
  double x() const noexcept { return pose_[0]; }
  double y() const noexcept { return pose_[1]; }
  double heading() const noexcept { return pose_[2]; }

 private:
  Pose pose_{0.0, 0.0, 0.0};
};

}  // namespace dtr
