#include "dtr/leg_tracker/circle_fit.hpp"

#include <Eigen/LU>
#include <cmath>

namespace dtr::leg_tracker {

CircleFit fit_circle(const Eigen::Vector2d* p, std::size_t n, const Eigen::Vector2d& initial_centre,
                     double r0, double point_sigma, double radius_sigma, int iterations) noexcept {
  CircleFit f;
  if (n < 3) return f;
  Eigen::Vector3d x(initial_centre.x(), initial_centre.y(), r0);
  const double w_prior = radius_sigma > 0.0 ? point_sigma / radius_sigma : 0.0;  // prior weight
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d d = p[i] - x.head<2>();
      const double dist = d.norm();
      if (dist < 1e-9) continue;
      const double e = dist - x(2);
      const Eigen::Vector3d J(-d.x() / dist, -d.y() / dist, -1.0);
      A += J * J.transpose();
      b -= J * e;
    }
    // Prior residual w (r - r0), Jacobian (0, 0, w).
    A(2, 2) += w_prior * w_prior;
    b(2) -= w_prior * w_prior * (x(2) - r0);
    const double det = A.determinant();
    if (!(std::abs(det) > 1e-18)) return f;
    const Eigen::Vector3d step = A.inverse() * b;
    x += step;
    if (!x.allFinite()) return f;
    if (step.head<2>().norm() < 1e-6 && std::abs(step(2)) < 1e-6) break;
  }
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (p[i] - x.head<2>()).norm() - x(2);
    ss += e * e;
  }
  f.centre = x.head<2>();
  f.radius = x(2);
  f.rms = std::sqrt(ss / static_cast<double>(n));
  f.ok = std::isfinite(f.rms) && f.radius > 0.0;
  return f;
}

CircleFit fit_circle_rays(const Eigen::Vector2d* p, const double* ranges, std::size_t n,
                          const Eigen::Vector2d& o, const Eigen::Vector2d& initial_centre,
                          double initial_radius, double r0, double point_sigma,
                          double radius_sigma, double outlier, int iterations) noexcept {
  CircleFit f;
  if (n < 3) return f;
  Eigen::Vector3d x(initial_centre.x(), initial_centre.y(), initial_radius);
  const double w_prior = radius_sigma > 0.0 ? point_sigma / radius_sigma : 0.0;
  // Predicted range and its gradient for ray i (the square root floored near the
  // silhouette, where it has no derivative).
  const auto predict = [&](std::size_t i, const Eigen::Vector3d& s, Eigen::Vector3d* J) noexcept {
    const Eigen::Vector2d d = (p[i] - o) / ranges[i];
    const Eigen::Vector2d v = s.head<2>() - o;
    const double R = s(2);
    const double b = d.dot(v);
    const double q = R * R - v.squaredNorm() + b * b;
    const double floor = 0.15 * std::max(R, 1e-3);
    const double sq = std::sqrt(std::max(q, floor * floor));
    if (J) {
      if (q > floor * floor) {
        const Eigen::Vector2d g = d + (v - b * d) / sq;
        *J = Eigen::Vector3d(g.x(), g.y(), -R / sq);
      } else {
        *J = Eigen::Vector3d(d.x(), d.y(), -0.15);
      }
    }
    return b - sq;
  };
  const double limit = outlier > 0.0 ? outlier : 1e300;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Vector3d J;
      const double e = ranges[i] - predict(i, x, &J);
      if (it >= 2 && std::abs(e) > limit) continue;
      A += J * J.transpose();
      g += J * e;
    }
    A(2, 2) += w_prior * w_prior;
    g(2) -= w_prior * w_prior * (x(2) - r0);
    if (!(std::abs(A.determinant()) > 1e-18)) return f;
    const Eigen::Vector3d step = A.inverse() * g;
    x += step;
    if (!x.allFinite() || x(2) <= 0.0) return f;
    if (step.head<2>().norm() < 1e-6 && std::abs(step(2)) < 1e-6) break;
  }
  double ss = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = ranges[i] - predict(i, x, nullptr);
    if (std::abs(e) > limit) continue;
    ss += e * e;
    ++k;
  }
  if (k < 3) return f;
  f.centre = x.head<2>();
  f.radius = x(2);
  f.rms = std::sqrt(ss / static_cast<double>(k));
  f.ok = std::isfinite(f.rms);
  return f;
}

double line_fit_rms(const Eigen::Vector2d* p, std::size_t n) noexcept {
  if (n < 2) return 0.0;
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += p[i];
  m /= static_cast<double>(n);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = p[i] - m;
    sxx += d.x() * d.x();
    syy += d.y() * d.y();
    sxy += d.x() * d.y();
  }
  // The residuals to the principal axis (the eigenvector of the larger eigenvalue of the
  // scatter matrix, well conditioned), summed directly. The smallest eigenvalue itself,
  // tr/2 - sqrt(tr^2/4 - det), cancels to about eps * tr: its square root would put a floor
  // of ~1e-8 m under the residual of points exactly on a line.
  const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const Eigen::Vector2d normal(-std::sin(theta), std::cos(theta));
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (p[i] - m).dot(normal);
    ss += e * e;
  }
  return std::sqrt(ss / static_cast<double>(n));
}

}  // namespace dtr::leg_tracker
