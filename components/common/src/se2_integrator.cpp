#include "dtr/common/se2_integrator.hpp"

#include <cmath>

namespace dtr {

Se2Integrator::Pose Se2Integrator::integrate(const Pose& p, double vx, double vy, double wz,
                                             double dt) noexcept {
  // Body displacement over dt of a constant twist: [sin(a)/w, -(1-cos a)/w; ...] v dt.
  const double a = wz * dt;
  double s, c;
  if (std::abs(a) < 1e-9) {
    s = 1.0 - a * a / 6.0;
    c = a / 2.0;
  } else {
    s = std::sin(a) / a;
    c = (1.0 - std::cos(a)) / a;
  }
  const double dx = (s * vx - c * vy) * dt;
  const double dy = (c * vx + s * vy) * dt;
  const double cp = std::cos(p[2]);
  const double sp = std::sin(p[2]);
  return {p[0] + cp * dx - sp * dy, p[1] + sp * dx + cp * dy, p[2] + a};
}

std::array<double, 2> Se2Integrator::to_world(double bx, double by) const noexcept {
  const double c = std::cos(pose_[2]), s = std::sin(pose_[2]);
  return {pose_[0] + c * bx - s * by, pose_[1] + s * bx + c * by};
}

}  // namespace dtr
