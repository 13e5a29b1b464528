#include "dtr/joint_servo/supervisor.hpp"

#include <algorithm>
#include <cmath>

#include "dtr/canopen/emcy.hpp"

namespace dtr::joint_servo {

using namespace dtr::canopen;

namespace {
constexpr std::int64_t kMs = 1000000;
}

Supervisor::Supervisor(const JointServoConfig& config) noexcept
    : config_(&config),
      command_timeout_ns_(static_cast<std::int64_t>(config.command_timeout_s * 1e9)),
      heartbeat_timeout_ns_(static_cast<std::int64_t>(config.heartbeat_timeout_ms) * kMs),
      resume_fresh_ns_(static_cast<std::int64_t>(config.resume_fresh_s * 1e9)) {}

NmtState Supervisor::on_heartbeat(std::size_t i, NmtState s, std::int64_t now_ns) noexcept {
  AxisWatch& w = axes_[i];
  w.last_heartbeat_ns = now_ns;
  const NmtState before = w.nmt;
  w.nmt = s;
  return before;
}

void Supervisor::check_nmt(std::size_t i, NmtState before, NmtState s, bool shutting_down, std::int64_t now_ns,
                           ServoSink& sink) noexcept {
  if (s == NmtState::kOperational || before != NmtState::kOperational) return;
  axes_[i].needs_boot = true;
  if (!shutting_down) {
    sink.stopf(msg::STOP_DRIVE_FAULT, now_ns, "%s left operational (heartbeat: %s)", sink.label(config_->axes[i]),
               nmt_state_name(s));
  }
}

void Supervisor::mark_alive(std::size_t i, std::int64_t now_ns) noexcept {
  axes_[i].missed_cycles = 0;
  axes_[i].last_heartbeat_ns = now_ns;
}

void Supervisor::on_emcy(std::size_t i, const CanFrame& f, ServoSink& sink) noexcept {
  std::uint8_t node = 0;
  Emcy e;
  if (!decode_emcy(f, node, e)) return;
  AxisWatch& w = axes_[i];
  ++sink.counters().emcy;
  w.emcy_code = e.error_code;
  w.emcy_register = e.error_register;
  if (e.error_code == 0) {
    w.emcy_text[0] = '\0';
    sink.logf(ServoEvent::Level::kInfo, "%s: EMCY error reset", sink.label(config_->axes[i]));
    return;
  }
  describe_emcy(e, w.emcy_text, sizeof w.emcy_text);
  sink.logf(ServoEvent::Level::kWarn, "%s: EMCY %s", sink.label(config_->axes[i]), w.emcy_text);
}

void Supervisor::on_tpdo_set(std::size_t i, bool complete, const Cia402Axis& drive, bool following, double command,
                             bool shutting_down, std::int64_t now_ns, ServoSink& sink) noexcept {
  AxisWatch& w = axes_[i];
  if (complete) {
    w.missed_cycles = 0;
    check_feedback(i, drive, following, command, now_ns, sink);
    return;
  }
  ++sink.counters().tpdo_missed;
  if (++w.missed_cycles > config_->tpdo_timeout_cycles && !shutting_down) {
    w.offline = true;
    w.needs_boot = true;
    sink.stopf(msg::STOP_PEER_LOST, now_ns, "%s: no TPDO for %d SYNC cycles", sink.label(config_->axes[i]),
               w.missed_cycles);
  }
}

void Supervisor::check_feedback(std::size_t i, const Cia402Axis& drive, bool following, double command,
                                std::int64_t now_ns, ServoSink& sink) noexcept {
  // A moving axis's encoder changes every cycle (the configuration checks that
  // stale_feedback_velocity moves at least 10 increments in the window), and a velocity
  // estimate is never bit-for-bit constant while the position does not move. Position AND
  // velocity actual unchanged for stale_feedback_cycles complete TPDO sets, while the axis is
  // commanded (CSV) or measured above stale_feedback_velocity, is no measurement: a frozen
  // encoder or feedback buffer whose TPDOs go on (the controller would act on it blindly).
  // Only while following: a stopped axis rests, and a drive that is enabling has no command.
  AxisWatch& w = axes_[i];
  const bool unchanged =
      w.have_last_feedback && drive.position() == w.last_position && drive.velocity() == w.last_velocity;
  w.last_position = drive.position();
  w.last_velocity = drive.velocity();
  w.have_last_feedback = true;
  following = following && drive.state() == Cia402State::kOperationEnabled;
  const double measured = std::fabs(drive.velocity_si());
  const double commanded = config_->mode == DriveMode::kCsv ? std::fabs(command) : 0.0;
  const double moving = std::max(measured, commanded);
  if (!following || !unchanged || !(moving >= config_->stale_feedback_velocity)) {
    w.stale_cycles = 0;
    return;
  }
  if (++w.stale_cycles < config_->stale_feedback_cycles) return;
  w.stale_cycles = 0;
  ++sink.counters().stale_feedback;
  sink.stopf(msg::STOP_SENSOR_FAULT, now_ns,
             "%s: feedback frozen (position, velocity unchanged %d cycles; commanded %.2f, measured %.2f)",
             sink.label(config_->axes[i]), config_->stale_feedback_cycles, commanded, measured);
}

void Supervisor::check_axis(std::size_t i, const Cia402Axis& drive, std::int64_t now_ns, ServoSink& sink) noexcept {
  AxisWatch& w = axes_[i];
  if (!w.offline && now_ns - w.last_heartbeat_ns > heartbeat_timeout_ns_) {
    w.offline = true;
    w.needs_boot = true;
    ++sink.counters().heartbeats_lost;
    sink.stopf(msg::STOP_PEER_LOST, now_ns, "%s: heartbeat lost (none for %u ms)", sink.label(config_->axes[i]),
               config_->heartbeat_timeout_ms);
  }
  if (w.offline || !drive.have_status()) return;
  if (Cia402Axis::is_fault(drive.state()) && !drive.resetting_fault()) {
    if (!w.fault_reported) {
      w.fault_reported = true;
      if (w.emcy_text[0] != '\0') {
        sink.stopf(msg::STOP_DRIVE_FAULT, now_ns, "%s in fault: EMCY %s", sink.label(config_->axes[i]), w.emcy_text);
      } else {
        sink.stopf(msg::STOP_DRIVE_FAULT, now_ns, "%s in fault (statusword 0x%04X)", sink.label(config_->axes[i]),
                   drive.statusword());
      }
    }
  } else if (!Cia402Axis::is_fault(drive.state())) {
    w.fault_reported = false;
  }
}

void Supervisor::on_command(std::int64_t now_ns) noexcept {
  if (!have_command_ || now_ns - last_command_ns_ > command_timeout_ns_) stream_start_ns_ = now_ns;
  have_command_ = true;
  last_command_ns_ = now_ns;
}

void Supervisor::check_command(bool active, std::int64_t now_ns, ServoSink& sink) noexcept {
  if (active && (!have_command_ || now_ns - last_command_ns_ > command_timeout_ns_)) {
    sink.stopf(msg::STOP_STALE_INPUT, now_ns, "no joint command for %.0f ms (deadline %.0f ms)",
               have_command_ ? static_cast<double>(now_ns - last_command_ns_) * 1e-6 : 0.0,
               config_->command_timeout_s * 1e3);
  }
}

bool Supervisor::stream_fresh(std::int64_t now_ns) const noexcept {
  return have_command_ && now_ns - last_command_ns_ <= command_timeout_ns_ &&
         now_ns - stream_start_ns_ >= resume_fresh_ns_;
}

}  // namespace dtr::joint_servo
