#include "dtr/admittance/odometry.hpp"

#include <cmath>

namespace dtr::admittance {

void Odometry::update(const Axes& q) noexcept {
  if (!started_) {
    started_ = true;
    last_ = q;
    return;
  }
  Axes d{};
  for (std::size_t i = 0; i < 3; ++i) {
    double delta = q[i] - last_[i];
    // Tolerate a drive that reports its angle modulo 2 pi.
    if (delta > M_PI) delta -= 2.0 * M_PI;
    if (delta < -M_PI) delta += 2.0 * M_PI;
    d[i] = delta;
  }
  last_ = q;
  const Axes twist = kin_.from_drives(d);  // base displacement in body coordinates (dt = 1)
  pose_ = Se2Integrator::integrate(pose_, twist[0], twist[1], twist[2], 1.0);
}

}  // namespace dtr::admittance
