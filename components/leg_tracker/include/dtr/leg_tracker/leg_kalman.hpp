#pragma once
// Constant-velocity Kalman filter of one leg in the base frame: state [x, y, vx, vy],
// white-noise acceleration of spectral density q = sigma_a^2 per axis. While a leg is not
// seen its velocity can be made to decay (a hidden leg soon stands: the stance phase).
#include <Eigen/Core>

namespace dtr::leg_tracker {

class LegKalman {
 public:
  using Vector4 = Eigen::Matrix<double, 4, 1>;
  using Matrix4 = Eigen::Matrix<double, 4, 4>;

  void reset(const Eigen::Vector2d& position, double position_sigma, double velocity_sigma) noexcept;
  // Predicts `dt` s ahead; `velocity_decay` in (0, 1] multiplies the velocity (1: none).
  void predict(double dt, double accel_sigma, double velocity_decay = 1.0) noexcept;
  // Squared Mahalanobis distance of a position measurement with covariance sigma^2 I, and
  // log det of the innovation covariance.
  double mahalanobis2(const Eigen::Vector2d& z, double sigma, double* log_det = nullptr) const noexcept;
  void update(const Eigen::Vector2d& z, double sigma) noexcept;

  Eigen::Vector2d position() const noexcept { return x_.head<2>(); }
  Eigen::Vector2d velocity() const noexcept { return x_.tail<2>(); }
  Eigen::Matrix2d position_covariance() const noexcept { return P_.topLeftCorner<2, 2>(); }
  Eigen::Matrix2d velocity_covariance() const noexcept { return P_.bottomRightCorner<2, 2>(); }
  // Square root of the largest eigenvalue of the position covariance (m).
  double position_sigma() const noexcept;
  const Vector4& state() const noexcept { return x_; }
  const Matrix4& covariance() const noexcept { return P_; }

 private:
  Vector4 x_ = Vector4::Zero();
  Matrix4 P_ = Matrix4::Identity();
};

// Constant-acceleration Kalman filter of one leg (white-noise jerk of spectral density
// jerk_sigma^2 per axis), state per axis [p, v, a]; the two axes share one covariance
// (isotropic measurements). The tracker's velocity output: a CV filter lags a minimum-jerk
// swing's velocity by about one scan pair (its velocity is a smoothed first difference),
// the acceleration state removes most of that lag.
class LegKalmanCA {
 public:
  using Matrix3 = Eigen::Matrix3d;
  void reset(const Eigen::Vector2d& position, double position_sigma, double velocity_sigma,
             double acceleration_sigma) noexcept;
  // `decay` in (0, 1] multiplies velocity and acceleration (a hidden leg stands).
  void predict(double dt, double jerk_sigma, double decay = 1.0) noexcept;
  void update(const Eigen::Vector2d& z, double sigma) noexcept;
  Eigen::Vector2d position() const noexcept { return x_.row(0).transpose(); }
  Eigen::Vector2d velocity() const noexcept { return x_.row(1).transpose(); }
  Eigen::Vector2d acceleration() const noexcept { return x_.row(2).transpose(); }
  // Per-axis covariance of [p, v, a].
  const Matrix3& covariance() const noexcept { return P_; }
  // Rows p, v, a; columns x, y.
  const Eigen::Matrix<double, 3, 2>& state() const noexcept { return x_; }

 private:
  Eigen::Matrix<double, 3, 2> x_ = Eigen::Matrix<double, 3, 2>::Zero();  // rows p, v, a; columns x, y
  Matrix3 P_ = Matrix3::Identity();
};

// Stance / swing interacting-multiple-model filter of one leg in a world (odometry) frame,
// where a standing foot is still. Two models on the state [p, v, a] per axis:
//  - stance: the foot stands; v = a = 0, the position a random walk of spectral density
//    stance_sigma^2 (what the odometry's error makes a still foot appear to do);
//  - swing: constant acceleration, white jerk swing_jerk_sigma^2 (LegKalmanCA's model).
// Markov switching with mean dwell times mean_stance_s / mean_swing_s. Each model keeps one
// covariance per axis (the mixing spreads differ per axis). The published estimate is the
// probability-weighted mixture. noexcept, allocation-free.
struct LegImmParams {
  double stance_sigma = 0.01;      // m/sqrt(s)
  double swing_jerk_sigma = 30.0;  // m/s^3/sqrt(Hz)
  double mean_stance_s = 0.6;      // s
  double mean_swing_s = 0.5;       // s
};

class LegImm {
 public:
  using Matrix3 = Eigen::Matrix3d;
  using State = Eigen::Matrix<double, 3, 2>;  // rows p, v, a; columns x, y
  static constexpr int kStance = 0;
  static constexpr int kSwing = 1;

  // Both models from one state (rows p, v, a) and a per-axis covariance; the stance model
  // takes v = a = 0. `swing_probability` in [0, 1].
  void reset(const State& x, const Matrix3& P, double swing_probability) noexcept;
  // Mixing and prediction `dt` s ahead; `decay` in (0, 1] multiplies v and a (a hidden leg
  // stands).
  void predict(double dt, const LegImmParams& p, double decay = 1.0) noexcept;
  void update(const Eigen::Vector2d& z, double sigma) noexcept;

  Eigen::Vector2d position() const noexcept;
  Eigen::Vector2d velocity() const noexcept;
  double swing_probability() const noexcept { return mu_[kSwing]; }
  double probability(int m) const noexcept { return mu_[m]; }
  const State& model_state(int m) const noexcept { return x_[m]; }
  const Matrix3& model_covariance(int m, int axis) const noexcept { return P_[m][axis]; }
  // The mixed state each model was last predicted from (for the fixed-lag smoother).
  const State& mixed_state(int m) const noexcept { return xm_[m]; }
  const Matrix3& mixed_covariance(int m, int axis) const noexcept { return Pm_[m][axis]; }

 private:
  State x_[2];
  Matrix3 P_[2][2];  // [model][axis]
  State xm_[2];
  Matrix3 Pm_[2][2];
  double mu_[2] = {0.5, 0.5};
};

}  // namespace dtr::leg_tracker
