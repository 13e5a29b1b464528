#include "dtr/leg_tracker/leg_detector.hpp"

#include <algorithm>
#include <cmath>

namespace dtr::leg_tracker {

LegDetector::LegDetector(const LegTrackerConfig& config, std::vector<MountPose> mounts,
                         std::size_t max_points_per_scan)
    : seg_(config.segmentation),
      leg_(config.legs),
      measurement_sigma_(config.tracking.measurement_sigma),
      fit_sigma_(config.tracking.fit_sigma),
      mounts_(std::move(mounts)) {
  const std::size_t cap = std::max<std::size_t>(max_points_per_scan * std::max<std::size_t>(1, mounts_.size()), 16);
  scratch_.resize(cap);
  inliers_.resize(cap);
  smooth_.resize(cap);
  suffix_.resize(cap);
  ranges_.resize(cap);
}

std::size_t LegDetector::segment(const ScanPoint* pts, std::size_t n, double angle_increment,
                                 Segment* out, std::size_t cap) const noexcept {
  std::size_t count = 0;
  if (n == 0 || cap == 0) return 0;
  const double inc = std::abs(angle_increment);
  // Whether a and b are too far apart to be neighbours on one surface.
  const auto jump = [&](const ScanPoint& a, const ScanPoint& b) noexcept {
    const int gap = std::abs(static_cast<int>(b.index) - static_cast<int>(a.index)) - 1;
    if (gap > seg_.max_gap_points || a.sensor != b.sensor) return true;
    const double thresh = std::max(seg_.jump_distance, seg_.jump_angle_factor *
                                                           std::min(a.range, b.range) * inc *
                                                           static_cast<double>(gap + 1));
    return (b.p - a.p).norm() > thresh;
  };
  std::size_t begin = 0;
  std::size_t prev = 0;  // the last point on the surface (not a stray one)
  for (std::size_t k = 1; k <= n; ++k) {
    bool split = k == n;
    if (!split && jump(pts[prev], pts[k])) {
      // A single stray point (noise, a mixed pixel) does not split a surface: the points
      // on both sides of it are still neighbours. It stays in (the fit's outlier rejection
      // removes it) but the next point is compared with the one before it.
      const bool stray = k + 1 < n && !jump(pts[prev], pts[k + 1]) && k - 1 > begin;
      if (stray) continue;
      split = true;
    }
    if (split) {
      if (k - begin >= static_cast<std::size_t>(seg_.min_points)) {
        if (count == cap) return count;
        // An end is cut (not free) when the neighbouring ray, just beyond it, saw something
        // nearer.
        const auto cut = [&](const ScanPoint& edge, const ScanPoint& next) noexcept {
          const int gap = std::abs(static_cast<int>(next.index) - static_cast<int>(edge.index));
          return next.sensor == edge.sensor && gap <= seg_.max_gap_points + 1 &&
                 next.range < edge.range - seg_.jump_distance;
        };
        Segment sg{begin, k, pts[begin].sensor, true, true};
        if (begin > 0 && cut(pts[begin], pts[begin - 1])) sg.free_begin = false;
        if (k < n && cut(pts[k - 1], pts[k])) sg.free_end = false;
        out[count++] = sg;
      }
      begin = k;
    }
    prev = k;
  }
  return count;
}

bool LegDetector::fit_scratch(std::size_t n, const Eigen::Vector2d& o, double r0, double r_sigma,
                              LegCandidate& out, Rejection& why, bool check_shape) noexcept {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += scratch_[i];
  m /= static_cast<double>(n);
  Eigen::Vector2d u = m - o;
  const double dm = u.norm();
  if (dm < 1e-6) {
    why = Rejection::kFitFailed;
    return false;
  }
  u /= dm;
  // The centroid of a visible half circle lies 4 r / (3 pi) ~ 0.42 r in front of the centre
  // (of the arc points, uniformly spread in angle: 2 r / pi ~ 0.64 r).
  CircleFit f = fit_circle(scratch_.data(), n, m + 0.6 * r0 * u, r0, leg_.point_sigma, r_sigma);
  if (!f.ok) {
    why = Rejection::kFitFailed;
    return false;
  }
  // One pass of outlier rejection (mixed pixels at the edges, stray returns).
  const double limit = 3.0 * std::max(leg_.point_sigma, f.rms);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (scratch_[i] - f.centre).norm() - f.radius;
    if (std::abs(e) <= limit) inliers_[k++] = scratch_[i];
  }
  if (k >= 3 && k < n) {
    const CircleFit g = fit_circle(inliers_.data(), k, f.centre, r0, leg_.point_sigma, r_sigma);
    if (g.ok) f = g;
  } else {
    k = n;
  }
  if (!(f.radius >= leg_.min_radius && f.radius <= leg_.max_radius)) {
    why = Rejection::kRadius;
    return false;
  }
  if (f.rms > leg_.max_fit_rms) {
    why = Rejection::kResidual;
    return false;
  }
  if ((f.centre - o).norm() <= dm) {  // the arc must bulge towards the sensor
    why = Rejection::kConcave;
    return false;
  }
  if (check_shape) {
    const double chord = (scratch_[n - 1] - scratch_[0]).norm();
    if (chord > 0.6 * leg_.max_width) {
      const double line = line_fit_rms(scratch_.data(), n);
      if (f.rms > leg_.straight_ratio * line) {
        why = Rejection::kStraight;
        return false;
      }
    }
  }
  out.centre = f.centre;
  out.radius = f.radius;
  out.rms = f.rms;
  out.points = static_cast<std::uint16_t>(std::min<std::size_t>(k, 65535));
  const double ps = leg_.point_sigma;
  out.sigma = std::sqrt(fit_sigma_ * fit_sigma_ + 4.0 * ps * ps / static_cast<double>(k));
  return true;
}

Rejection LegDetector::curved(const Eigen::Vector2d& c, double r, std::size_t n, bool wide) noexcept {
  // Under range noise a short piece of wall fits a circle with the prior's radius about as
  // well as a leg's arc does; the arc must fit a circle significantly better than a line.
  // Both residuals are distances to the curve (the range-space fit's own residual is along
  // the rays, inflated where they graze), over the points within 3 sigma of the circle
  // (mixed pixels left out of both sums). The extra parameter's F statistic is ~F(1, n - 3)
  // for a straight piece, large for a real arc (noise-free arcs: the circle's residual ~0).
  const double limit = 3.0 * leg_.point_sigma;
  std::size_t k = 0;
  double ss_circle = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (scratch_[i] - c).norm() - r;
    if (std::abs(e) > limit) continue;
    inliers_[k++] = scratch_[i];
    ss_circle += e * e;
  }
  if (k < 5) return Rejection::kNone;  // too few to tell: the other checks decide
  const double line = line_fit_rms(inliers_.data(), k);
  const double ss_line = line * line * static_cast<double>(k);
  if (wide && ss_circle > leg_.straight_ratio * leg_.straight_ratio * ss_line) return Rejection::kStraight;
  if (!(leg_.min_curvature_f > 0.0)) return Rejection::kNone;
  // Floor of the circle's residual: the sensor's 1 mm range resolution.
  const double floor = 1e-6 * static_cast<double>(k);
  const double f = (ss_line - ss_circle) / (std::max(ss_circle, floor) / static_cast<double>(k - 3));
  return f >= leg_.min_curvature_f ? Rejection::kNone : Rejection::kNotCurved;
}

bool LegDetector::width_estimate(const ScanPoint* pts, std::size_t b, std::size_t e,
                                 const Eigen::Vector2d& o, double angle_increment,
                                 Eigen::Vector2d& centre, double& radius) const noexcept {
  // The arc's angular width 2a fixes the radius, R = D sin a (D the centre's distance), and
  // every range r_i at angle phi_i from the arc's middle is r_i = D (cos phi_i -
  // sqrt(sin^2 a - sin^2 phi_i)) = D g_i: D by linear least squares over the middle of the
  // arc.
  const double a = 0.5 * std::abs(angle_increment) *
                   static_cast<double>(std::abs(static_cast<int>(pts[e - 1].index) -
                                                static_cast<int>(pts[b].index)) + 1);
  const Eigen::Vector2d d0 = (pts[b].p - o).normalized(), d1 = (pts[e - 1].p - o).normalized();
  const Eigen::Vector2d mid = (d0 + d1).normalized();
  const double sa = std::sin(a);
  if (!(a > 0.0 && sa < 0.9)) return false;
  double sgr = 0.0, sgg = 0.0;
  std::size_t used = 0;
  for (std::size_t i = b; i < e; ++i) {
    const Eigen::Vector2d di = (pts[i].p - o) / pts[i].range;
    const double phi = std::atan2(mid.x() * di.y() - mid.y() * di.x(), mid.dot(di));
    if (std::abs(phi) > 0.8 * a) continue;
    const double s = std::sin(phi);
    const double g = std::cos(phi) - std::sqrt(std::max(0.0, sa * sa - s * s));
    sgr += g * pts[i].range;
    sgg += g * g;
    ++used;
  }
  if (used < 3 || !(sgg > 0.0)) return false;
  const double D = sgr / sgg;
  centre = o + D * mid;
  radius = D * sa;
  return true;
}

bool LegDetector::single(const ScanPoint* pts, std::size_t b, std::size_t e, bool free_begin,
                         bool free_end, double angle_increment, LegCandidate& out,
                         Rejection& why) noexcept {
  const std::size_t n = e - b;
  if (n < static_cast<std::size_t>(seg_.min_points)) {
    why = Rejection::kTooFewPoints;
    return false;
  }
  const double width = (pts[e - 1].p - pts[b].p).norm();
  if (width < leg_.min_width) {
    why = Rejection::kTooNarrow;
    return false;
  }
  if (width > leg_.max_width) {
    why = Rejection::kTooWide;
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    scratch_[i] = pts[b + i].p;
    ranges_[i] = pts[b + i].range;
  }
  const std::uint8_t sensor = pts[b].sensor;
  const Eigen::Vector2d o = sensor < mounts_.size() ? Eigen::Vector2d(mounts_[sensor].x, mounts_[sensor].y)
                                                    : Eigen::Vector2d::Zero();
  // Initial estimate: from the angular width when both ends are silhouette edges, else a
  // geometric circle fit with the configured radius as prior.
  Eigen::Vector2d c0;
  double r0 = leg_.radius;
  bool from_width = false;
  if (free_begin && free_end && n >= 6 && angle_increment != 0.0 &&
      width_estimate(pts, b, e, o, angle_increment, c0, r0)) {
    // Both ends are silhouette edges: the angular width is the whole object's. Narrower
    // than the thinnest leg (a post, a narrow board, a hand-held object) is no leg, however
    // well a circle with the prior's radius fits its points (a 5 cm board under 5 mm of
    // range noise does).
    if (r0 < leg_.min_radius) {
      why = Rejection::kTooNarrow;
      return false;
    }
    from_width = r0 <= leg_.max_radius;
  }
  if (!from_width) {
    LegCandidate g;
    if (!fit_scratch(n, o, leg_.radius, leg_.radius_sigma, g, why, false)) return false;
    c0 = g.centre;
    r0 = g.radius;
  }
  // Refined in range space (unbiased under range noise, sub-step edges).
  const double step_width = (r0 + (c0 - o).norm()) * std::abs(angle_increment);
  const double width_radius_sigma = std::max(0.5 * step_width, 1e-4);
  // The arc's width gives the radius to about a step (its count of rays does not depend on
  // the range noise): a tight prior then; a weak one around the configured radius otherwise.
  const CircleFit f = fit_circle_rays(scratch_.data(), ranges_.data(), n, o, c0, r0,
                                      from_width ? r0 : leg_.radius, leg_.point_sigma,
                                      from_width ? width_radius_sigma : leg_.radius_sigma,
                                      3.0 * leg_.point_sigma);
  if (!f.ok) {
    why = Rejection::kFitFailed;
    return false;
  }
  if (!(f.radius >= leg_.min_radius && f.radius <= leg_.max_radius)) {
    why = Rejection::kRadius;
    return false;
  }
  if (f.rms > leg_.max_fit_rms) {
    why = Rejection::kResidual;
    return false;
  }
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += scratch_[i];
  m /= static_cast<double>(n);
  if ((f.centre - o).norm() <= (m - o).norm()) {  // the arc must bulge towards the sensor
    why = Rejection::kConcave;
    return false;
  }
  // The centre within reach of its own points (a fit of a few points can run off).
  if ((f.centre - m).norm() > f.radius + 3.0 * leg_.point_sigma) {
    why = Rejection::kFitFailed;
    return false;
  }
  const Rejection shape = curved(f.centre, f.radius, n, width > 0.6 * leg_.max_width);
  if (shape != Rejection::kNone) {
    why = shape;
    return false;
  }
  out.centre = f.centre;
  out.radius = f.radius;
  out.rms = f.rms;
  out.points = static_cast<std::uint16_t>(std::min<std::size_t>(n, 65535));
  const double ps = leg_.point_sigma;
  const double floor = from_width ? measurement_sigma_ : fit_sigma_;
  // About half the arc carries the position (the rest grazes): 4 sigma^2 / n.
  out.sigma = std::sqrt(floor * floor + 4.0 * ps * ps / static_cast<double>(n));
  out.width = width;
  out.sensor = sensor;
  out.from_split = false;
  out.from_width = from_width;
  return true;
}

std::size_t LegDetector::detect(const ScanPoint* pts, const Segment& s, double angle_increment,
                                LegCandidate* out, std::size_t cap, Rejection* why_out) noexcept {
  Rejection why = Rejection::kNone;
  std::size_t count = 0;
  const std::size_t n = s.end - s.begin;
  const auto minp = static_cast<std::size_t>(seg_.min_points);
  if (cap == 0 || n < minp) {
    if (why_out) *why_out = Rejection::kTooFewPoints;
    return 0;
  }
  const double width = (pts[s.end - 1].p - pts[s.begin].p).norm();
  if (width > leg_.max_pair_width) {
    if (why_out) *why_out = Rejection::kTooWide;
    return 0;
  }
  if (!s.free_begin && !s.free_end) {
    // Cut at both ends: seen through a gap between two nearer objects (the wall between the
    // partner's legs). With noise a short piece of wall or a corner fits a leg-sized circle.
    if (why_out) *why_out = Rejection::kBetweenOccluders;
    return 0;
  }
  // Junction of two touching legs: a clear interior maximum of the smoothed range.
  std::size_t split = 0;
  if (n >= 2 * minp + 1 && width > 0.5 * leg_.max_width) {
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      int c = 0;
      for (std::size_t j = (i >= 2 ? i - 2 : 0); j <= std::min(n - 1, i + 2); ++j, ++c) {
        sum += pts[s.begin + j].range;
      }
      smooth_[i] = sum / c;
    }
    double best = leg_.split_depth;
    double left_min = smooth_[0];
    for (std::size_t i = 1; i < minp; ++i) left_min = std::min(left_min, smooth_[i]);
    suffix_[n - 1] = smooth_[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) suffix_[i] = std::min(smooth_[i], suffix_[i + 1]);
    for (std::size_t k = minp; k + minp < n; ++k) {
      left_min = std::min(left_min, smooth_[k - 1]);
      if (smooth_[k] < smooth_[k - 1] || smooth_[k] < smooth_[k + 1]) continue;
      const double right_min = suffix_[k + 1];
      const double depth = std::min(smooth_[k] - left_min, smooth_[k] - right_min);
      if (depth > best) {
        best = depth;
        split = k;
      }
    }
  }
  if (split != 0) {
    LegCandidate c;
    if (single(pts, s.begin, s.begin + split, s.free_begin, false, angle_increment, c, why)) {
      c.from_split = true;
      out[count++] = c;
    }
    if (count < cap &&
        single(pts, s.begin + split + 1, s.end, false, s.free_end, angle_increment, c, why)) {
      c.from_split = true;
      out[count++] = c;
    }
    // Neither half a leg: the "junction" was noise on one leg's arc; the segment as a whole.
    if (count == 0 && single(pts, s.begin, s.end, s.free_begin, s.free_end, angle_increment, c, why)) {
      out[count++] = c;
    }
  } else {
    LegCandidate c;
    if (single(pts, s.begin, s.end, s.free_begin, s.free_end, angle_increment, c, why)) {
      out[count++] = c;
    }
  }
  if (why_out) *why_out = count ? Rejection::kNone : why;
  return count;
}

bool LegDetector::fit_near(const ScanPoint* pts, std::size_t n, const Eigen::Vector2d& centre,
                           const Eigen::Vector2d* other, double margin, int min_points,
                           LegCandidate& out) noexcept {
  const double reach = leg_.radius + margin;
  std::size_t k = 0;
  int sensor = -1;
  for (std::size_t i = 0; i < n && k < scratch_.size(); ++i) {
    const double d = (pts[i].p - centre).norm();
    if (d > reach) continue;
    if (other && (pts[i].p - *other).norm() < d) continue;
    // One sensor's view (the first that sees it): arcs of two sensors do not chain.
    if (sensor < 0) sensor = pts[i].sensor;
    if (pts[i].sensor != sensor) continue;
    scratch_[k++] = pts[i].p;
  }
  if (k < static_cast<std::size_t>(std::max(3, min_points))) return false;
  const Eigen::Vector2d o = static_cast<std::size_t>(sensor) < mounts_.size()
                                ? Eigen::Vector2d(mounts_[static_cast<std::size_t>(sensor)].x,
                                                  mounts_[static_cast<std::size_t>(sensor)].y)
                                : Eigen::Vector2d::Zero();
  Rejection why = Rejection::kNone;
  if (!fit_scratch(k, o, leg_.radius, leg_.radius_sigma, out, why, false)) return false;
  out.width = (scratch_[k - 1] - scratch_[0]).norm();
  out.sensor = static_cast<std::uint8_t>(sensor);
  out.from_split = false;
  return true;
}

}  // namespace dtr::leg_tracker
