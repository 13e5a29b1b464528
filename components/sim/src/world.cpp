#include "dtr/sim/world.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace dtr::sim {
namespace {
inline Eigen::Matrix2d rot(double c, double s) noexcept {
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}
inline std::uint64_t bits(double v) noexcept {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
}  // namespace

const CoupledDynamics::Trig& World::trig() noexcept {
  const std::array<std::uint64_t, 3> a{bits(x_(ix::rphi)), bits(x_(ix::q2)), bits(x_(ix::sphi))};
  if (!trig_valid_ || a != trig_angles_) {
    trig_ = CoupledDynamics::trig_of(x_);
    trig_angles_ = a;
    trig_valid_ = true;
  }
  return trig_;
}

World::World(const RobotModel& model, const PhysicsConfig& physics, const StudentProfile& student,
             const StudentMemory& memory, const Scenario& scenario)
    : model_(model),
      physics_(physics),
      scenario_(scenario),
      dynamics_(model_, physics, student),
      partner_(student, memory, Rng::derive(physics.seed, 1), physics.step_s),
      gait_(student),
      noise_(Rng::derive(physics.seed, 2)),
      dt_(physics.step_s) {
  for (std::size_t i = 0; i < 7; ++i) drives_[i] = DriveAxis(dynamics_.drive_params()[i]);
  x_ = dynamics_.initial_state(physics.initial_pose);
  gait_.reset(Eigen::Vector2d(x_(ix::sx), x_(ix::sy)), x_(ix::sphi));
  CoupleInputs in;
  publish_output(in);
}

double World::scenario_time() const noexcept {
  if (scenario_.clock() == ScenarioClock::sim) return time();
  if (scenario_.clock() == ScenarioClock::trigger)
    return triggered_ ? time() - trigger_s_ : std::numeric_limits<double>::quiet_NaN();
  return lesson_started_ ? time() - lesson_start_s_ : std::numeric_limits<double>::quiet_NaN();
}

void World::figure_start(FigureId figure, double duration_s) noexcept {
  if (!lesson_started_) {
    lesson_started_ = true;
    lesson_start_s_ = time();
  }
  partner_.figure_start(time(), figure, duration_s);
  out_.figure = partner_.current_figure();
  out_.figure_index = partner_.figure_count();
}

void World::trigger() noexcept {
  if (triggered_) return;
  triggered_ = true;
  trigger_s_ = time();
}

bool World::figure_end(FigureId figure) noexcept {
  const bool ok = partner_.figure_end(time(), figure);
  out_.figure = partner_.current_figure();
  return ok;
}

const WorldOutput& World::step(const DriveCommand& command) noexcept {
  const double t = time();
  const double st = scenario_time();
  const ActiveBehaviour behaviour = scenario_.behaviour_at(st);
  const ActiveFaults faults = scenario_.faults_at(st);

  CoupleInputs in;
  for (std::size_t i = 0; i < 7; ++i) {
    const bool enabled =
        command.enabled[i] && (command.drives_model_faults || ((faults.drive_fault_mask >> i) & 1u) == 0);
    drives_[i].set_target(command.velocity[i], enabled, !command.stop_ramp[i]);
    drives_[i].update_reference(dt_);
  }
  in.base_enabled = drives_[0].enabled() && drives_[1].enabled() && drives_[2].enabled();
  for (std::size_t i = 0; i < 3; ++i) in.wheel_reference[i] = drives_[i].reference();
  for (std::size_t j = 0; j < 4; ++j) {
    in.joint_reference[j] = drives_[3 + j].reference();
    in.joint_enabled[j] = drives_[3 + j].enabled();
  }

  const CoupledDynamics::Trig tr0 = trig();
  const Eigen::Matrix2d Rs = rot(tr0.cs, tr0.ss);
  const Eigen::Vector2d vs_b = Rs.transpose() * Eigen::Vector2d(x_(ix::svx), x_(ix::svy));
  const Intention intent = partner_.intend(t, behaviour, {vs_b.x(), vs_b.y(), x_(ix::sw)});
  const Eigen::Vector2d u_w = Rs * Eigen::Vector2d(intent.body_twist[0], intent.body_twist[1]);
  in.student_intended = {u_w.x(), u_w.y(), intent.body_twist[2]};
  in.gait_scale = intent.gait_scale;
  in.contact_scale = intent.contact_scale;

  dynamics_.step(x_, tr0, in, dt_);
  ++k_;

  const double t1 = time();
  const double phis1 = x_(ix::sphi);
  const CoupledDynamics::Trig& tr1 = trig();
  const Eigen::Vector2d vs1 = Eigen::Vector2d(x_(ix::svx), x_(ix::svy));
  const Eigen::Matrix2d Rs1_T = rot(tr1.cs, tr1.ss).transpose();
  const Eigen::Vector2d vs1_b = Rs1_T * vs1;
  gait_.update(t1, dt_, Eigen::Vector2d(x_(ix::sx), x_(ix::sy)), phis1, vs1);

  out_.behaviour = behaviour;
  out_.faults = faults;
  publish_output(in);
  // What the student feels: their motion and the contact force, in their body frame.
  const Eigen::Vector2d f_b = Rs1_T * Eigen::Vector2d(out_.contact_force[0], out_.contact_force[1]);
  partner_.feel(t1, {vs1_b.x(), vs1_b.y(), x_(ix::sw)}, {f_b.x(), f_b.y(), out_.contact_force[2]});
  return out_;
}

void World::publish_output(const CoupleInputs& in) noexcept {
  const CoupledDynamics::Trig& tr = trig();
  const Interaction i =
      diagnostics_ ? dynamics_.interaction(x_, in) : dynamics_.contact(x_, tr, in.contact_scale);
  out_.step = k_;
  out_.time_s = time();
  out_.robot_pose = {x_(ix::rx), x_(ix::ry), x_(ix::rphi)};
  out_.robot_twist = {x_(ix::rvx), x_(ix::rvy), x_(ix::rw)};
  const Eigen::Matrix2d Rr_T = rot(tr.cr, tr.sr).transpose();
  const Eigen::Vector2d vb2 = Rr_T * Eigen::Vector2d(x_(ix::rvx), x_(ix::rvy));
  const Eigen::Vector3d vb(vb2.x(), vb2.y(), x_(ix::rw));
  out_.base_twist = {vb(0), vb(1), vb(2)};
  const Eigen::Vector3d w = model_.base_to_wheels() * vb;
  for (int k = 0; k < 3; ++k) {
    const auto u = static_cast<std::size_t>(k);
    out_.joint_position[u] = x_(ix::wheel1 + k);
    out_.joint_velocity[u] = w(k);
    out_.joint_effort[u] = i.wheel_torque[u];
  }
  for (int j = 0; j < 4; ++j) {
    const auto u = static_cast<std::size_t>(3 + j);
    out_.joint_position[u] = x_(ix::q1 + j);
    out_.joint_velocity[u] = x_(ix::qd1 + j);
    out_.joint_effort[u] = i.joint_effort[static_cast<std::size_t>(j)];
  }
  out_.student_pose = {x_(ix::sx), x_(ix::sy), x_(ix::sphi)};
  out_.student_twist = {x_(ix::svx), x_(ix::svy), x_(ix::sw)};
  out_.left_leg = {gait_.foot(0).x(), gait_.foot(0).y()};
  out_.right_leg = {gait_.foot(1).x(), gait_.foot(1).y()};
  out_.leg_radius = dynamics_.student().leg_radius_m;
  out_.contact_force = {i.force_on_student.x(), i.force_on_student.y(), i.moment_on_student};
  const Eigen::Vector2d fb = Rr_T * i.force_on_student;
  out_.contact_force_base = {fb.x(), fb.y(), i.moment_on_student};
  const Eigen::Vector2d cb = dynamics_.contact_in_base(tr.cq, tr.sq);
  out_.contact_point_base = {cb.x(), cb.y(), i.contact_height};
  if (diagnostics_) {
    out_.sensor = dynamics_.sensor_wrench(x_, i);
    for (auto& f : out_.sensor.force) f += noise_.normal(physics_.ft_noise_force_n);
    for (auto& m : out_.sensor.torque) m += noise_.normal(physics_.ft_noise_torque_nm);
  }
  if (diagnostics_) out_.energy_j = dynamics_.energy(x_, in.contact_scale);
  out_.figure = partner_.current_figure();
  out_.figure_index = partner_.figure_count();
  out_.lesson_started = lesson_started_;
  out_.lesson_time_s = lesson_started_ ? time() - lesson_start_s_ : 0.0;
}

}  // namespace dtr::sim
