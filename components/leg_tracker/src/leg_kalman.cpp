#include "dtr/leg_tracker/leg_kalman.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace dtr::leg_tracker {
namespace {

// Constant acceleration per axis ([p, v, a]), v and a decaying by `decay` (1: none), and the
// white-jerk process noise for unit intensity: LegKalmanCA and the swing model of LegImm.
void constant_acceleration_model(double dt, double decay, Eigen::Matrix3d& F, Eigen::Matrix3d& Q) noexcept {
  F = Eigen::Matrix3d::Identity();
  F(0, 1) = dt * decay;
  F(0, 2) = 0.5 * dt * dt * decay;
  F(1, 1) = decay;
  F(1, 2) = dt * decay;
  F(2, 2) = decay;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  Q << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0,
       dt4 / 8.0, dt3 / 3.0, dt2 / 2.0,
       dt3 / 6.0, dt2 / 2.0, dt;
}

}  // namespace

void LegKalman::reset(const Eigen::Vector2d& position, double position_sigma,
                      double velocity_sigma) noexcept {
  x_.setZero();
  x_.head<2>() = position;
  P_.setZero();
  P_(0, 0) = P_(1, 1) = position_sigma * position_sigma;
  P_(2, 2) = P_(3, 3) = velocity_sigma * velocity_sigma;
}

void LegKalman::predict(double dt, double accel_sigma, double velocity_decay) noexcept {
  if (!(dt > 0.0)) return;
  Matrix4 F = Matrix4::Identity();
  F(0, 2) = F(1, 3) = dt * velocity_decay;
  F(2, 2) = F(3, 3) = velocity_decay;
  const double q = accel_sigma * accel_sigma;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Matrix4 Q = Matrix4::Zero();
  Q(0, 0) = Q(1, 1) = q * dt3 / 3.0;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt2 / 2.0;
  Q(2, 2) = Q(3, 3) = q * dt;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
}

double LegKalman::mahalanobis2(const Eigen::Vector2d& z, double sigma, double* log_det) const noexcept {
  Eigen::Matrix2d S = P_.topLeftCorner<2, 2>();
  S(0, 0) += sigma * sigma;
  S(1, 1) += sigma * sigma;
  const Eigen::Vector2d e = z - x_.head<2>();
  const double det = S.determinant();
  if (log_det) *log_det = std::log(det > 1e-300 ? det : 1e-300);
  if (!(det > 0.0)) return 1e300;
  const Eigen::Matrix2d Si = S.inverse();
  return e.dot(Si * e);
}

void LegKalman::update(const Eigen::Vector2d& z, double sigma) noexcept {
  Eigen::Matrix2d S = P_.topLeftCorner<2, 2>();
  S(0, 0) += sigma * sigma;
  S(1, 1) += sigma * sigma;
  const Eigen::Matrix<double, 4, 2> PHt = P_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K = PHt * S.inverse();
  x_ += K * (z - x_.head<2>());
  // Joseph form for symmetry and positive definiteness: P = (I - KH) P (I - KH)' + K R K'.
  Matrix4 IKH = Matrix4::Identity();
  IKH.leftCols<2>() -= K;
  P_ = IKH * P_ * IKH.transpose() + (sigma * sigma) * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

double LegKalman::position_sigma() const noexcept {
  const Eigen::Matrix2d C = P_.topLeftCorner<2, 2>();
  const double tr = C.trace(), det = C.determinant();
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return std::sqrt(std::max(0.0, 0.5 * tr + disc));
}

void LegKalmanCA::reset(const Eigen::Vector2d& position, double position_sigma,
                        double velocity_sigma, double acceleration_sigma) noexcept {
  x_.setZero();
  x_.row(0) = position.transpose();
  P_.setZero();
  P_(0, 0) = position_sigma * position_sigma;
  P_(1, 1) = velocity_sigma * velocity_sigma;
  P_(2, 2) = acceleration_sigma * acceleration_sigma;
}

void LegKalmanCA::predict(double dt, double jerk_sigma, double decay) noexcept {
  if (!(dt > 0.0)) return;
  Matrix3 F, Q;
  constant_acceleration_model(dt, decay, F, Q);
  const double q = jerk_sigma * jerk_sigma;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + q * Q;
}

void LegKalmanCA::update(const Eigen::Vector2d& z, double sigma) noexcept {
  const double r = sigma * sigma;
  const double S = P_(0, 0) + r;
  if (!(S > 0.0)) return;
  const Eigen::Vector3d K = P_.col(0) / S;
  const Eigen::RowVector2d e = z.transpose() - x_.row(0);
  x_ += K * e;
  // Joseph form: P = (I - K H) P (I - K H)' + K r K'.
  Matrix3 IKH = Matrix3::Identity();
  IKH.col(0) -= K;
  P_ = IKH * P_ * IKH.transpose() + r * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

void LegImm::reset(const State& x, const Matrix3& P, double swing_probability) noexcept {
  const double w = std::clamp(swing_probability, 0.0, 1.0);
  mu_[kStance] = 1.0 - w;
  mu_[kSwing] = w;
  x_[kSwing] = x;
  x_[kStance] = x;
  x_[kStance].row(1).setZero();
  x_[kStance].row(2).setZero();
  for (int a = 0; a < 2; ++a) {
    P_[kSwing][a] = P;
    P_[kStance][a] = P;
    Pm_[kSwing][a] = P_[kSwing][a];
    Pm_[kStance][a] = P_[kStance][a];
  }
  xm_[kSwing] = x_[kSwing];
  xm_[kStance] = x_[kStance];
}

void LegImm::predict(double dt, const LegImmParams& p, double decay) noexcept {
  if (!(dt > 0.0)) return;
  // Switching probabilities over dt (from the mean dwell times).
  const double p_ss = 1.0 - std::exp(-dt / p.mean_stance_s);  // stance -> swing
  const double p_ws = 1.0 - std::exp(-dt / p.mean_swing_s);   // swing -> stance
  const double pi[2][2] = {{1.0 - p_ss, p_ss}, {p_ws, 1.0 - p_ws}};  // [from][to]
  double c[2];
  State* xm = xm_;
  Matrix3 (*Pm)[2] = Pm_;
  for (int j = 0; j < 2; ++j) {
    c[j] = pi[0][j] * mu_[0] + pi[1][j] * mu_[1];
    const double w0 = c[j] > 1e-300 ? pi[0][j] * mu_[0] / c[j] : 0.5;
    const double w1 = 1.0 - w0;
    xm[j] = w0 * x_[0] + w1 * x_[1];
    for (int a = 0; a < 2; ++a) {
      const Eigen::Vector3d d0 = x_[0].col(a) - xm[j].col(a);
      const Eigen::Vector3d d1 = x_[1].col(a) - xm[j].col(a);
      Pm[j][a] = w0 * (P_[0][a] + d0 * d0.transpose()) + w1 * (P_[1][a] + d1 * d1.transpose());
    }
  }
  const double cs = c[0] + c[1];
  mu_[0] = cs > 0.0 ? c[0] / cs : 0.5;
  mu_[1] = 1.0 - mu_[0];
  // Stance: the position a random walk, v = a = 0 (with a small spread).
  {
    Matrix3 F = Matrix3::Zero();
    F(0, 0) = 1.0;
    Matrix3 Q = Matrix3::Zero();
    Q(0, 0) = p.stance_sigma * p.stance_sigma * dt;
    Q(1, 1) = 1e-6;  // (1 mm/s)^2
    Q(2, 2) = 1e-4;  // (1 cm/s^2)^2
    x_[kStance] = F * xm[kStance];
    for (int a = 0; a < 2; ++a) P_[kStance][a] = F * Pm[kStance][a] * F.transpose() + Q;
  }
  // Swing: constant acceleration, white jerk.
  {
    Matrix3 F, Q;
    constant_acceleration_model(dt, decay, F, Q);
    const double q = p.swing_jerk_sigma * p.swing_jerk_sigma;
    x_[kSwing] = F * xm[kSwing];
    for (int a = 0; a < 2; ++a) P_[kSwing][a] = F * Pm[kSwing][a] * F.transpose() + q * Q;
  }
}

void LegImm::update(const Eigen::Vector2d& z, double sigma) noexcept {
  const double r = sigma * sigma;
  double loglik[2];
  for (int m = 0; m < 2; ++m) {
    loglik[m] = 0.0;
    for (int a = 0; a < 2; ++a) {
      Matrix3& P = P_[m][a];
      const double S = P(0, 0) + r;
      if (!(S > 0.0)) {
        loglik[m] = -1e300;
        continue;
      }
      const double e = z[a] - x_[m](0, a);
      loglik[m] += -0.5 * (e * e / S + std::log(S));
      const Eigen::Vector3d K = P.col(0) / S;
      x_[m].col(a) += K * e;
      Matrix3 IKH = Matrix3::Identity();
      IKH.col(0) -= K;
      P = IKH * P * IKH.transpose() + r * K * K.transpose();
      P = 0.5 * (P + P.transpose());
    }
  }
  const double top = std::max(loglik[0], loglik[1]);
  const double l0 = mu_[0] * std::exp(loglik[0] - top), l1 = mu_[1] * std::exp(loglik[1] - top);
  const double s = l0 + l1;
  if (s > 0.0 && std::isfinite(s)) {
    mu_[0] = std::clamp(l0 / s, 1e-9, 1.0 - 1e-9);
    mu_[1] = 1.0 - mu_[0];
  }
}

Eigen::Vector2d LegImm::position() const noexcept {
  return (mu_[0] * x_[0].row(0) + mu_[1] * x_[1].row(0)).transpose();
}

Eigen::Vector2d LegImm::velocity() const noexcept {
  return (mu_[0] * x_[0].row(1) + mu_[1] * x_[1].row(1)).transpose();
}

}  // namespace dtr::leg_tracker
