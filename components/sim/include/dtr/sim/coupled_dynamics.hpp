#pragma once
// The mechanics of the couple (the paper's Fig. 2 made planar): the robot (base x, y, phi on
// three omni wheels, and q1..q4), the student (a planar body x, y, phi of mass Mh), and the
// spring-damper (Kh, Dh; plus a torsional one between the student's hips and the robot's
// torso) joining the student's hip to the robot's contact frame (contact_hip_link of the
// URDF, which moves with the base and with q2).
//
// Robot: every drive is a velocity loop (drive_axis.hpp). The base's three wheel loops act
// together: wheel torques tau = s B^-T K_b (v_ref - v) with B = base_to_wheels(),
// K_b = diag(m, m, I_zz) / T, s <= 1 the largest scale keeping every wheel within its torque
// limit; the base feels B^T tau. q1..q4 each their own loop with the motion-space inertia of
// their axis; q2 also feels the contact's moment about its axis. Gravity on q1 is held by the
// drive (reported in its effort, not integrated).
// Student: Mh a = F_contact + F_gait, F_gait = clamp(D_gait (u - v)) towards the intended
// velocity u (partner.hpp); the same about z.
// Integration: classic RK4 at the fixed step, inputs held over the step; joint position
// limits are hard stops. Energy: kinetic + spring; with zero drive references and u = 0
// every force is a damper or a spring, so energy() never grows (tests/sim).
// Nothing allocates or throws after construction.
#include <Eigen/Core>

#include <array>

#include "dtr/common/robot_model.hpp"
#include "dtr/sim/drive_axis.hpp"
#include "dtr/sim/physics_config.hpp"
#include "dtr/sim/student_profile.hpp"

namespace dtr::sim {

namespace ix {
enum : int {
  rx = 0, ry, rphi, rvx, rvy, rw,  // robot base in the world: pose, world twist
  q1, q2, q3, q4,                  // joint positions
  qd1, qd2, qd3, qd4,              // joint velocities
  sx, sy, sphi, svx, svy, sw,      // student in the world: pose, twist
  wheel1, wheel2, wheel3,          // wheel angles
  count
};
}  // namespace ix
using StateVector = Eigen::Matrix<double, ix::count, 1>;

// Inputs held over one step.
struct CoupleInputs {
  std::array<double, 3> wheel_reference{};  // rad/s, after the acceleration limit
  bool base_enabled = true;                  // all three wheel drives operation enabled
  std::array<double, 4> joint_reference{};  // q1..q4, m/s or rad/s
  std::array<bool, 4> joint_enabled{{true, true, true, true}};
  std::array<double, 3> student_intended{};  // u: world vx, vy (m/s), wz (rad/s)
  double gait_scale = 1.0;
  double contact_scale = 1.0;
};

// Forces at one state.
struct Interaction {
  Eigen::Vector2d force_on_student = Eigen::Vector2d::Zero();  // world, N
  double moment_on_student = 0.0;                               // N m
  Eigen::Vector2d contact_point = Eigen::Vector2d::Zero();      // robot contact, world
  Eigen::Vector2d hip_point = Eigen::Vector2d::Zero();          // student hip, world
  double contact_height = 0.0;                                  // m above the floor
  std::array<double, 3> wheel_torque{};                         // N m
  std::array<double, 4> joint_effort{};                         // q1 (with gravity), q2..q4
  Eigen::Vector2d gait_force = Eigen::Vector2d::Zero();         // world, N
  double q2_load = 0.0;                                         // contact moment on q2, N m
};

// Wrench the load (student's push and, optionally, the payload's weight) applies to the F/T
// sensor's tool side, in the sensor frame (ft_sensor_link), torque about its origin.
struct SensorWrench {
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};

class CoupledDynamics {
 public:
  CoupledDynamics(const RobotModel& model, const PhysicsConfig& physics,
                  const StudentProfile& student);

  // Robot at `pose`, joints at zero, student standing in front at rest, spring relaxed.
  StateVector initial_state(const std::array<double, 3>& pose) const noexcept;

  void derivative(const StateVector& x, const CoupleInputs& in, StateVector& dx,
                  Interaction* out = nullptr) const noexcept;
  // Cosine and sine of the state's angles (robot yaw, q2, student yaw): step() computes them
  // once and carries them to the RK4 sub-steps by the angle-addition formulas.
  struct Trig {
    double cr = 1.0, sr = 0.0, cq = 1.0, sq = 0.0, cs = 1.0, ss = 0.0;
  };
  static Trig trig_of(const StateVector& x) noexcept;
  static Trig shifted(const Trig& t, const StateVector& x, const StateVector& k, double h) noexcept;
  void derivative(const StateVector& x, const Trig& trig, const CoupleInputs& in, StateVector& dx,
                  Interaction* out = nullptr) const noexcept;
  // Only the contact's forces at a state (force_on_student, moment_on_student, contact and
  // hip points, contact height; the drives' fields left zero).
  Interaction contact(const StateVector& x, double contact_scale) const noexcept;
  // The same with trig == trig_of(x) (World keeps it per state: the same bits, computed once).
  Interaction contact(const StateVector& x, const Trig& trig, double contact_scale) const noexcept;
  // One RK4 step of dt, then the joint limits.
  void step(StateVector& x, const CoupleInputs& in, double dt) const noexcept;
  // The same with trig == trig_of(x).
  void step(StateVector& x, const Trig& trig, const CoupleInputs& in, double dt) const noexcept;
  Interaction interaction(const StateVector& x, const CoupleInputs& in) const noexcept;
  // Kinetic energy of both bodies and the joints, plus the contact springs' energy (at
  // contact_scale), J.
  double energy(const StateVector& x, double contact_scale = 1.0) const noexcept;
  SensorWrench sensor_wrench(const StateVector& x, const Interaction& i) const noexcept;

  // Base twist [vx, vy, wz] in the base frame.
  Eigen::Vector3d base_twist(const StateVector& x) const noexcept;
  // Wheel speeds (rad/s) at a state.
  Eigen::Vector3d wheel_speeds(const StateVector& x) const noexcept;
  // Contact point of the robot in the base frame at joint q2.
  Eigen::Vector2d contact_in_base(double q2) const noexcept;
  // The same from cos(q2) and sin(q2).
  Eigen::Vector2d contact_in_base(double cos_q2, double sin_q2) const noexcept;

  // Drive parameters (wheel_1..3, q1..q4) for the reference shaping of each drive.
  const std::array<DriveParams, 7>& drive_params() const noexcept { return drive_; }
  double robot_mass() const noexcept { return robot_mass_; }
  double robot_yaw_inertia() const noexcept { return robot_yaw_inertia_; }
  const StudentProfile& student() const noexcept { return student_; }
  const RobotModel& model() const noexcept { return model_; }

 private:
  const RobotModel& model_;
  StudentProfile student_;
  std::array<DriveParams, 7> drive_{};
  std::array<JointLimits, 7> limits_{};
  double robot_mass_ = 0.0;
  double robot_yaw_inertia_ = 0.0;
  double base_time_constant_ = 0.02;
  double brake_time_constant_ = 0.05;
  Eigen::Matrix3d B_ = Eigen::Matrix3d::Identity();      // base twist -> wheel speeds
  Eigen::Matrix3d B_inv_ = Eigen::Matrix3d::Identity();  // wheel speeds -> base twist
  Eigen::Matrix3d B_inv_T_ = Eigen::Matrix3d::Identity();
  Eigen::Vector2d q2_axis_ = Eigen::Vector2d::Zero();    // q2 axis point, base frame
  Eigen::Vector2d contact0_ = Eigen::Vector2d::Zero();   // contact at q2 = 0, base frame
  double contact_z0_ = 0.0;                              // contact height at q1 = 0
  RobotModel::FrameId sensor_frame_ = 0;
  double q1_gravity_n_ = 0.0;
  bool ft_gravity_ = true;
};

// Angle wrapped to (-pi, pi].
double wrap_angle(double a) noexcept;
// The same for an angle within a few turns (by whole turns; else wrap_angle).
double wrap_near(double a) noexcept;

}  // namespace dtr::sim
