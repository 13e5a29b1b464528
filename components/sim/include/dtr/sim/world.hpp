#pragma once
// The simulated couple, one fixed step at a time: the robot's drives (their velocity
// targets in, measured positions, velocities and efforts out), the student (mind: partner.hpp,
// body: coupled_dynamics.hpp, legs: gait.hpp), the scripted behaviours (scenario.hpp) and
// the F/T sensor's reading with seeded noise. The functional core of dtr-sim and of the
// fast experiment runner: no clock, socket or DDS; step() is noexcept and allocation-free.
#include <array>
#include <cstdint>
#include <memory>

#include "dtr/common/robot_model.hpp"
#include "dtr/sim/coupled_dynamics.hpp"
#include "dtr/sim/drive_axis.hpp"
#include "dtr/sim/gait.hpp"
#include "dtr/sim/partner.hpp"
#include "dtr/sim/physics_config.hpp"
#include "dtr/sim/rng.hpp"
#include "dtr/sim/scenario.hpp"
#include "dtr/sim/student_memory.hpp"
#include "dtr/sim/student_profile.hpp"

namespace dtr::sim {

// The drives' side of the bus: velocity target and whether the drive is operation enabled
// (wheel_1..3, q1..q4).
struct DriveCommand {
  std::array<double, 7> velocity{};
  std::array<bool, 7> enabled{{true, true, true, true, true, true, true}};
  // The velocity is the drive's own stop ramp (quick stop, fault reaction: quick-stop
  // deceleration), followed as it is, not shaped by the profile acceleration.
  std::array<bool, 7> stop_ramp{};
  // The emulated drives apply the scenario's drive faults themselves (EMCY, their fault
  // reaction 0x605E, then no power: `enabled`); false (no drive emulation, the experiment
  // runner): the world disables a faulted axis at once.
  bool drives_model_faults = false;
};

struct WorldOutput {
  double time_s = 0.0;
  std::uint64_t step = 0;
  // robot
  std::array<double, 3> robot_pose{};     // world x, y, phi
  std::array<double, 3> robot_twist{};    // world vx, vy, wz
  std::array<double, 3> base_twist{};     // base frame vx, vy, wz (the odometry's truth)
  std::array<double, 7> joint_position{};  // wheel_1..3 (rad), q1 (m), q2..q4 (rad)
  std::array<double, 7> joint_velocity{};
  std::array<double, 7> joint_effort{};
  // student
  std::array<double, 3> student_pose{};
  std::array<double, 3> student_twist{};
  std::array<double, 2> left_leg{};        // world, m
  std::array<double, 2> right_leg{};
  double leg_radius = 0.06;
  // interaction
  std::array<double, 3> contact_force{};   // on the student at the contact: world x, y (N), z moment (N m)
  std::array<double, 3> contact_force_base{};  // the same in the robot's base frame
  std::array<double, 3> contact_point_base{};  // the robot's contact point (x, y, z) in its base frame
  SensorWrench sensor{};                    // what the F/T sensor reads (with noise)
  double energy_j = 0.0;
  // lesson
  FigureId figure = FigureId::none;         // the figure the student believes they dance
  std::uint32_t figure_index = 0;           // figures started so far (1 = the first)
  bool lesson_started = false;
  double lesson_time_s = 0.0;               // since the first figure start
  ActiveBehaviour behaviour{};
  ActiveFaults faults{};
};

class World {
 public:
  // Throws (set-up) only through its parts' constructors.
  World(const RobotModel& model, const PhysicsConfig& physics, const StudentProfile& student,
        const StudentMemory& memory, const Scenario& scenario);

  // Figure events at the current time (what the student hears from the teacher).
  void figure_start(FigureId figure, double duration_s) noexcept;
  bool figure_end(FigureId figure) noexcept;
  // clock: trigger: the scenario's time starts now (the first call; later ones are ignored).
  void trigger() noexcept;
  bool triggered() const noexcept { return triggered_; }

  // Advances one step with the drives' targets; returns the state after it.
  const WorldOutput& step(const DriveCommand& command) noexcept;

  const WorldOutput& output() const noexcept { return out_; }
  // The F/T sensor's reading (out.sensor, with its noise; URDF transforms every step) and the
  // energy (out.energy_j): a user that takes the contact wrench instead (the fast runner)
  // turns them off (left at zero).
  void set_diagnostics(bool on) noexcept { diagnostics_ = on; }
  double time() const noexcept { return static_cast<double>(k_) * dt_; }
  double dt() const noexcept { return dt_; }
  const StateVector& state() const noexcept { return x_; }
  StateVector& mutable_state() noexcept { return x_; }  // tests: set initial conditions
  const Partner& partner() const noexcept { return partner_; }
  const StudentMemory& memory() const noexcept { return partner_.memory(); }
  const CoupledDynamics& dynamics() const noexcept { return dynamics_; }
  const Scenario& scenario() const noexcept { return scenario_; }
  const DriveAxis& drive(int i) const noexcept { return drives_[static_cast<std::size_t>(i)]; }
  // Scenario clock now (lesson, sim or trigger time; NaN before the lesson or the trigger
  // when it counts from it).
  double scenario_time() const noexcept;

 private:
  void publish_output(const CoupleInputs& in) noexcept;
  // trig_of(x_), computed once per state (the angles compared bit for bit, so a state set
  // through mutable_state() is seen): the step, the contact and the outputs share it.
  const CoupledDynamics::Trig& trig() noexcept;

  RobotModel model_;
  PhysicsConfig physics_;
  Scenario scenario_;
  CoupledDynamics dynamics_;
  Partner partner_;
  Gait gait_;
  Rng noise_;
  std::array<DriveAxis, 7> drives_{};
  StateVector x_;
  double dt_;
  std::uint64_t k_ = 0;
  bool lesson_started_ = false;
  double lesson_start_s_ = 0.0;
  bool diagnostics_ = true;
  bool triggered_ = false;
  double trigger_s_ = 0.0;
  WorldOutput out_{};
  CoupledDynamics::Trig trig_{};
  std::array<std::uint64_t, 3> trig_angles_{};  // bits of rphi, q2, sphi of trig_
  bool trig_valid_ = false;
};

}  // namespace dtr::sim
