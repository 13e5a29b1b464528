#include "dtr/joint_servo/servo_master.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "dtr/canopen/bus_error.hpp"
#include "dtr/canopen/emcy.hpp"
#include "dtr/canopen/heartbeat.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/canopen/pdo.hpp"
#include "dtr/canopen/sdo.hpp"
#include "dtr/canopen/sync.hpp"
#include "dtr/common/message_validation.hpp"

namespace dtr::joint_servo {

using namespace dtr::canopen;

namespace {

constexpr std::int64_t kMs = 1000000;
constexpr std::int64_t kBusOffRestartNs = 100 * kMs;   // wait before asking for a restart
// Shutdown: the quick-stop ramp's own time (max_velocity / quick_stop_deceleration) plus this
// margin at most; an axis below kShutdownRestVelocity (rad/s, m/s) is at rest.
constexpr double kShutdownRampMarginS = 0.2;
constexpr const char* kStartStopDetail = "joint_servo started: the drives stay disabled until the operator's reset";
constexpr double kShutdownRestVelocity = 0.005;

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

bool is_fault(Cia402State s) noexcept {
  return s == Cia402State::kFault || s == Cia402State::kFaultReactionActive;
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

void copy_text(char* dst, std::size_t size, const char* src) noexcept {
  std::snprintf(dst, size, "%s", src);
}

}  // namespace

ServoMaster::ServoMaster(const JointServoConfig& config, std::string self_name)
    : config_(config),
      self_name_(std::move(self_name)),
      cycle_ns_(static_cast<std::int64_t>(1e9 / config.cycle_hz)),
      command_timeout_ns_(static_cast<std::int64_t>(config.command_timeout_s * 1e9)),
      transition_timeout_ns_(static_cast<std::int64_t>(config.transition_timeout_s * 1e9)),
      heartbeat_timeout_ns_(static_cast<std::int64_t>(config.heartbeat_timeout_ms) * kMs),
      stops_(self_name_.c_str()) {
  const std::size_t buses = config_.buses.size();
  tx_.reserve(buses);
  for (std::size_t b = 0; b < buses; ++b) tx_.emplace_back(256);
  for (auto& row : axis_of_) row.fill(-1);
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    Axis& a = axes_[i];
    a.cfg = &config_.axes[i];
    a.index = i;
    a.plan = build_boot_plan(config_, *a.cfg);
    a.sdo = SdoClient(a.cfg->node_id, static_cast<std::int64_t>(config_.sdo_timeout_s * 1e9),
                      config_.sdo_retries);
    axis_of_[static_cast<std::size_t>(a.cfg->bus)][a.cfg->node_id] = static_cast<std::int8_t>(i);
  }
  for (std::size_t n = 0; n < config_.rpdos.size(); ++n) rpdo_maps_[n] = config_.rpdo_mapping(n);
  for (std::size_t n = 0; n < config_.tpdos.size(); ++n) tpdo_maps_[n] = config_.tpdo_mapping(n);
  state_msg_.header().source(self_name_.substr(0, 31));
  // A servo that starts (the first start, or a restart after a crash or a kill) comes up
  // stopped: the drives are not enabled into motion until the operator's reset (docs/safety.md,
  // IEC 60204-1 9.2.5.4: no automatic restart). The stop is published like any other, so the
  // controller holds too; it is not counted in counters().stops (no event happened).
  stopped_ = true;
  stops_.raise_event(msg::STOP_INTERNAL, kStartStopDetail, 0);
  StopEvent s;
  s.command = msg::STOP_CMD_STOP;
  s.reason = msg::STOP_INTERNAL;
  copy_text(s.detail, sizeof s.detail, kStartStopDetail);
  stop_events_.push(s);
  event(ServoEvent::Level::kInfo, "start: stopped until the operator's reset (%s)", kStartStopDetail);
}

// ---- helpers ------------------------------------------------------------------------------

void ServoMaster::event(ServoEvent::Level level, const char* fmt, ...) noexcept {
  ServoEvent e;
  e.level = level;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(e.text, sizeof e.text, fmt, ap);
  va_end(ap);
  events_.push(e);
}

void ServoMaster::push(int bus, const CanFrame& f) noexcept {
  if (!tx_[static_cast<std::size_t>(bus)].push(f)) ++counters_.tx_overflow;
}

ServoMaster::Axis* ServoMaster::axis_for(int bus, std::uint8_t node) noexcept {
  if (bus < 0 || static_cast<std::size_t>(bus) >= kMaxBuses || node > 127) return nullptr;
  const std::int8_t i = axis_of_[static_cast<std::size_t>(bus)][node];
  return i < 0 ? nullptr : &axes_[static_cast<std::size_t>(i)];
}

const char* ServoMaster::axis_label(const Axis& a) noexcept {
  std::snprintf(label_, sizeof label_, "%s (bus %d, node %u)", a.cfg->name.c_str(), a.cfg->bus,
                a.cfg->node_id);
  return label_;
}

bool ServoMaster::axis_online(std::size_t i) const noexcept {
  const Axis& a = axes_[i];
  return a.boot == AxisBoot::kReady && !a.offline;
}

bool ServoMaster::take_bus_recovery_request(int bus) noexcept {
  const std::size_t b = static_cast<std::size_t>(bus);
  const bool r = bus_recovery_request_[b];
  bus_recovery_request_[b] = false;
  return r;
}

void ServoMaster::latch(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* fmt,
                        ...) noexcept {
  char text[128];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  if (stopped_) {
    // Already stopped (also after the reset, until the drives are enabled again): no second
    // reset needed. A cause that repeats every cycle (commands with the stop flag, a stream of stop requests)
    // is logged when it changes and at most once a second, not at the cycle rate.
    if (std::strcmp(text, while_stopped_text_) != 0 || now_ns - while_stopped_log_ns_ >= 1000 * kMs) {
      copy_text(while_stopped_text_, sizeof while_stopped_text_, text);
      while_stopped_log_ns_ = now_ns;
      event(ServoEvent::Level::kWarn, "while stopped: %s", text);
    }
    return;
  }
  stopped_ = true;
  stops_.raise_event(reason, text, now_ns);  // held until the operator's reset
  ++counters_.stops;
  if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) phase_ = Phase::kStopped;
  for (Axis& a : axes_) {
    a.stuck_since_ns = -1;
    a.escalated = false;
    a.resetting_fault = false;
  }
  event(ServoEvent::Level::kError, "STOP (%s): %s", stop_reason_name(reason), text);
  if (publish) {
    StopEvent s;
    s.command = msg::STOP_CMD_STOP;
    s.reason = reason;
    copy_text(s.detail, sizeof s.detail, text);
    stop_events_.push(s);
  }
}

// ---- inputs -------------------------------------------------------------------------------

void ServoMaster::on_frame(int bus, const CanFrame& f, std::int64_t now_ns) noexcept {
  if (bus < 0 || static_cast<std::size_t>(bus) >= tx_.size()) return;
  if (f.error) {
    on_error_frame(bus, f, now_ns);
    return;
  }
  if (f.extended || f.remote) return;
  const std::size_t b = static_cast<std::size_t>(bus);
  const std::uint32_t id = f.id;
  const std::uint8_t node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint32_t function = id & 0x780;
  Axis* a = axis_for(bus, node);
  if (a == nullptr) return;  // SYNC, NMT, our heartbeat, or a node we do not drive
  const bool from_drive = function == 0x700 || function == 0x080 || function == 0x580 ||
                          function == 0x180 || function == 0x280 || function == 0x380 ||
                          function == 0x480;
  if (!from_drive) return;  // our own RPDOs and SDO requests (the virtual bus echoes them)
  if (bus_off_[b]) {
    // Frames from the drives again: the controller is back on the bus.
    bus_off_[b] = false;
    bus_recovery_sent_[b] = false;
    event(ServoEvent::Level::kInfo, "bus %d: frames received again, bus-off is over", bus);
  }
  switch (function) {
    case 0x700: {  // heartbeat / boot-up
      std::uint8_t n = 0;
      NmtState s{};
      if (decode_heartbeat(f, n, s)) on_heartbeat(*a, s, now_ns);
      return;
    }
    case 0x080:
      on_emcy(*a, f);
      return;
    case 0x580:
      if (a->sdo.on_frame(f, now_ns, tx_[b])) boot_step(*a, now_ns);
      return;
    case 0x180: on_tpdo(*a, 0, f); return;
    case 0x280: on_tpdo(*a, 1, f); return;
    case 0x380: on_tpdo(*a, 2, f); return;
    case 0x480: on_tpdo(*a, 3, f); return;
    default: return;
  }
}

void ServoMaster::on_heartbeat(Axis& a, NmtState s, std::int64_t now_ns) noexcept {
  a.last_heartbeat_ns = now_ns;
  const NmtState before = a.nmt;
  a.nmt = s;
  if (s == NmtState::kBootUp) {
    if (a.boot == AxisBoot::kWaitBootUp || a.boot == AxisBoot::kReset) {
      a.boot = AxisBoot::kConfiguring;
      a.boot_step = 0;
      a.sdo.reset();
      event(ServoEvent::Level::kInfo, "%s: boot-up, configuring", axis_label(a));
      issue_boot_step(a, now_ns);
      return;
    }
    // A drive that boots by itself has lost its configuration (power loss, watchdog).
    if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) {
      ++counters_.reboots;
      if (a.boot == AxisBoot::kReady) {
        latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s rebooted (boot-up message): lost its configuration",
              axis_label(a));
      }
    }
    a.offline = false;
    a.have_status = false;
    a.boot = AxisBoot::kConfiguring;
    a.boot_step = 0;
    a.sdo.reset();
    issue_boot_step(a, now_ns);
    return;
  }
  if (a.boot == AxisBoot::kStarting && s == NmtState::kOperational) {
    a.boot = AxisBoot::kReady;
    a.missed_cycles = 0;
    a.last_heartbeat_ns = now_ns;
    event(ServoEvent::Level::kInfo, "%s: operational", axis_label(a));
  }
  if (a.boot == AxisBoot::kReady && s != NmtState::kOperational && before == NmtState::kOperational) {
    a.needs_boot = true;
    if (phase_ != Phase::kShutdown) {
      latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s left operational (heartbeat: %s)", axis_label(a),
            nmt_state_name(s));
    }
  }
}

void ServoMaster::on_emcy(Axis& a, const CanFrame& f) noexcept {
  std::uint8_t node = 0;
  Emcy e;
  if (!decode_emcy(f, node, e)) return;
  ++counters_.emcy;
  a.emcy_code = e.error_code;
  a.emcy_register = e.error_register;
  if (e.error_code == 0) {
    a.emcy_text[0] = '\0';
    event(ServoEvent::Level::kInfo, "%s: EMCY error reset", axis_label(a));
    return;
  }
  describe_emcy(e, a.emcy_text, sizeof a.emcy_text);
  event(ServoEvent::Level::kWarn, "%s: EMCY %s", axis_label(a), a.emcy_text);
}

void ServoMaster::on_tpdo(Axis& a, int n, const CanFrame& f) noexcept {
  const std::size_t un = static_cast<std::size_t>(n);
  if (un >= config_.tpdos.size()) return;
  std::int64_t values[kMaxPdoEntries] = {};
  if (!unpack_pdo(f, tpdo_maps_[un], values)) {
    event(ServoEvent::Level::kWarn, "%s: TPDO%d of %u bytes, mapping needs %u: ignored", axis_label(a),
          n + 1, f.dlc, tpdo_maps_[un].bytes());
    return;
  }
  const std::vector<PdoObject>& objects = config_.tpdos[un];
  // Implausible contents are not trusted (issue 18): a statusword that is no CiA 402 state,
  // or an actual velocity beyond kImplausibleVelocityFactor x max_velocity, is no
  // measurement of this drive (a foreign or corrupt frame). The whole TPDO is dropped and
  // counted; a drive that keeps sending such TPDOs misses its cycles and is lost
  // (tpdo_timeout_cycles), which stops the robot.
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const bool bad_status = objects[k] == PdoObject::kStatusword &&
        state_from_statusword(static_cast<std::uint16_t>(values[k])) == Cia402State::kUnknown;
    const bool bad_velocity = objects[k] == PdoObject::kVelocityActual &&
        std::fabs(static_cast<double>(values[k])) >
            kImplausibleVelocityFactor * a.cfg->max_velocity * std::fabs(a.cfg->velocity_counts_per_unit);
    if (bad_status || bad_velocity) {
      ++counters_.implausible_tpdos;
      event(ServoEvent::Level::kWarn, "%s: TPDO%d with an implausible %s (%lld): dropped", axis_label(a),
            n + 1, bad_status ? "statusword" : "velocity", static_cast<long long>(values[k]));
      return;
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    switch (objects[k]) {
      case PdoObject::kStatusword:
        a.statusword = static_cast<std::uint16_t>(values[k]);
        a.state = state_from_statusword(a.statusword);
        a.have_status = true;
        break;
      case PdoObject::kPositionActual: a.position = values[k]; break;
      case PdoObject::kVelocityActual: a.velocity = values[k]; break;
      case PdoObject::kTorqueActual: a.torque = values[k]; break;
      case PdoObject::kErrorCode: a.drive_error_code = static_cast<std::uint16_t>(values[k]); break;
      default: break;
    }
  }
  a.tpdo_seen[un] = true;
}

void ServoMaster::on_error_frame(int bus, const CanFrame& f, std::int64_t now_ns) noexcept {
  const std::size_t b = static_cast<std::size_t>(bus);
  const BusErrorInfo e = decode_error_frame(f);
  ++counters_.bus_errors;
  char text[96];
  describe_bus_error(e, text, sizeof text);
  if (e.bus_off) {
    if (!bus_off_[b]) {
      bus_off_[b] = true;
      bus_off_since_ns_[b] = now_ns;
      bus_recovery_sent_[b] = false;
    }
    latch(msg::STOP_BUS_FAULT, true, now_ns, "bus %d (%s): %s", bus, config_.buses[b].c_str(), text);
    return;
  }
  if (e.restarted) {
    bus_off_[b] = false;
    event(ServoEvent::Level::kInfo, "bus %d: controller restarted after bus-off", bus);
    return;
  }
  if (e.has_state && e.state == BusState::kErrorPassive) {
    ++counters_.error_passive;
    event(ServoEvent::Level::kWarn, "bus %d (%s): error-passive: %s", bus, config_.buses[b].c_str(), text);
    return;
  }
  // Other error frames (no ack, protocol errors...) can come by the thousand: counted, and
  // logged at most once a second.
  if (last_error_frame_log_ns_ == 0 || now_ns - last_error_frame_log_ns_ >= 1000 * kMs) {
    last_error_frame_log_ns_ = now_ns;
    event(ServoEvent::Level::kWarn, "bus %d: error frame: %s (%llu bus errors so far)", bus, text,
          static_cast<unsigned long long>(counters_.bus_errors));
  }
}

void ServoMaster::on_transport_error(int bus, const char* what, std::int64_t now_ns) noexcept {
  ++counters_.bus_errors;
  latch(msg::STOP_BUS_FAULT, true, now_ns, "bus %d (%s): %s", bus,
        config_.buses[static_cast<std::size_t>(bus)].c_str(), what);
}

void ServoMaster::on_command(const msg::JointCommand& c, std::int64_t now_ns) noexcept {
  ++counters_.commands;
  const msg::ControlMode expected = config_.mode == DriveMode::kCst ? msg::MODE_TORQUE : msg::MODE_VELOCITY;
  const auto& values = config_.mode == DriveMode::kCst ? c.torque() : c.velocity();
  bool finite = true;
  for (double v : values) finite = finite && std::isfinite(v);
  if (!finite || c.mode() != expected) {
    ++counters_.invalid_commands;
    have_command_ = false;
    if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) {
      if (!finite) {
        latch(msg::STOP_INVALID_INPUT, true, now_ns, "joint command with a non-finite target");
      } else {
        latch(msg::STOP_INVALID_INPUT, true, now_ns, "joint command in mode %u, the drives run in %s",
              c.mode(), config_.mode == DriveMode::kCst ? "cst (torque)" : "csv (velocity)");
      }
    }
    return;
  }
  if (c.stop()) {
    have_command_ = false;
    if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) {
      latch(msg::STOP_OPERATOR, true, now_ns, "joint command with the stop flag (from %s)",
            c.header().source().c_str());
    }
    return;
  }
  if (!have_command_ || now_ns - last_command_ns_ > command_timeout_ns_) stream_start_ns_ = now_ns;
  have_command_ = true;
  last_command_ns_ = now_ns;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const double limit = config_.mode == DriveMode::kCst ? config_.axes[i].max_torque : config_.axes[i].max_velocity;
    double v = values[i];
    if (std::fabs(v) > limit) {
      ++counters_.clamped_targets;
      v = std::clamp(v, -limit, limit);
    }
    command_[i] = v;
  }
}

void ServoMaster::on_stop_request(const msg::StopRequest& r, std::int64_t now_ns) noexcept {
  // The protocol is the StopLatch's (docs/safety.md); acts now, the stamp is not read.
  const char* source = r.header().source().c_str();
  const StopAction action = stops_.on_request(r, now_ns);
  switch (action) {
    case StopAction::kIgnored:  // our own publication
    case StopAction::kCleared:  // the source withdrew its request (the enable checks the rest)
      return;
    case StopAction::kStopped:
    case StopAction::kOverflow:
      if (phase_ == Phase::kBoot || phase_ == Phase::kShutdown) return;  // held by the latch: blocks the enable
      if (stopped_ && !stops_.own_active()) {
        // A stop request after the operator's reset (before the re-enable): what the reset
        // acknowledged is not this one, so it needs a new reset.
        char text[128];
        std::snprintf(text, sizeof text, "stop request from %.31s after the reset: %.60s", source, r.detail().c_str());
        stops_.raise_event(r.reason() == msg::STOP_NONE ? msg::STOP_OPERATOR : r.reason(), text, now_ns);
        event(ServoEvent::Level::kWarn, "%s (a new reset is needed)", text);
        return;
      }
      latch(r.reason() == msg::STOP_NONE ? msg::STOP_OPERATOR : r.reason(), false, now_ns,
            "stop request from %s: %s", source, r.detail().c_str());
      return;
    case StopAction::kResetRefusedSource:
    case StopAction::kResetRefusedCause:
      ++counters_.resets_refused;
      event(ServoEvent::Level::kWarn, "%s", stops_.refusal());
      return;
    case StopAction::kReset:
      break;
  }
  // The operator's reset. It released our stop if one was held (a reset while running, or a
  // second one, changes nothing).
  if (stops_.take_own_released() && stopped_) {
    ++counters_.resets;
    event(ServoEvent::Level::kInfo, "reset from %s: re-enable once every drive is ready and fresh commands flow",
          source);
    for (Axis& a : axes_) {
      if (a.needs_boot || a.offline || a.boot == AxisBoot::kFailed) {
        a.needs_boot = false;
        start_boot(a, now_ns);
      }
    }
  }
}

void ServoMaster::request_shutdown() noexcept {
  if (phase_ == Phase::kShutdown) return;
  phase_ = Phase::kShutdown;
  shutdown_stage_ = 0;
  shutdown_deadline_ns_ = 0;
  event(ServoEvent::Level::kInfo, "shutdown: quick stop, disable, release the drives");
}

// ---- boot ---------------------------------------------------------------------------------

void ServoMaster::start_boot(Axis& a, std::int64_t now_ns) noexcept {
  a.boot = AxisBoot::kWaitBootUp;
  a.boot_deadline_ns = now_ns + static_cast<std::int64_t>(config_.bootup_timeout_s * 1e9);
  a.offline = false;
  a.have_status = false;
  a.state = Cia402State::kUnknown;
  a.sdo.reset();
  push(a.cfg->bus, encode_nmt(NmtCommand::kResetNode, a.cfg->node_id));
}

void ServoMaster::boot_failed(Axis& a, const char* why, std::int64_t now_ns) noexcept {
  a.boot = AxisBoot::kFailed;
  a.needs_boot = true;
  char text[sizeof boot_error_];
  std::snprintf(text, sizeof text, "%s: %s", axis_label(a), why);
  event(ServoEvent::Level::kError, "boot: %s", text);
  if (phase_ == Phase::kBoot) {
    if (boot_status_ != BootStatus::kFailed) copy_text(boot_error_, sizeof boot_error_, text);  // the first
    boot_status_ = BootStatus::kFailed;
  } else if (phase_ != Phase::kShutdown) {
    latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%.120s", text);
  }
}

void ServoMaster::issue_boot_step(Axis& a, std::int64_t now_ns) noexcept {
  FrameQueue& out = tx_[static_cast<std::size_t>(a.cfg->bus)];
  a.verifying = false;
  if (a.boot_step >= a.plan.size()) {
    a.boot = AxisBoot::kStarting;
    a.boot_deadline_ns = now_ns + 3 * static_cast<std::int64_t>(config_.heartbeat_ms) * kMs + 100 * kMs;
    push(a.cfg->bus, encode_nmt(NmtCommand::kStart, a.cfg->node_id));
    return;
  }
  const BootStep& s = a.plan[a.boot_step];
  if (s.op == BootStep::Op::kWrite) {
    a.sdo.download(s.index, s.subindex, s.value, s.size, now_ns, out);
  } else {
    a.sdo.upload(s.index, s.subindex, now_ns, out);
  }
}

// Called after an SDO answer (from on_frame) and every step (timeouts). A write is followed by
// the upload of the same object (a.verifying) and the comparison.
void ServoMaster::boot_step(Axis& a, std::int64_t now_ns) noexcept {
  if (a.boot != AxisBoot::kConfiguring) return;
  const SdoClient::Status st = a.sdo.status();
  if (st == SdoClient::Status::kBusy || st == SdoClient::Status::kIdle) return;
  const BootStep& s = a.plan[a.boot_step];
  const std::uint32_t size_mask = s.size >= 4 || s.size == 0 ? 0xFFFFFFFFu : (1u << (8 * s.size)) - 1u;
  char why[320];
  if (st == SdoClient::Status::kFailed) {
    if (s.op == BootStep::Op::kRead) {
      event(ServoEvent::Level::kDebug, "%s: %s not readable: %s", axis_label(a), s.what, a.sdo.error());
    } else if (s.op == BootStep::Op::kWrite && !a.verifying && s.skip_if_absent &&
               is_absent_abort(a.sdo.abort_code())) {
      event(ServoEvent::Level::kInfo, "%s: %s skipped: the drive has no 0x%04X:%02X (abort 0x%08X), nothing to disable",
            axis_label(a), s.what, s.index, s.subindex, a.sdo.abort_code());
    } else if (a.verifying) {
      std::snprintf(why, sizeof why, "%s: written, but the read back failed: %s", s.what, a.sdo.error());
      boot_failed(a, why, now_ns);
      return;
    } else {
      std::snprintf(why, sizeof why, "%s: %s%s", s.what, a.sdo.error(),
                    is_absent_abort(a.sdo.abort_code()) ? s.if_absent : "");
      boot_failed(a, why, now_ns);
      return;
    }
  } else if (s.op == BootStep::Op::kWrite && !a.verifying) {
    // Written: read it back.
    a.sdo.reset();
    a.sdo.upload(s.index, s.subindex, now_ns, tx_[static_cast<std::size_t>(a.cfg->bus)]);
    a.verifying = true;
    return;
  } else if (s.op == BootStep::Op::kWrite) {
    const std::uint32_t mask = size_mask & s.compare_mask;
    const std::uint32_t got = a.sdo.value() & size_mask;
    if ((got & mask) != (s.value & mask)) {
      std::snprintf(why, sizeof why,
                    "%s: wrote %u (0x%08X) to 0x%04X:%02X, read back %u (0x%08X): the drive did not take the value",
                    s.what, s.value & size_mask, s.value & size_mask, s.index, s.subindex, got, got);
      boot_failed(a, why, now_ns);
      return;
    }
  } else if (s.op == BootStep::Op::kCheck) {
    const std::uint32_t got = a.sdo.value() & size_mask;
    if (got != s.value) {
      std::snprintf(why, sizeof why, "%s is 0x%08X, the configuration expects 0x%08X (wrong drive or node id?)",
                    s.what, got, s.value);
      boot_failed(a, why, now_ns);
      return;
    }
  } else if (s.op == BootStep::Op::kRead) {
    if (s.index == od::kDeviceName) {
      char name[SdoClient::kMaxUpload + 1];
      const std::size_t n = std::min(a.sdo.size(), SdoClient::kMaxUpload);
      std::memcpy(name, a.sdo.data(), n);
      name[n] = '\0';
      event(ServoEvent::Level::kInfo, "%s: device name '%s'", axis_label(a), name);
    } else {
      event(ServoEvent::Level::kDebug, "%s: %s 0x%08X", axis_label(a), s.what, a.sdo.value());
    }
  }
  a.sdo.reset();
  ++a.boot_step;
  issue_boot_step(a, now_ns);
}

// ---- the cycle ----------------------------------------------------------------------------

void ServoMaster::step(std::int64_t now_ns, std::int64_t wall_ns) noexcept {
  wall_offset_ns_ = wall_ns - now_ns;
  ++counters_.cycles;
  for (std::size_t b = 0; b < tx_.size(); ++b) frames_last_cycle_[b] = tx_[b].size();

  if (!started_) {
    started_ = true;
    next_master_heartbeat_ns_ = now_ns;
    event(ServoEvent::Level::kInfo, "boot: NMT reset of the 7 drives");
    for (Axis& a : axes_) start_boot(a, now_ns);
  }

  // TPDOs of the previous SYNC.
  if (sync_sent_) {
    for (Axis& a : axes_) {
      if (a.boot != AxisBoot::kReady || a.offline) {
        a.tpdo_seen.fill(false);
        continue;
      }
      bool all = true;
      for (std::size_t n = 0; n < config_.tpdos.size(); ++n) all = all && a.tpdo_seen[n];
      a.tpdo_seen.fill(false);
      if (all) {
        a.missed_cycles = 0;
        check_feedback(a, now_ns);
        continue;
      }
      ++counters_.tpdo_missed;
      if (++a.missed_cycles > config_.tpdo_timeout_cycles && phase_ != Phase::kShutdown) {
        a.offline = true;
        a.needs_boot = true;
        latch(msg::STOP_PEER_LOST, true, now_ns, "%s: no TPDO for %d SYNC cycles", axis_label(a),
              a.missed_cycles);
      }
    }
  }

  // Boot state machines (SDO timeouts, boot-up and start deadlines).
  for (Axis& a : axes_) {
    FrameQueue& out = tx_[static_cast<std::size_t>(a.cfg->bus)];
    switch (a.boot) {
      case AxisBoot::kWaitBootUp:
        if (now_ns > a.boot_deadline_ns) {
          char why[128];
          std::snprintf(why, sizeof why, "no boot-up message within %.1f s after NMT reset (drive off, wrong node id or bus?)",
                        config_.bootup_timeout_s);
          boot_failed(a, why, now_ns);
        }
        break;
      case AxisBoot::kConfiguring:
        a.sdo.step(now_ns, out);
        boot_step(a, now_ns);
        break;
      case AxisBoot::kStarting:
        if (a.have_status) {  // TPDOs flow: it is operational
          a.boot = AxisBoot::kReady;
          a.missed_cycles = 0;
          a.last_heartbeat_ns = now_ns;
          event(ServoEvent::Level::kInfo, "%s: operational", axis_label(a));
        } else if (now_ns > a.boot_deadline_ns) {
          boot_failed(a, "no heartbeat in state operational and no TPDO after NMT start", now_ns);
        }
        break;
      default:
        break;
    }
    if (a.boot == AxisBoot::kStarting || a.boot == AxisBoot::kReady) sync_enabled_ = !tx_.empty();
  }

  if (phase_ == Phase::kBoot) {
    bool all_ready = true;
    for (const Axis& a : axes_) all_ready = all_ready && a.boot == AxisBoot::kReady;
    if (boot_status_ != BootStatus::kFailed && all_ready) {
      boot_status_ = BootStatus::kReady;
      phase_ = stopped_ ? Phase::kStopped : Phase::kIdle;
      event(ServoEvent::Level::kInfo, "boot: the 7 drives are configured and operational");
      if (stopped_ && stops_.own_active() && std::strcmp(stops_.own_detail(), kStartStopDetail) == 0) {
        // The start's stop again, now that the servo is up: the first one went out before
        // any reader had matched the new writer, and a transient-local sample written that
        // early is not always delivered (seen with Fast DDS 2.9 on loopback).
        StopEvent again;
        again.command = msg::STOP_CMD_STOP;
        again.reason = msg::STOP_INTERNAL;
        copy_text(again.detail, sizeof again.detail, kStartStopDetail);
        stop_events_.push(again);
      }
    }
  }

  if (phase_ == Phase::kShutdown) {
    shutdown_step(now_ns);
  } else if (phase_ != Phase::kBoot) {
    supervise(now_ns);
    try_enable(now_ns);
  }
  drive_axes(now_ns);
  fill_joint_state(wall_ns);
  emit_cycle_frames(now_ns);
  if (sync_sent_) last_sync_wall_ns_ = wall_ns;
  for (std::size_t b = 0; b < tx_.size(); ++b) frames_last_cycle_[b] = tx_[b].size() - frames_last_cycle_[b];
}

void ServoMaster::check_feedback(Axis& a, std::int64_t now_ns) noexcept {
  // A moving axis's encoder changes every cycle (the configuration checks that
  // stale_feedback_velocity moves at least 10 increments in the window), and a velocity
  // estimate is never bit-for-bit constant while the position does not move. Position AND
  // velocity actual unchanged for stale_feedback_cycles complete TPDO sets, while the axis is
  // commanded (CSV) or measured above stale_feedback_velocity, is no measurement: a frozen
  // encoder or feedback buffer whose TPDOs go on (the controller would act on it blindly).
  // Only while following: a stopped axis rests, and a drive that is enabling has no command.
  const bool unchanged = a.have_last_feedback && a.position == a.last_position && a.velocity == a.last_velocity;
  a.last_position = a.position;
  a.last_velocity = a.velocity;
  a.have_last_feedback = true;
  const bool following = phase_ == Phase::kEnabled && !stopped_ && a.state == Cia402State::kOperationEnabled;
  const double measured = std::fabs(static_cast<double>(a.velocity) / a.cfg->velocity_counts_per_unit);
  const double commanded = config_.mode == DriveMode::kCsv ? std::fabs(command_[a.index]) : 0.0;
  const double moving = std::max(measured, commanded);
  if (!following || !unchanged || !(moving >= config_.stale_feedback_velocity)) {
    a.stale_cycles = 0;
    return;
  }
  if (++a.stale_cycles < config_.stale_feedback_cycles) return;
  a.stale_cycles = 0;
  ++counters_.stale_feedback;
  latch(msg::STOP_SENSOR_FAULT, true, now_ns,
        "%s: feedback frozen (position, velocity unchanged %d cycles; commanded %.2f, measured %.2f)",
        axis_label(a), config_.stale_feedback_cycles, commanded, measured);
}

void ServoMaster::supervise(std::int64_t now_ns) noexcept {
  for (Axis& a : axes_) {
    if (a.boot != AxisBoot::kReady) continue;
    if (!a.offline && now_ns - a.last_heartbeat_ns > heartbeat_timeout_ns_) {
      a.offline = true;
      a.needs_boot = true;
      ++counters_.heartbeats_lost;
      latch(msg::STOP_PEER_LOST, true, now_ns, "%s: heartbeat lost (none for %u ms)", axis_label(a),
            config_.heartbeat_timeout_ms);
    }
    if (a.offline || !a.have_status) continue;
    if (is_fault(a.state) && !a.resetting_fault) {
      if (!a.fault_reported) {
        a.fault_reported = true;
        if (a.emcy_text[0] != '\0') {
          latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s in fault: EMCY %s", axis_label(a), a.emcy_text);
        } else {
          latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s in fault (statusword 0x%04X)", axis_label(a),
                a.statusword);
        }
      }
    } else if (!is_fault(a.state)) {
      a.fault_reported = false;
    }
  }
  for (std::size_t b = 0; b < tx_.size(); ++b) {
    if (bus_off_[b] && !bus_recovery_sent_[b] && now_ns - bus_off_since_ns_[b] >= kBusOffRestartNs) {
      bus_recovery_sent_[b] = true;
      bus_recovery_request_[b] = true;
      event(ServoEvent::Level::kWarn, "bus %zu: asking for a controller restart after bus-off", b);
    }
  }
  if ((phase_ == Phase::kEnabling || phase_ == Phase::kEnabled) && !stopped_ &&
      (!have_command_ || now_ns - last_command_ns_ > command_timeout_ns_)) {
    latch(msg::STOP_STALE_INPUT, true, now_ns, "no joint command for %.0f ms (deadline %.0f ms)",
          have_command_ ? static_cast<double>(now_ns - last_command_ns_) * 1e-6 : 0.0,
          config_.command_timeout_s * 1e3);
  }
}

bool ServoMaster::stream_fresh(std::int64_t now_ns) const noexcept {
  return have_command_ && now_ns - last_command_ns_ <= command_timeout_ns_ &&
         now_ns - stream_start_ns_ >= static_cast<std::int64_t>(config_.resume_fresh_s * 1e9);
}

bool ServoMaster::commands_small() const noexcept {
  for (double v : command_) {
    if (std::fabs(v) > config_.resume_max_velocity) return false;
  }
  return true;
}

void ServoMaster::try_enable(std::int64_t now_ns) noexcept {
  if (phase_ != Phase::kIdle && phase_ != Phase::kStopped) return;
  if (stops_.active() || !stream_fresh(now_ns)) return;  // own stop not reset, others' requests
  for (const Axis& a : axes_) {
    if (a.boot != AxisBoot::kReady || a.offline || !a.have_status) return;
  }
  for (std::size_t b = 0; b < tx_.size(); ++b) {
    if (bus_off_[b]) return;
  }
  if (config_.mode == DriveMode::kCsv && !commands_small()) return;  // no jump at re-enable
  if (stopped_) {
    stopped_ = false;
    StopEvent s;
    s.command = msg::STOP_CMD_CLEAR_OWN;
    s.reason = stops_.own_reason();
    copy_text(s.detail, sizeof s.detail, "cleared: reset received and fresh joint commands");
    stop_events_.push(s);
    event(ServoEvent::Level::kInfo, "stop cleared: enabling the drives");
  } else {
    event(ServoEvent::Level::kInfo, "fresh joint commands: enabling the drives");
  }
  phase_ = Phase::kEnabling;
  for (Axis& a : axes_) {
    a.resetting_fault = is_fault(a.state);
    a.fault_reported = false;
    a.stuck_since_ns = -1;
    a.escalated = false;
  }
}

void ServoMaster::drive_axes(std::int64_t now_ns) noexcept {
  bool all_enabled = true;
  for (Axis& a : axes_) {
    Cia402Goal goal = Cia402Goal::kDisabled;
    switch (phase_) {
      case Phase::kEnabling:
      case Phase::kEnabled: goal = Cia402Goal::kEnabled; break;
      case Phase::kStopped:
        goal = (config_.stop_mode == StopMode::kZeroVelocity && a.state == Cia402State::kOperationEnabled)
                   ? Cia402Goal::kEnabled
                   : Cia402Goal::kQuickStop;
        break;
      // Shutdown: quick stop until every axis rests, then disable (never disable a moving axis:
      // without power it coasts into the partner).
      case Phase::kShutdown: goal = shutdown_stage_ == 0 ? Cia402Goal::kQuickStop : Cia402Goal::kDisabled; break;
      default: goal = Cia402Goal::kDisabled; break;
    }
    const Cia402Step s = next_controlword(a.state, goal, a.controlword);
    std::uint16_t cw = s.controlword;
    if (!a.have_status || a.boot != AxisBoot::kReady) cw = kCwDisableVoltage;
    if (a.escalated && goal == Cia402Goal::kQuickStop) cw = kCwDisableVoltage;
    if (a.resetting_fault && !is_fault(a.state)) a.resetting_fault = false;
    if (s.at_goal || !a.have_status || a.offline || a.boot != AxisBoot::kReady) {
      a.stuck_since_ns = -1;
    } else if (a.stuck_since_ns < 0 || a.state != a.watched_state || goal != a.watched_goal) {
      a.watched_state = a.state;
      a.watched_goal = goal;
      a.stuck_since_ns = now_ns;
    } else if (now_ns - a.stuck_since_ns > transition_timeout_ns_) {
      a.stuck_since_ns = -1;
      if (goal == Cia402Goal::kEnabled) {
        latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s refused '%s' in state '%s' (statusword 0x%04X) for %.1f s",
              axis_label(a), controlword_name(cw), cia402_state_name(a.state), a.statusword,
              config_.transition_timeout_s);
      } else if (goal == Cia402Goal::kQuickStop && !a.escalated) {
        a.escalated = true;
        event(ServoEvent::Level::kError, "%s did not reach quick stop from '%s': disable voltage", axis_label(a),
              cia402_state_name(a.state));
      }
    }
    a.controlword = cw;
    if (a.state != Cia402State::kOperationEnabled || !axis_online(a.index)) all_enabled = false;

    // Targets: the commands only while every drive follows; otherwise zero.
    const bool follow = phase_ == Phase::kEnabled && !stopped_;
    const double cmd = follow ? command_[a.index] : 0.0;
    if (config_.mode == DriveMode::kCst) {
      a.target_velocity = 0;
      a.target_torque = static_cast<std::int64_t>(std::llround(1000.0 * cmd / a.cfg->rated_torque));
    } else {
      a.target_velocity = static_cast<std::int64_t>(std::llround(cmd * a.cfg->velocity_counts_per_unit));
      a.target_torque = 0;
    }
  }
  if (phase_ == Phase::kEnabling && all_enabled) {
    phase_ = Phase::kEnabled;
    event(ServoEvent::Level::kInfo, "the 7 drives are in operation enabled: following the joint commands");
  } else if (phase_ == Phase::kEnabled && !all_enabled && !stopped_) {
    latch(msg::STOP_DRIVE_FAULT, true, now_ns, "a drive left operation enabled");
  }
}

void ServoMaster::emit_cycle_frames(std::int64_t now_ns) noexcept {
  sync_sent_ = false;
  if (sync_enabled_) {
    for (Axis& a : axes_) {
      if (a.boot != AxisBoot::kReady && a.boot != AxisBoot::kStarting) continue;
      for (std::size_t n = 0; n < config_.rpdos.size(); ++n) {
        std::int64_t values[kMaxPdoEntries] = {};
        const std::vector<PdoObject>& objects = config_.rpdos[n];
        for (std::size_t k = 0; k < objects.size(); ++k) {
          switch (objects[k]) {
            case PdoObject::kControlword: values[k] = a.controlword; break;
            case PdoObject::kTargetVelocity: values[k] = a.target_velocity; break;
            case PdoObject::kTargetTorque: values[k] = a.target_torque; break;
            default: break;
          }
        }
        push(a.cfg->bus, pack_pdo(rpdo_cob_id(static_cast<int>(n), a.cfg->node_id), rpdo_maps_[n], values));
      }
    }
    for (std::size_t b = 0; b < tx_.size(); ++b) push(static_cast<int>(b), encode_sync());
    sync_sent_ = true;
  }
  // The master heartbeat, from the cycle: a hung or dead servo stops it, and the drives'
  // consumers (0x1016) stop the axes. Sent on the cycle nearest to its due time (half a cycle
  // early at most), so that a period of one cycle gives one heartbeat every cycle whatever
  // the wake-up jitter, and never two heartbeats closer than half a cycle.
  if (config_.master_heartbeat_ms > 0 && now_ns + cycle_ns_ / 2 >= next_master_heartbeat_ns_) {
    const std::int64_t period = static_cast<std::int64_t>(config_.master_heartbeat_ms) * kMs;
    next_master_heartbeat_ns_ += period;
    if (next_master_heartbeat_ns_ <= now_ns) next_master_heartbeat_ns_ = now_ns + period;
    ++counters_.master_heartbeats;
    for (std::size_t b = 0; b < tx_.size(); ++b) {
      push(static_cast<int>(b), encode_heartbeat(config_.master_node_id, NmtState::kOperational));
    }
  }
}

void ServoMaster::fill_joint_state(std::int64_t wall_ns) noexcept {
  msg::JointState& m = state_msg_;
  m.header().stamp_ns(last_sync_wall_ns_ != 0 ? last_sync_wall_ns_ : wall_ns);
  for (const Axis& a : axes_) {
    const std::size_t i = a.index;
    const AxisConfig& c = *a.cfg;
    const bool online = axis_online(i) && a.have_status;
    m.position()[i] = static_cast<double>(static_cast<std::int32_t>(a.position)) / c.position_counts_per_unit;
    m.velocity()[i] = static_cast<double>(a.velocity) / c.velocity_counts_per_unit;
    m.effort()[i] = static_cast<double>(a.torque) * c.rated_torque / 1000.0;
    m.drive_state()[i] = online ? to_drive_state(a.state) : msg::DRIVE_OFFLINE;
    m.statusword()[i] = a.statusword;
    m.error_code()[i] = a.emcy_code != 0 ? a.emcy_code : a.drive_error_code;
  }
}

void ServoMaster::shutdown_step(std::int64_t now_ns) noexcept {
  switch (shutdown_stage_) {
    case 0: {  // quick stop: every axis ramps to rest on its own 0x6085 ramp, bounded in time
      if (shutdown_deadline_ns_ == 0) {
        // The longest ramp from the fastest the axis may go, plus the drive's reaction and the
        // last TPDOs (docs/joint_servo.md "Shutdown").
        double ramp_s = 0.0;
        for (const Axis& a : axes_) {
          ramp_s = std::max(ramp_s, a.cfg->max_velocity / a.cfg->quick_stop_deceleration);
        }
        shutdown_deadline_ns_ = now_ns + static_cast<std::int64_t>((ramp_s + kShutdownRampMarginS) * 1e9);
      }
      bool all_rest = true;
      for (const Axis& a : axes_) {
        if (!axis_online(a.index) || !a.have_status) continue;
        const double v = std::fabs(static_cast<double>(a.velocity) / a.cfg->velocity_counts_per_unit);
        const bool ramping = a.state == Cia402State::kOperationEnabled ||
                             a.state == Cia402State::kFaultReactionActive ||
                             (a.state == Cia402State::kQuickStopActive && v > kShutdownRestVelocity);
        if (ramping) all_rest = false;
      }
      if (all_rest || now_ns > shutdown_deadline_ns_) {
        if (!all_rest) event(ServoEvent::Level::kWarn, "shutdown: not every axis at rest within the quick-stop ramp's time: disabling");
        shutdown_stage_ = 1;
        shutdown_deadline_ns_ = now_ns + transition_timeout_ns_;
        event(ServoEvent::Level::kInfo, "shutdown: the axes are at rest: disable");
      }
      break;
    }
    case 1: {  // disable (the axes are at rest)
      bool all_disabled = true;
      for (const Axis& a : axes_) {
        if (!axis_online(a.index) || !a.have_status) continue;
        if (a.state != Cia402State::kSwitchOnDisabled && !is_fault(a.state) &&
            a.state != Cia402State::kNotReadyToSwitchOn) {
          all_disabled = false;
        }
      }
      if (all_disabled || now_ns > shutdown_deadline_ns_) {
        if (!all_disabled) event(ServoEvent::Level::kWarn, "shutdown: not every drive disabled in time");
        shutdown_stage_ = 2;
        shutdown_deadline_ns_ = now_ns + static_cast<std::int64_t>((config_.sdo_retries + 1) * config_.sdo_timeout_s * 1e9) + 10 * kMs;
        for (Axis& a : axes_) {
          a.sdo.reset();
          if (config_.master_timeout_ms > 0 && axis_online(a.index)) {
            a.sdo.download(od::kConsumerHeartbeat, 1, 0, 4, now_ns, tx_[static_cast<std::size_t>(a.cfg->bus)]);
          }
        }
      }
      break;
    }
    case 2: {  // stop the drives' consumer of our heartbeat (we are leaving)
      bool busy = false;
      for (Axis& a : axes_) {
        a.sdo.step(now_ns, tx_[static_cast<std::size_t>(a.cfg->bus)]);
        busy = busy || a.sdo.status() == SdoClient::Status::kBusy;
      }
      if (!busy || now_ns > shutdown_deadline_ns_) {
        for (Axis& a : axes_) push(a.cfg->bus, encode_nmt(NmtCommand::kEnterPreOperational, a.cfg->node_id));
        sync_enabled_ = false;
        shutdown_stage_ = 3;
        shutdown_done_ = true;
        event(ServoEvent::Level::kInfo, "shutdown: drives disabled and pre-operational");
      }
      break;
    }
    default:
      break;
  }
}

}  // namespace dtr::joint_servo
