#include "dtr/sim_lrf/waltz_gait.hpp"

#include <algorithm>
#include <cmath>

namespace dtr::sim_lrf {
namespace {

// Minimum-jerk profile s(x) = 10x^3 - 15x^4 + 6x^5.
double mj(double x) noexcept { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
Eigen::Vector2d bezier(const Eigen::Vector2d& a, const Eigen::Vector2d& c, const Eigen::Vector2d& b,
                       double u) noexcept {
  return (1 - u) * (1 - u) * a + 2 * u * (1 - u) * c + u * u * b;
}

}  // namespace

const char* waltz_figure_name(WaltzFigure f) noexcept {
  switch (f) {
    case WaltzFigure::kForward: return "forward";
    case WaltzFigure::kBackward: return "backward";
    case WaltzFigure::kCCLF: return "cclf";
    case WaltzFigure::kCCLB: return "cclb";
    case WaltzFigure::kCCRF: return "ccrf";
    case WaltzFigure::kCCRB: return "ccrb";
  }
  return "?";
}

std::vector<WaltzFigure> WaltzGait::six_figure_lesson(std::size_t repeats) {
  std::vector<WaltzFigure> v;
  for (std::size_t i = 0; i < repeats; ++i) {
    v.insert(v.end(), {WaltzFigure::kForward, WaltzFigure::kBackward, WaltzFigure::kCCLF,
                       WaltzFigure::kCCLB, WaltzFigure::kCCRF, WaltzFigure::kCCRB});
  }
  return v;
}

WaltzGait::WaltzGait(WaltzGaitParams params, std::vector<WaltzFigure> lesson)
    : p_(params), lesson_(std::move(lesson)) {
  // Follower's feet closed at the start, centre at (partner_offset, 0).
  const double half_closed = 0.5 * p_.closed_spacing;
  Eigen::Vector2d L(p_.partner_offset, -half_closed), R(p_.partner_offset, half_closed);
  left0_ = L;
  right0_ = R;
  const double beat = p_.beat_s, swing = p_.swing_fraction * p_.beat_s;
  double t = 0.0;
  const double clearance = 2.0 * p_.leg_radius + 0.005;  // feet 5 mm apart at the closest
  // `pass` (optional): a point the swing goes through (around the standing foot).
  auto add = [&](bool left, const Eigen::Vector2d& to, const Eigen::Vector2d* pass = nullptr) {
    Eigen::Vector2d& foot = left ? L : R;
    const Eigen::Vector2d& standing = left ? R : L;
    Eigen::Vector2d via = pass ? *pass : Eigen::Vector2d(0.5 * (foot + to));
    // Move the via point away from the standing foot until the whole curve clears it (a
    // smooth path, no kink from the safety projection).
    for (int iter = 0; iter < 50; ++iter) {
      const Eigen::Vector2d ctrl = 2.0 * via - 0.5 * (foot + to);
      double closest = 1e9;
      for (int k = 0; k <= 200; ++k) {
        const double b = k / 200.0;
        const Eigen::Vector2d q = bezier(foot, ctrl, to, b);
        closest = std::min(closest, (q - standing).norm());
      }
      if (closest >= clearance - 1e-6) break;
      Eigen::Vector2d out = via - standing;
      if (out.norm() < 1e-9) out = Eigen::Vector2d(0.0, 1.0);
      via = standing + (out.norm() + 0.005) * out.normalized();
    }
    Swing sw;
    sw.t0 = t;
    sw.t1 = t + swing;
    sw.left = left;
    sw.from = foot;
    sw.via = via;
    sw.to = to;
    sw.obstacle = standing;
    sw.clearance = clearance;
    const Eigen::Vector2d ctrl = 2.0 * via - 0.5 * (foot + to);
    Eigen::Vector2d prev = foot;
    for (std::size_t k = 1; k < sw.length.size(); ++k) {
      const Eigen::Vector2d q = bezier(foot, ctrl, to, static_cast<double>(k) / 64.0);
      sw.length[k] = sw.length[k - 1] + (q - prev).norm();
      prev = q;
    }
    swings_.push_back(sw);
    foot = to;
    t += beat;
  };
  for (const WaltzFigure f : lesson_) {
    const bool forward_type = f == WaltzFigure::kForward || f == WaltzFigure::kCCLF ||
                              f == WaltzFigure::kCCRF;
    const double dir = forward_type ? 1.0 : -1.0;
    const Eigen::Vector2d u(dir, 0.0);  // along the motion
    const Eigen::Vector2d centre = 0.5 * (L + R);
    if (f == WaltzFigure::kForward || f == WaltzFigure::kBackward) {
      // Forward: the right foot first; backward: the left.
      const bool first_left = f == WaltzFigure::kBackward;
      const double s1 = first_left ? -1.0 : 1.0;  // lateral side of the first foot
      const Eigen::Vector2d lat(0.0, 1.0);
      // The second foot lands half the closed spacing off the centre line, the first closes
      // beside it: the figure ends with the feet closed on the line it started on (had the
      // second foot landed at the walking spacing, the feet would end 13 cm apart, the couple
      // would drift sideways and the close changes after it would start from open feet).
      add(first_left, centre + p_.step_length * u + s1 * 0.5 * p_.foot_spacing * lat);
      add(!first_left, centre + 2.0 * p_.step_length * u - s1 * 0.5 * p_.closed_spacing * lat);
      add(first_left, centre + 2.0 * p_.step_length * u + s1 * 0.5 * p_.closed_spacing * lat);
    } else {
      // Travel side: +y for CCL*, -y for CCR*. The first foot is the one on that side
      // (right foot at +y, left at -y).
      const double side = (f == WaltzFigure::kCCLF || f == WaltzFigure::kCCLB) ? 1.0 : -1.0;
      const bool first_left = side < 0.0;
      const Eigen::Vector2d v(0.0, side);
      const Eigen::Vector2d first = (first_left ? L : R);
      // 1: along the motion and half the side step.
      const Eigen::Vector2d a = first + p_.step_length * u + 0.5 * p_.side_step * v;
      add(first_left, a);
      // 2: the other foot passes it and lands right behind it (further along the motion):
      //    seen from the lasers the feet pass one behind the other, one hides the other and
      //    their order across the scan swaps.
      const Eigen::Vector2d b = a + p_.cross_depth * u + p_.cross_overlap * v;
      add(!first_left, b);
      // 3: the first foot steps around the other one (the via point is moved out until the
      //    path clears it) and closes beside it on the travel side.
      const Eigen::Vector2d c = b + p_.closed_spacing * v;
      add(first_left, c);
    }
  }
}

namespace {

Eigen::Vector2d bezier_tangent(const Eigen::Vector2d& a, const Eigen::Vector2d& c,
                               const Eigen::Vector2d& b, double u) noexcept {
  return 2 * (1 - u) * (c - a) + 2 * u * (b - c);
}
double mj_dot(double x) noexcept { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }

}  // namespace

void WaltzGait::swing_state(const Swing& s, double t, Eigen::Vector2d& pos, Eigen::Vector2d& vel) noexcept {
  const double d = s.t1 - s.t0;
  const double x = std::clamp((t - s.t0) / d, 0.0, 1.0);
  const Eigen::Vector2d ctrl = 2.0 * s.via - 0.5 * (s.from + s.to);
  const double total = s.length.back();
  if (total <= 0.0) {
    pos = s.to;
    vel.setZero();
    return;
  }
  // Arc length at x, then the Bezier parameter by inverting the length table.
  const double arc = mj(x) * total;
  std::size_t k = 1;
  while (k < s.length.size() - 1 && s.length[k] < arc) ++k;
  const double l0 = s.length[k - 1], l1 = s.length[k];
  const double u = (static_cast<double>(k - 1) + (l1 > l0 ? (arc - l0) / (l1 - l0) : 0.0)) / 64.0;
  pos = bezier(s.from, ctrl, s.to, u);
  Eigen::Vector2d tangent = bezier_tangent(s.from, ctrl, s.to, u);
  const double tn = tangent.norm();
  vel = tn > 1e-12 ? Eigen::Vector2d(tangent / tn * (total * mj_dot(x) / d)) : Eigen::Vector2d::Zero();
}

double WaltzGait::duration_s() const noexcept {
  return static_cast<double>(lesson_.size()) * 3.0 * p_.beat_s;
}

void WaltzGait::feet_at(double t, Eigen::Vector2d& l, Eigen::Vector2d& r, Eigen::Vector2d& lv,
                        Eigen::Vector2d& rv, bool& ls, bool& rs) const noexcept {
  l = left0_;
  r = right0_;
  lv.setZero();
  rv.setZero();
  ls = rs = false;
  // Swings are in time order and each foot's swings chain: the last swing of each foot
  // that started before t sets its position.
  const auto end = std::upper_bound(swings_.begin(), swings_.end(), t,
                                    [](double tt, const Swing& s) { return tt < s.t0; });
  bool left_done = false, right_done = false;
  for (auto it = end; it != swings_.begin() && !(left_done && right_done);) {
    --it;
    const Swing& s = *it;
    if ((s.left && left_done) || (!s.left && right_done)) continue;
    Eigen::Vector2d pos = s.to, vel = Eigen::Vector2d::Zero();
    bool swinging = false;
    if (t < s.t1) {
      swing_state(s, t, pos, vel);
      swinging = true;
    }
    if (s.left) {
      l = pos, lv = vel, ls = swinging, left_done = true;
    } else {
      r = pos, rv = vel, rs = swinging, right_done = true;
    }
  }
}

GaitSample WaltzGait::at(double t) const noexcept {
  t = std::clamp(t, 0.0, duration_s());
  GaitSample g;
  feet_at(t, g.left, g.right, g.left_vel, g.right_vel, g.left_swing, g.right_swing);
  Eigen::Vector2d bl, br, blv, brv;
  bool a, b;
  feet_at(std::max(0.0, t - p_.base_lag_s), bl, br, blv, brv, a, b);
  const Eigen::Vector2d c = 0.5 * (bl + br);
  double yaw = 0.0;
  if (p_.base_yaw_amplitude != 0.0 && p_.base_yaw_period_s > 0.0) {
    const double w = 2.0 * 3.14159265358979323846 / p_.base_yaw_period_s;
    yaw = p_.base_yaw_amplitude * std::sin(w * t);
    g.base_yaw_rate = p_.base_yaw_amplitude * w * std::cos(w * t);
  }
  g.base = {c.x() - p_.partner_offset, c.y(), yaw};
  g.base_vel = t >= p_.base_lag_s ? Eigen::Vector2d(0.5 * (blv + brv)) : Eigen::Vector2d::Zero();
  const double bar = 3.0 * p_.beat_s;
  g.figure_index = std::min(lesson_.size() - 1, static_cast<std::size_t>(t / bar));
  if (!lesson_.empty()) g.figure = lesson_[g.figure_index];
  return g;
}

}  // namespace dtr::sim_lrf
