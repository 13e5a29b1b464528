#include "dtr/leg_tracker/base_odometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace dtr::leg_tracker {

const char* odometry_status_name(OdometryStatus s) noexcept {
  switch (s) {
    case OdometryStatus::kDisabled: return "disabled";
    case OdometryStatus::kMissing: return "missing";
    case OdometryStatus::kStale: return "stale";
    case OdometryStatus::kInvalid: return "not finite";
    case OdometryStatus::kUsed: return "used";
  }
  return "?";
}

BaseTwist base_twist_from_wheels(const Eigen::Matrix3d& wheels_to_base, double wheel1,
                                 double wheel2, double wheel3, std::int64_t stamp_ns) noexcept {
  const Eigen::Vector3d w(wheel1, wheel2, wheel3);
  const Eigen::Vector3d v = wheels_to_base * w;  // NaN in, NaN out: check() refuses it
  BaseTwist t;
  t.stamp_ns = stamp_ns;
  t.vx = v.x();
  t.vy = v.y();
  t.wz = v.z();
  return t;
}

void BaseOdometry::reset() noexcept {
  ok_ = false;
  base_.reset();
  base_time_ns_ = 0;
  twist_ = BaseTwist{};
}

OdometryStatus BaseOdometry::check(std::int64_t time_ns, const BaseTwist* o) const noexcept {
  if (!config_.enabled) return OdometryStatus::kDisabled;
  if (o == nullptr) return OdometryStatus::kMissing;
  if (!std::isfinite(o->vx) || !std::isfinite(o->vy) || !std::isfinite(o->wz)) {
    return OdometryStatus::kInvalid;
  }
  const double age = static_cast<double>(time_ns - o->stamp_ns) * 1e-9;
  if (!(std::abs(age) <= config_.max_age_s)) return OdometryStatus::kStale;
  return OdometryStatus::kUsed;
}

bool BaseOdometry::begin_step(OdometryStatus status, const BaseTwist* twist,
                              std::int64_t filter_time_ns) noexcept {
  if (status != OdometryStatus::kUsed) {
    ok_ = false;
    return true;
  }
  const bool restart = !ok_;
  if (restart) base_time_ns_ = filter_time_ns;
  ok_ = true;
  twist_ = *twist;
  return restart;
}

void BaseOdometry::advance(std::int64_t time_ns) noexcept {
  if (time_ns <= base_time_ns_) return;
  const double dt = std::min(static_cast<double>(time_ns - base_time_ns_) * 1e-9, max_dt_s_);
  base_time_ns_ = time_ns;
  base_.advance(twist_.vx, twist_.vy, twist_.wz, dt);
}

Eigen::Vector2d BaseOdometry::to_world(const Eigen::Vector2d& p) const noexcept {
  const std::array<double, 2> w = base_.to_world(p.x(), p.y());
  return {w[0], w[1]};
}

Eigen::Vector2d BaseOdometry::velocity_to_world(const Eigen::Vector2d& pb,
                                                const Eigen::Vector2d& vb) const noexcept {
  const Eigen::Rotation2Dd R(base_.heading());
  const Eigen::Vector2d vrel = vb + Eigen::Vector2d(twist_.vx - twist_.wz * pb.y(),
                                                    twist_.vy + twist_.wz * pb.x());
  return R * vrel;
}

Eigen::Vector2d BaseOdometry::rotate_to_world(const Eigen::Vector2d& a) const noexcept {
  const Eigen::Rotation2Dd R(base_.heading());
  return R * a;
}

void BaseOdometry::to_base(const Eigen::Vector2d& pw, const Eigen::Vector2d& vw, double x,
                           double y, double yaw, double vx, double vy, double wz,
                           Eigen::Vector2d& pb, Eigen::Vector2d& vb) noexcept {
  const Eigen::Rotation2Dd Rt(-yaw);
  pb = Rt * (pw - Eigen::Vector2d(x, y));
  vb = Rt * vw - Eigen::Vector2d(vx - wz * pb.y(), vy + wz * pb.x());
}

void BaseOdometry::to_base(const Eigen::Vector2d& pw, const Eigen::Vector2d& vw,
                           Eigen::Vector2d& pb, Eigen::Vector2d& vb) const noexcept {
  to_base(pw, vw, base_.x(), base_.y(), base_.heading(), twist_.vx, twist_.vy, twist_.wz, pb, vb);
}

}  // namespace dtr::leg_tracker
