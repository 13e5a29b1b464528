#include "dtr/leg_tracker/leg_kalman.hpp"

#include <Eigen/LU>
#include <cmath>

namespace dtr::leg_tracker {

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
  Matrix3 F = Matrix3::Identity();
  F(0, 1) = dt * decay;
  F(0, 2) = 0.5 * dt * dt * decay;
  F(1, 1) = decay;
  F(1, 2) = dt * decay;
  F(2, 2) = decay;
  const double q = jerk_sigma * jerk_sigma;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  Matrix3 Q;
  Q << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0,
       dt4 / 8.0, dt3 / 3.0, dt2 / 2.0,
       dt3 / 6.0, dt2 / 2.0, dt;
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

}  // namespace dtr::leg_tracker
