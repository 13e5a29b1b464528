#pragma once
// One CiA 402 drive as the master sees it (as ros2_canopen's canopen_402_driver splits
// state.hpp / motor.hpp): its process data (the TPDOs of the last SYNC, implausible contents
// dropped), its state machine driven one transition per cycle toward the goal the master
// sets (with the transition watch: a drive that stays in a state the goal does not accept
// for transition_timeout_s), and the motor side (targets in the drive's units from SI
// commands, the RPDO values, the joint state in SI units).
//
// It does not decide when to enable or stop: the master sets the goal and the command;
// a refused transition toward operation enabled is reported to the sink as a stop, a
// refused quick stop is escalated to disable voltage. No allocation, no exception.
#include <array>
#include <cstdint>
#include <vector>

#include <dtr/msg/dtr.h>

#include "dtr/canopen/can_frame.hpp"
#include "dtr/canopen/cia402.hpp"
#include "dtr/canopen/pdo.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_sink.hpp"

namespace dtr::joint_servo {

// An actual velocity above this many times the axis's max_velocity is no measurement.
inline constexpr double kImplausibleVelocityFactor = 10.0;

class Cia402Axis {
 public:
  Cia402Axis() = default;
  Cia402Axis(const AxisConfig& axis, double transition_timeout_s) noexcept;

  // ---- process data ----
  // TPDO `n` (0-based) of the drive, whose mapping `map` holds `objects`. A TPDO of the
  // wrong length, or with a statusword that is no CiA 402 state or a velocity beyond
  // kImplausibleVelocityFactor x max_velocity, is dropped and logged (the latter counted).
  void on_tpdo(int n, const canopen::CanFrame& f, const std::vector<PdoObject>& objects,
               const canopen::PdoMapping& map, ServoSink& sink) noexcept;
  // True when each of the first `count` TPDOs came since the last call; forgets them.
  bool take_tpdo_set(std::size_t count) noexcept;
  // The drive rebooted or is reset: its status is no longer known (`unknown_state`: nor
  // its CiA 402 state).
  void forget_status(bool unknown_state) noexcept;

  // ---- state machine ----
  // One cycle toward `goal`: the next controlword (disable voltage while the drive is not
  // `ready` (booted) or has sent no status; after an escalation, for a quick stop), and the
  // transition watch (off while at the goal, `offline` or not ready).
  void drive(canopen::Cia402Goal goal, bool ready, bool offline, std::int64_t now_ns, ServoSink& sink) noexcept;
  // A stop: the transition watch, the escalation and the fault reset start over.
  void clear_watch() noexcept;
  // Before enabling: a drive in fault gets a fault reset; the watch starts over.
  void prepare_enable() noexcept;

  // ---- motor ----
  // The target from a command in SI units (rad/s, m/s in CSV; N m, N in CST).
  void set_command(double command, DriveMode mode) noexcept;
  // The values of an RPDO holding `objects` (controlword, target velocity, target torque).
  void rpdo_values(const std::vector<PdoObject>& objects, std::int64_t* values) const noexcept;
  // Axis `i` of the joint state; `online`: booted and heard (else DRIVE_OFFLINE);
  // `emcy_code`: the last EMCY's error code (preferred to 0x603F when not 0).
  void fill_joint_state(msg::JointState& m, std::size_t i, bool online, std::uint16_t emcy_code) const noexcept;

  // ---- status ----
  const AxisConfig& config() const noexcept { return *cfg_; }
  canopen::Cia402State state() const noexcept { return state_; }
  std::uint16_t statusword() const noexcept { return statusword_; }
  std::uint16_t controlword() const noexcept { return controlword_; }
  bool have_status() const noexcept { return have_status_; }
  std::int64_t position() const noexcept { return position_; }
  std::int64_t velocity() const noexcept { return velocity_; }
  double velocity_si() const noexcept;
  std::int64_t target_velocity() const noexcept { return target_velocity_; }
  std::int64_t target_torque() const noexcept { return target_torque_; }
  bool resetting_fault() const noexcept { return resetting_fault_; }
  bool escalated() const noexcept { return escalated_; }

  static bool is_fault(canopen::Cia402State s) noexcept {
    return s == canopen::Cia402State::kFault || s == canopen::Cia402State::kFaultReactionActive;
  }

 private:
  const AxisConfig* cfg_ = nullptr;
  double transition_timeout_s_ = 0.0;
  std::int64_t transition_timeout_ns_ = 0;
  // process data
  std::uint16_t statusword_ = 0;
  std::int64_t position_ = 0, velocity_ = 0, torque_ = 0;
  std::uint16_t drive_error_code_ = 0;  // 0x603F if mapped
  bool have_status_ = false;
  std::array<bool, canopen::kMaxPdos> tpdo_seen_{};
  // state machine
  canopen::Cia402State state_ = canopen::Cia402State::kUnknown;
  std::uint16_t controlword_ = 0;
  canopen::Cia402State watched_state_ = canopen::Cia402State::kUnknown;
  canopen::Cia402Goal watched_goal_ = canopen::Cia402Goal::kDisabled;
  std::int64_t stuck_since_ns_ = -1;
  bool resetting_fault_ = false;  // a fault reset of this drive is in progress
  bool escalated_ = false;        // quick stop refused: disable voltage
  // targets (raw units)
  std::int64_t target_velocity_ = 0;
  std::int64_t target_torque_ = 0;
};

}  // namespace dtr::joint_servo
