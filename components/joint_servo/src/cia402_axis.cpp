#include "dtr/joint_servo/cia402_axis.hpp"

#include <cmath>

namespace dtr::joint_servo {

using namespace dtr::canopen;

namespace {

msg::DriveState to_drive_state(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return msg::DRIVE_NOT_READY;
    case Cia402State::kSwitchOnDisabled: return msg::DRIVE_SWITCH_ON_DISABLED;
    case Cia402State::kReadyToSwitchOn: return msg::DRIVE_READY_TO_SWITCH_ON;
    case Cia402State::kSwitchedOn: return msg::DRIVE_SWITCHED_ON;
    case Cia402State::kOperationEnabled: return msg::DRIVE_OPERATION_ENABLED;
    case Cia402State::kQuickStopActive: return msg::DRIVE_QUICK_STOP_ACTIVE;
    case Cia402State::kFaultReactionActive: return msg::DRIVE_FAULT_REACTION_ACTIVE;
    case Cia402State::kFault: return msg::DRIVE_FAULT;
    case Cia402State::kUnknown: return msg::DRIVE_NOT_READY;
  }
  return msg::DRIVE_NOT_READY;
}

const char* controlword_name(std::uint16_t cw) noexcept {
  switch (cw) {
    case kCwShutdown: return "shutdown";
    case kCwSwitchOn: return "switch on";
    case kCwEnableOperation: return "enable operation";
    case kCwDisableVoltage: return "disable voltage";
    case kCwQuickStop: return "quick stop";
    case kCwFaultReset: return "fault reset";
    default: return "controlword";
  }
}

}  // namespace

Cia402Axis::Cia402Axis(const AxisConfig& axis, double transition_timeout_s) noexcept
    : cfg_(&axis),
      transition_timeout_s_(transition_timeout_s),
      transition_timeout_ns_(static_cast<std::int64_t>(transition_timeout_s * 1e9)) {}

void Cia402Axis::on_tpdo(int n, const CanFrame& f, const std::vector<PdoObject>& objects, const PdoMapping& map,
                         ServoSink& sink) noexcept {
  std::int64_t values[kMaxPdoEntries] = {};
  if (!unpack_pdo(f, map, values)) {
    sink.logf(ServoEvent::Level::kWarn, "%s: TPDO%d of %u bytes, mapping needs %u: ignored", sink.label(*cfg_),
              n + 1, f.dlc, map.bytes());
    return;
  }
  // Implausible contents are not trusted (issue 18): a statusword that is no CiA 402 state,
  // or an actual velocity beyond kImplausibleVelocityFactor x max_velocity, is no
  // measurement of this drive (a foreign or corrupt frame). The whole TPDO is dropped and
  // counted; a drive that keeps sending such TPDOs misses its cycles and is lost
  // (tpdo_timeout_cycles, Supervisor), which stops the robot.
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const bool bad_status = objects[k] == PdoObject::kStatusword &&
        state_from_statusword(static_cast<std::uint16_t>(values[k])) == Cia402State::kUnknown;
    const bool bad_velocity = objects[k] == PdoObject::kVelocityActual &&
        std::fabs(static_cast<double>(values[k])) >
            kImplausibleVelocityFactor * cfg_->max_velocity * std::fabs(cfg_->velocity_counts_per_unit);
    if (bad_status || bad_velocity) {
      ++sink.counters().implausible_tpdos;
      sink.logf(ServoEvent::Level::kWarn, "%s: TPDO%d with an implausible %s (%lld): dropped", sink.label(*cfg_),
                n + 1, bad_status ? "statusword" : "velocity", static_cast<long long>(values[k]));
      return;
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    switch (objects[k]) {
      case PdoObject::kStatusword:
        statusword_ = static_cast<std::uint16_t>(values[k]);
        state_ = state_from_statusword(statusword_);
        have_status_ = true;
        break;
      case PdoObject::kPositionActual: position_ = values[k]; break;
      case PdoObject::kVelocityActual: velocity_ = values[k]; break;
      case PdoObject::kTorqueActual: torque_ = values[k]; break;
      case PdoObject::kErrorCode: drive_error_code_ = static_cast<std::uint16_t>(values[k]); break;
      default: break;
    }
  }
  tpdo_seen_[static_cast<std::size_t>(n)] = true;
}

bool Cia402Axis::take_tpdo_set(std::size_t count) noexcept {
  bool all = true;
  for (std::size_t n = 0; n < count; ++n) all = all && tpdo_seen_[n];
  tpdo_seen_.fill(false);
  return all;
}

void Cia402Axis::forget_status(bool unknown_state) noexcept {
  have_status_ = false;
  if (unknown_state) state_ = Cia402State::kUnknown;
}

void Cia402Axis::drive(Cia402Goal goal, bool ready, bool offline, std::int64_t now_ns, ServoSink& sink) noexcept {
  const Cia402Step s = next_controlword(state_, goal, controlword_);
  std::uint16_t cw = s.controlword;
  if (!have_status_ || !ready) cw = kCwDisableVoltage;
  if (escalated_ && goal == Cia402Goal::kQuickStop) cw = kCwDisableVoltage;
  if (resetting_fault_ && !is_fault(state_)) resetting_fault_ = false;
  if (s.at_goal || !have_status_ || offline || !ready) {
    stuck_since_ns_ = -1;
  } else if (stuck_since_ns_ < 0 || state_ != watched_state_ || goal != watched_goal_) {
    watched_state_ = state_;
    watched_goal_ = goal;
    stuck_since_ns_ = now_ns;
  } else if (now_ns - stuck_since_ns_ > transition_timeout_ns_) {
    stuck_since_ns_ = -1;
    if (goal == Cia402Goal::kEnabled) {
      sink.stopf(msg::STOP_DRIVE_FAULT, now_ns, "%s refused '%s' in state '%s' (statusword 0x%04X) for %.1f s",
                 sink.label(*cfg_), controlword_name(cw), cia402_state_name(state_), statusword_,
                 transition_timeout_s_);
    } else if (goal == Cia402Goal::kQuickStop && !escalated_) {
      escalated_ = true;
      sink.logf(ServoEvent::Level::kError, "%s did not reach quick stop from '%s': disable voltage",
                sink.label(*cfg_), cia402_state_name(state_));
    }
  }
  controlword_ = cw;
}

void Cia402Axis::clear_watch() noexcept {
  stuck_since_ns_ = -1;
  escalated_ = false;
  resetting_fault_ = false;
}

void Cia402Axis::prepare_enable() noexcept {
  resetting_fault_ = is_fault(state_);
  stuck_since_ns_ = -1;
  escalated_ = false;
}

void Cia402Axis::set_command(double command, DriveMode mode) noexcept {
  if (mode == DriveMode::kCst) {
    target_velocity_ = 0;
    target_torque_ = static_cast<std::int64_t>(std::llround(1000.0 * command / cfg_->rated_torque));
  } else {
    target_velocity_ = static_cast<std::int64_t>(std::llround(command * cfg_->velocity_counts_per_unit));
    target_torque_ = 0;
  }
}

void Cia402Axis::rpdo_values(const std::vector<PdoObject>& objects, std::int64_t* values) const noexcept {
  for (std::size_t k = 0; k < objects.size(); ++k) {
    switch (objects[k]) {
      case PdoObject::kControlword: values[k] = controlword_; break;
      case PdoObject::kTargetVelocity: values[k] = target_velocity_; break;
      case PdoObject::kTargetTorque: values[k] = target_torque_; break;
      default: break;
    }
  }
}

double Cia402Axis::velocity_si() const noexcept {
  return static_cast<double>(velocity_) / cfg_->velocity_counts_per_unit;
}

void Cia402Axis::fill_joint_state(msg::JointState& m, std::size_t i, bool online, std::uint16_t emcy_code) const noexcept {
  const AxisConfig& c = *cfg_;
  m.position()[i] = static_cast<double>(static_cast<std::int32_t>(position_)) / c.position_counts_per_unit;
  m.velocity()[i] = static_cast<double>(velocity_) / c.velocity_counts_per_unit;
  m.effort()[i] = static_cast<double>(torque_) * c.rated_torque / 1000.0;
  m.drive_state()[i] = online && have_status_ ? to_drive_state(state_) : msg::DRIVE_OFFLINE;
  m.statusword()[i] = statusword_;
  m.error_code()[i] = emcy_code != 0 ? emcy_code : drive_error_code_;
}

}  // namespace dtr::joint_servo
