#include "dtr/sim/coupled_dynamics.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace dtr::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.80665;

inline Eigen::Matrix2d rot(double a) noexcept {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}
// z x r for a planar vector r, scaled by w.
inline Eigen::Vector2d perp(double w, const Eigen::Vector2d& r) noexcept {
  return Eigen::Vector2d(-w * r.y(), w * r.x());
}
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}
inline Eigen::Vector2d clamp_norm(const Eigen::Vector2d& v, double max) noexcept {
  const double n = v.norm();
  return (n > max && n > 0.0) ? Eigen::Vector2d(v * (max / n)) : v;
}

}  // namespace

double wrap_near(double a) noexcept {
  // Angles of the state are wrapped; their sums and differences are within a few turns.
  if (!(std::abs(a) < 16.0 * kPi)) return wrap_angle(a);
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

double wrap_angle(double a) noexcept {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

CoupledDynamics::CoupledDynamics(const RobotModel& model, const PhysicsConfig& physics,
                                 const StudentProfile& student)
    : model_(model), student_(student) {
  const JointPositions q0{};
  const auto M = model.motion_space_inertia(q0);
  robot_mass_ = M(0, 0);
  robot_yaw_inertia_ = M(2, 2);
  limits_ = model.limits();
  B_ = model.base_to_wheels();
  B_inv_ = model.wheels_to_base();
  B_inv_T_ = B_.transpose().inverse();
  base_time_constant_ =
      (physics.drive_time_constant_s[0] + physics.drive_time_constant_s[1] +
       physics.drive_time_constant_s[2]) / 3.0;
  brake_time_constant_ = physics.brake_time_constant_s;
  ft_gravity_ = physics.ft_gravity;

  for (std::size_t i = 0; i < 7; ++i) {
    DriveParams& d = drive_[i];
    d.time_constant_s = physics.drive_time_constant_s[i];
    d.brake_time_constant_s = physics.brake_time_constant_s;
    d.max_acceleration = limits_[i].max_acceleration;
    d.max_velocity = limits_[i].max_velocity;
    d.max_effort = limits_[i].max_effort;
    // Wheels: the inertia a wheel sees when the base moves along its rolling direction
    // (only used for reference shaping and reporting; the base law is the joint one).
    d.inertia = i < 3 ? robot_mass_ * model.wheels()[i].radius * model.wheels()[i].radius
                      : M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
  }
  q1_gravity_n_ = M(3, 3) * kGravity;

  const auto torso = model.frame_in_base("torso_link", q0);
  q2_axis_ = torso.translation().head<2>();
  const auto contact = model.frame_in_base("contact_hip_link", q0);
  contact0_ = contact.translation().head<2>();
  contact_z0_ = contact.translation().z();
  sensor_frame_ = *model.frame_id("ft_sensor_link");
}

Eigen::Vector2d CoupledDynamics::contact_in_base(double q2) const noexcept {
  return q2_axis_ + rot(q2) * (contact0_ - q2_axis_);
}

Eigen::Vector2d CoupledDynamics::contact_in_base(double cos_q2, double sin_q2) const noexcept {
  Eigen::Matrix2d r;
  r << cos_q2, -sin_q2, sin_q2, cos_q2;
  return q2_axis_ + r * (contact0_ - q2_axis_);
}

Eigen::Vector3d CoupledDynamics::base_twist(const StateVector& x) const noexcept {
  const Eigen::Vector2d v = rot(-x(ix::rphi)) * Eigen::Vector2d(x(ix::rvx), x(ix::rvy));
  return Eigen::Vector3d(v.x(), v.y(), x(ix::rw));
}

Eigen::Vector3d CoupledDynamics::wheel_speeds(const StateVector& x) const noexcept {
  return B_ * base_twist(x);
}

StateVector CoupledDynamics::initial_state(const std::array<double, 3>& pose) const noexcept {
  StateVector x = StateVector::Zero();
  x(ix::rx) = pose[0];
  x(ix::ry) = pose[1];
  x(ix::rphi) = pose[2];
  // The student faces the robot, their hip on the robot's contact.
  const Eigen::Matrix2d R = rot(pose[2]);
  const Eigen::Vector2d pc = Eigen::Vector2d(pose[0], pose[1]) + R * contact_in_base(0.0);
  const double phis = wrap_angle(pose[2] + kPi);
  const Eigen::Vector2d ps = pc - rot(phis) * Eigen::Vector2d(student_.hip_offset_m, 0.0);
  x(ix::sx) = ps.x();
  x(ix::sy) = ps.y();
  x(ix::sphi) = phis;
  return x;
}

CoupledDynamics::Trig CoupledDynamics::trig_of(const StateVector& x) noexcept {
  Trig t;
  t.cr = std::cos(x(ix::rphi));
  t.sr = std::sin(x(ix::rphi));
  t.cq = std::cos(x(ix::q2));
  t.sq = std::sin(x(ix::q2));
  t.cs = std::cos(x(ix::sphi));
  t.ss = std::sin(x(ix::sphi));
  return t;
}

namespace {
// cos and sin of a + d from those of a; d small (an RK4 sub-step's change of an angle): the
// series of d to machine precision, else the library's functions.
inline void shift(double& c, double& s, double a, double d) noexcept {
  if (std::abs(d) < 1e-3) {
    const double d2 = d * d;
    const double sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
    const double cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    const double c1 = c * cd - s * sd, s1 = s * cd + c * sd;
    c = c1;
    s = s1;
  } else {
    c = std::cos(a + d);
    s = std::sin(a + d);
  }
}
}  // namespace

CoupledDynamics::Trig CoupledDynamics::shifted(const Trig& t, const StateVector& x, const StateVector& k,
                                               double h) noexcept {
  Trig r = t;
  shift(r.cr, r.sr, x(ix::rphi), h * k(ix::rphi));
  shift(r.cq, r.sq, x(ix::q2), h * k(ix::q2));
  shift(r.cs, r.ss, x(ix::sphi), h * k(ix::sphi));
  return r;
}

void CoupledDynamics::derivative(const StateVector& x, const CoupleInputs& in, StateVector& dx,
                                 Interaction* out) const noexcept {
  derivative(x, trig_of(x), in, dx, out);
}

void CoupledDynamics::derivative(const StateVector& x, const Trig& tr, const CoupleInputs& in,
                                 StateVector& dx, Interaction* out) const noexcept {
  dx.setZero();
  const double phir = x(ix::rphi);
  // The angles' sines and cosines come with the state (tr): R^T = rot(-phir).
  const double cr = tr.cr, sr = tr.sr;
  Eigen::Matrix2d R;
  R << cr, -sr, sr, cr;
  const Eigen::Vector2d pr(x(ix::rx), x(ix::ry));
  const Eigen::Vector2d vr(x(ix::rvx), x(ix::rvy));
  const double wr = x(ix::rw);
  const Eigen::Vector3d vb(cr * vr.x() + sr * vr.y(), -sr * vr.x() + cr * vr.y(), wr);
  const Eigen::Vector3d omega = B_ * vb;

  // Base drives.
  const double tb = in.base_enabled ? base_time_constant_ : brake_time_constant_;
  const Eigen::Vector3d ref_b =
      in.base_enabled ? Eigen::Vector3d(B_inv_ * Eigen::Vector3d(in.wheel_reference[0],
                                                                 in.wheel_reference[1],
                                                                 in.wheel_reference[2]))
                      : Eigen::Vector3d::Zero();
  const Eigen::Vector3d kb(robot_mass_ / tb, robot_mass_ / tb, robot_yaw_inertia_ / tb);
  Eigen::Vector3d tau_w = B_inv_T_ * (kb.asDiagonal() * (ref_b - vb));
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double m = drive_[static_cast<std::size_t>(i)].max_effort;
    if (std::abs(tau_w(i)) > m) scale = std::min(scale, m / std::abs(tau_w(i)));
  }
  tau_w *= scale;
  const Eigen::Vector3d f_drive_b = B_.transpose() * tau_w;  // [fx, fy, mz] base frame

  // Joint drives.
  double effort[4];
  for (int j = 0; j < 4; ++j) {
    const auto& d = drive_[static_cast<std::size_t>(3 + j)];
    const bool en = in.joint_enabled[static_cast<std::size_t>(j)];
    const double k = d.inertia / (en ? d.time_constant_s : d.brake_time_constant_s);
    const double ref = en ? in.joint_reference[static_cast<std::size_t>(j)] : 0.0;
    effort[j] = std::clamp(k * (ref - x(ix::qd1 + j)), -d.max_effort, d.max_effort);
  }

  // Contact spring-damper.
  const double q2 = x(ix::q2);
  const double qd2 = x(ix::qd2);
  Eigen::Matrix2d Rq;
  Rq << tr.cq, -tr.sq, tr.sq, tr.cq;
  const Eigen::Vector2d c_b = q2_axis_ + Rq * (contact0_ - q2_axis_);
  const Eigen::Vector2d pc = pr + R * c_b;
  const Eigen::Vector2d arm_q2 = R * (c_b - q2_axis_);  // q2 axis to contact, world
  const Eigen::Vector2d vc = vr + perp(wr, pc - pr) + perp(qd2, arm_q2);
  const double phis = x(ix::sphi);
  const Eigen::Vector2d ps(x(ix::sx), x(ix::sy));
  const Eigen::Vector2d vs(x(ix::svx), x(ix::svy));
  const double ws = x(ix::sw);
  const Eigen::Vector2d ph = ps + student_.hip_offset_m * Eigen::Vector2d(tr.cs, tr.ss);
  const Eigen::Vector2d vh = vs + perp(ws, ph - ps);
  const double ks = student_.contact_stiffness_n_per_m * in.contact_scale;
  const double cs = student_.contact_damping_n_s_per_m * in.contact_scale;
  const Eigen::Vector2d f_s = -ks * (ph - pc) - cs * (vh - vc);
  const double dphi = wrap_near(phis - phir - q2 - kPi);
  const double dw = ws - wr - qd2;
  const double m_s = -student_.torsion_stiffness_nm_per_rad * in.contact_scale * dphi -
                     student_.torsion_damping_nm_s_per_rad * in.contact_scale * dw;
  const Eigen::Vector2d f_r = -f_s;
  const double yaw_load = cross2(pc - pr, f_r) - m_s;
  const double q2_load = cross2(arm_q2, f_r) - m_s;

  // Student's gait.
  const Eigen::Vector2d u(in.student_intended[0], in.student_intended[1]);
  const double dg = student_.gait_damping_n_s_per_m * in.gait_scale;
  const Eigen::Vector2d f_g = clamp_norm(dg * (u - vs), student_.gait_max_force_n * in.gait_scale);
  const double mg_max = student_.gait_max_torque_nm * in.gait_scale;
  const double m_g = std::clamp(student_.gait_yaw_damping_nm_s_per_rad * in.gait_scale *
                                    (in.student_intended[2] - ws),
                                -mg_max, mg_max);

  // Equations of motion.
  const Eigen::Vector2d f_drive_w = R * f_drive_b.head<2>();
  dx(ix::rx) = vr.x();
  dx(ix::ry) = vr.y();
  dx(ix::rphi) = wr;
  const Eigen::Vector2d ar = (f_drive_w + f_r) / robot_mass_;
  dx(ix::rvx) = ar.x();
  dx(ix::rvy) = ar.y();
  dx(ix::rw) = (f_drive_b.z() + yaw_load) / robot_yaw_inertia_;
  for (int j = 0; j < 4; ++j) {
    dx(ix::q1 + j) = x(ix::qd1 + j);
    const double load = (j == 1) ? q2_load : 0.0;
    dx(ix::qd1 + j) = (effort[j] + load) / drive_[static_cast<std::size_t>(3 + j)].inertia;
  }
  dx(ix::sx) = vs.x();
  dx(ix::sy) = vs.y();
  dx(ix::sphi) = ws;
  const Eigen::Vector2d as = (f_s + f_g) / student_.mass_kg;
  dx(ix::svx) = as.x();
  dx(ix::svy) = as.y();
  dx(ix::sw) = (m_s + cross2(ph - ps, f_s) + m_g) / student_.yaw_inertia_kg_m2;
  dx(ix::wheel1) = omega(0);
  dx(ix::wheel2) = omega(1);
  dx(ix::wheel3) = omega(2);

  if (out != nullptr) {
    out->force_on_student = f_s;
    out->moment_on_student = m_s;
    out->contact_point = pc;
    out->hip_point = ph;
    out->contact_height = contact_z0_ + x(ix::q1);
    for (int i = 0; i < 3; ++i) out->wheel_torque[static_cast<std::size_t>(i)] = tau_w(i);
    for (int j = 0; j < 4; ++j) out->joint_effort[static_cast<std::size_t>(j)] = effort[j];
    out->joint_effort[0] += q1_gravity_n_;
    out->gait_force = f_g;
    out->q2_load = q2_load;
  }
}

void CoupledDynamics::step(StateVector& x, const CoupleInputs& in, double dt) const noexcept {
  step(x, trig_of(x), in, dt);
}

void CoupledDynamics::step(StateVector& x, const Trig& t0, const CoupleInputs& in,
                           double dt) const noexcept {
  StateVector k1, k2, k3, k4;
  derivative(x, t0, in, k1);
  derivative(x + 0.5 * dt * k1, shifted(t0, x, k1, 0.5 * dt), in, k2);
  derivative(x + 0.5 * dt * k2, shifted(t0, x, k2, 0.5 * dt), in, k3);
  derivative(x + dt * k3, shifted(t0, x, k3, dt), in, k4);
  x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  // Hard stops: the axis stays at its limit, its velocity into the limit is lost.
  for (int j = 0; j < 4; ++j) {
    const auto& l = limits_[static_cast<std::size_t>(3 + j)];
    double& q = x(ix::q1 + j);
    double& qd = x(ix::qd1 + j);
    if (q < l.lower) {
      q = l.lower;
      if (qd < 0.0) qd = 0.0;
    } else if (q > l.upper) {
      q = l.upper;
      if (qd > 0.0) qd = 0.0;
    }
  }
  x(ix::rphi) = wrap_angle(x(ix::rphi));
  x(ix::sphi) = wrap_angle(x(ix::sphi));
}

Interaction CoupledDynamics::contact(const StateVector& x, double contact_scale) const noexcept {
  return contact(x, trig_of(x), contact_scale);
}

Interaction CoupledDynamics::contact(const StateVector& x, const Trig& tr,
                                     double contact_scale) const noexcept {
  Interaction i;
  const Eigen::Vector2d pr(x(ix::rx), x(ix::ry));
  const Eigen::Vector2d vr(x(ix::rvx), x(ix::rvy));
  const double wr = x(ix::rw);
  Eigen::Matrix2d R, Rq;
  R << tr.cr, -tr.sr, tr.sr, tr.cr;
  Rq << tr.cq, -tr.sq, tr.sq, tr.cq;
  const Eigen::Vector2d c_b = q2_axis_ + Rq * (contact0_ - q2_axis_);
  const Eigen::Vector2d pc = pr + R * c_b;
  const Eigen::Vector2d arm_q2 = R * (c_b - q2_axis_);
  const Eigen::Vector2d vc = vr + perp(wr, pc - pr) + perp(x(ix::qd2), arm_q2);
  const Eigen::Vector2d ps(x(ix::sx), x(ix::sy));
  const Eigen::Vector2d vs(x(ix::svx), x(ix::svy));
  const Eigen::Vector2d ph = ps + student_.hip_offset_m * Eigen::Vector2d(tr.cs, tr.ss);
  const Eigen::Vector2d vh = vs + perp(x(ix::sw), ph - ps);
  const double ks = student_.contact_stiffness_n_per_m * contact_scale;
  const double cs = student_.contact_damping_n_s_per_m * contact_scale;
  i.force_on_student = -ks * (ph - pc) - cs * (vh - vc);
  const double dphi = wrap_near(x(ix::sphi) - x(ix::rphi) - x(ix::q2) - kPi);
  const double dw = x(ix::sw) - wr - x(ix::qd2);
  i.moment_on_student = -student_.torsion_stiffness_nm_per_rad * contact_scale * dphi -
                        student_.torsion_damping_nm_s_per_rad * contact_scale * dw;
  i.contact_point = pc;
  i.hip_point = ph;
  i.contact_height = contact_z0_ + x(ix::q1);
  return i;
}

Interaction CoupledDynamics::interaction(const StateVector& x, const CoupleInputs& in) const noexcept {
  Interaction i;
  StateVector dx;
  derivative(x, in, dx, &i);
  return i;
}

double CoupledDynamics::energy(const StateVector& x, double contact_scale) const noexcept {
  double e = 0.5 * robot_mass_ * (x(ix::rvx) * x(ix::rvx) + x(ix::rvy) * x(ix::rvy)) +
             0.5 * robot_yaw_inertia_ * x(ix::rw) * x(ix::rw);
  for (int j = 0; j < 4; ++j)
    e += 0.5 * drive_[static_cast<std::size_t>(3 + j)].inertia * x(ix::qd1 + j) * x(ix::qd1 + j);
  e += 0.5 * student_.mass_kg * (x(ix::svx) * x(ix::svx) + x(ix::svy) * x(ix::svy)) +
       0.5 * student_.yaw_inertia_kg_m2 * x(ix::sw) * x(ix::sw);
  const Eigen::Vector2d pc =
      Eigen::Vector2d(x(ix::rx), x(ix::ry)) + rot(x(ix::rphi)) * contact_in_base(x(ix::q2));
  const Eigen::Vector2d ph = Eigen::Vector2d(x(ix::sx), x(ix::sy)) +
                             rot(x(ix::sphi)) * Eigen::Vector2d(student_.hip_offset_m, 0.0);
  const double dphi = wrap_angle(x(ix::sphi) - x(ix::rphi) - x(ix::q2) - kPi);
  e += 0.5 * student_.contact_stiffness_n_per_m * contact_scale * (ph - pc).squaredNorm() +
       0.5 * student_.torsion_stiffness_nm_per_rad * contact_scale * dphi * dphi;
  return e;
}

SensorWrench CoupledDynamics::sensor_wrench(const StateVector& x, const Interaction& i) const noexcept {
  JointPositions q{};
  q[kQ1] = x(ix::q1);
  q[kQ2] = x(ix::q2);
  q[kQ3] = x(ix::q3);
  q[kQ4] = x(ix::q4);
  const Eigen::Isometry3d s_in_b = model_.frame_in_base(sensor_frame_, q);
  const Eigen::Matrix3d Rsb_T = s_in_b.linear().transpose();
  // The student's push on the robot, at the contact point, in the base frame.
  const Eigen::Vector2d f_r_b = rot(-x(ix::rphi)) * (-i.force_on_student);
  const Eigen::Vector3d f_b(f_r_b.x(), f_r_b.y(), 0.0);
  const Eigen::Vector2d c_b = contact_in_base(x(ix::q2));
  const Eigen::Vector3d r_b(c_b.x(), c_b.y(), i.contact_height);
  const Eigen::Vector3d arm = r_b - s_in_b.translation();
  Eigen::Vector3d torque_b = arm.cross(f_b) + Eigen::Vector3d(0.0, 0.0, -i.moment_on_student);
  Eigen::Vector3d force_s = Rsb_T * f_b;
  Eigen::Vector3d torque_s = Rsb_T * torque_b;
  if (ft_gravity_) {
    const MassAndCom p = model_.payload_mass_and_com(sensor_frame_, q);
    const Eigen::Vector3d g_s = Rsb_T * Eigen::Vector3d(0.0, 0.0, -kGravity * p.mass);
    force_s += g_s;
    torque_s += p.com.cross(g_s);
  }
  SensorWrench w;
  for (int k = 0; k < 3; ++k) {
    w.force[static_cast<std::size_t>(k)] = force_s(k);
    w.torque[static_cast<std::size_t>(k)] = torque_s(k);
  }
  return w;
}

}  // namespace dtr::sim
