#pragma once
// The leg tracker's odometry: the base's twist of each step checked (present, finite, fresh)
// and the base's pose in the odometry frame integrated from it (dtr::Se2Integrator, the
// controller's integrator), with the conversions of a leg's position and velocity between
// the base frame and the odometry frame. Deterministic, noexcept, allocation-free.
#include <Eigen/Core>
#include <cstdint>

#include "dtr/common/se2_integrator.hpp"
#include "dtr/leg_tracker/leg_tracker_config.hpp"

namespace dtr::leg_tracker {

// The base's motion from its odometry (the three omni wheels' speeds through
// RobotModel::wheels_to_base()): its twist in the base frame at `stamp_ns`.
struct BaseTwist {
  std::int64_t stamp_ns = 0;  // when the wheel speeds were measured (host time base)
  double vx = 0.0, vy = 0.0;  // m/s, base frame
  double wz = 0.0;            // rad/s
};

enum class OdometryStatus : std::uint8_t {
  kDisabled,  // odometry.enabled false
  kMissing,   // no twist given
  kStale,     // older than odometry.max_age_s (or from the future by more)
  kInvalid,   // not finite
  kUsed,      // the legs are filtered in the odometry frame
};
const char* odometry_status_name(OdometryStatus s) noexcept;


// The base's twist from the three wheels' speeds (rad/s) through the robot model's
// wheels_to_base() matrix. Non-finite speeds give a non-finite twist (check() refuses it).
BaseTwist base_twist_from_wheels(const Eigen::Matrix3d& wheels_to_base, double wheel1,
                                 double wheel2, double wheel3, std::int64_t stamp_ns) noexcept;

class BaseOdometry {
 public:
  BaseOdometry(const OdometryConfig& config, double max_dt_s) noexcept
      : config_(config), max_dt_s_(max_dt_s) {}
  void reset() noexcept;

  // Whether the twist given at a step can be used at `time_ns` (null: missing).
  OdometryStatus check(std::int64_t time_ns, const BaseTwist* twist) const noexcept;
  // The step's status and twist: with kUsed the pose is integrated from then on (the odometry
  // frame starts wherever the base is when it (re)starts, at `filter_time_ns`), otherwise
  // integration stops. Returns true when the legs' odometry-frame filters must (re)start
  // (odometry not used, or used again after a gap).
  bool begin_step(OdometryStatus status, const BaseTwist* twist,
                  std::int64_t filter_time_ns) noexcept;
  // The pose integrated to `time_ns` with the twist in use (each increment at most max_dt_s).
  void advance(std::int64_t time_ns) noexcept;

  bool ok() const noexcept { return ok_; }
  const Se2Integrator& base() const noexcept { return base_; }
  const BaseTwist& twist() const noexcept { return twist_; }

  // A base-frame point into the odometry frame.
  Eigen::Vector2d to_world(const Eigen::Vector2d& p) const noexcept;
  // A base-frame velocity `vb` (relative to the robot) of a point at `pb` into the odometry
  // frame: v_w = R (v_b + v_base + w x r_b).
  Eigen::Vector2d velocity_to_world(const Eigen::Vector2d& pb, const Eigen::Vector2d& vb) const noexcept;
  // A base-frame vector (an acceleration) rotated into the odometry frame.
  Eigen::Vector2d rotate_to_world(const Eigen::Vector2d& a) const noexcept;
  // An odometry-frame position and velocity back into the base frame of the pose
  // (x, y, yaw) moving with the twist (vx, vy, wz): r_b = R^T (p_w - b),
  // v_b = R^T v_w - v_base - w x r_b.
  static void to_base(const Eigen::Vector2d& pw, const Eigen::Vector2d& vw, double x, double y,
                      double yaw, double vx, double vy, double wz, Eigen::Vector2d& pb,
                      Eigen::Vector2d& vb) noexcept;
  // The same with this odometry's pose and twist.
  void to_base(const Eigen::Vector2d& pw, const Eigen::Vector2d& vw, Eigen::Vector2d& pb,
               Eigen::Vector2d& vb) const noexcept;

 private:
  OdometryConfig config_;
  double max_dt_s_;
  bool ok_ = false;
  Se2Integrator base_;
  std::int64_t base_time_ns_ = 0;
  BaseTwist twist_;
};

}  // namespace dtr::leg_tracker
