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

void copy_text(char* dst, std::size_t size, const char* src) noexcept {
  std::snprintf(dst, size, "%s", src);
}

bool is_fault(Cia402State s) noexcept { return Cia402Axis::is_fault(s); }

}  // namespace

ServoMaster::ServoMaster(const JointServoConfig& config, std::string self_name)
    : config_(config),
      self_name_(std::move(self_name)),
      cycle_ns_(static_cast<std::int64_t>(1e9 / config.cycle_hz)),
      transition_timeout_ns_(static_cast<std::int64_t>(config.transition_timeout_s * 1e9)),
      supervisor_(config_),
      stops_(self_name_.c_str()) {
  const std::size_t buses = config_.buses.size();
  tx_.reserve(buses);
  for (std::size_t b = 0; b < buses; ++b) tx_.emplace_back(256);
  for (auto& row : axis_of_) row.fill(-1);
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    Axis& a = axes_[i];
    a.cfg = &config_.axes[i];
    a.index = i;
    a.boot = BootSequencer(config_, *a.cfg);
    a.drive = Cia402Axis(*a.cfg, config_.transition_timeout_s);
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

void ServoMaster::Sink::stop(msg::StopReason reason, std::int64_t now_ns, const char* text) noexcept {
  master_.latch_text(reason, true, now_ns, text);
}

void ServoMaster::Sink::log(ServoEvent::Level level, const char* text) noexcept {
  ServoEvent e;
  e.level = level;
  copy_text(e.text, sizeof e.text, text);
  master_.events_.push(e);
}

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
  if (!tx_[static_cast<std::size_t>(bus)].push(f)) ++sink_.counters().tx_overflow;
}

ServoMaster::Axis* ServoMaster::axis_for(int bus, std::uint8_t node) noexcept {
  if (bus < 0 || static_cast<std::size_t>(bus) >= kMaxBuses || node > 127) return nullptr;
  const std::int8_t i = axis_of_[static_cast<std::size_t>(bus)][node];
  return i < 0 ? nullptr : &axes_[static_cast<std::size_t>(i)];
}

bool ServoMaster::axis_online(std::size_t i) const noexcept {
  return axes_[i].boot.ready() && !supervisor_.offline(i);
}

bool ServoMaster::take_bus_recovery_request(int bus) noexcept {
  const std::size_t b = static_cast<std::size_t>(bus);
  const bool r = bus_recovery_request_[b];
  bus_recovery_request_[b] = false;
  return r;
}

void ServoMaster::latch(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* fmt,
                        ...) noexcept {
  char text[ServoSink::kStopText];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  latch_text(reason, publish, now_ns, text);
}

void ServoMaster::latch_text(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* text) noexcept {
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
  ++sink_.counters().stops;
  if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) phase_ = Phase::kStopped;
  for (Axis& a : axes_) a.drive.clear_watch();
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
      supervisor_.on_emcy(a->index, f, sink_);
      return;
    case 0x580:
      if (a->boot.on_sdo_response(f, now_ns, tx_[b], sink_) == BootSequencer::Result::kFailed) {
        boot_failed(*a, a->boot.failure(), now_ns);
      }
      return;
    case 0x180:
    case 0x280:
    case 0x380:
    case 0x480: {
      const std::size_t n = (function - 0x180) / 0x100;
      if (n < config_.tpdos.size()) {
        a->drive.on_tpdo(static_cast<int>(n), f, config_.tpdos[n], tpdo_maps_[n], sink_);
      }
      return;
    }
    default: return;
  }
}

void ServoMaster::on_heartbeat(Axis& a, NmtState s, std::int64_t now_ns) noexcept {
  const NmtState before = supervisor_.on_heartbeat(a.index, s, now_ns);
  if (s == NmtState::kBootUp) {
    if (!a.boot.awaiting_boot_up()) {
      // A drive that boots by itself has lost its configuration (power loss, watchdog).
      if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) {
        ++sink_.counters().reboots;
        if (a.boot.ready()) {
          latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%s rebooted (boot-up message): lost its configuration",
                sink_.label(*a.cfg));
        }
      }
      supervisor_.set_offline(a.index, false);
      a.drive.forget_status(false);
    }
    a.boot.on_boot_up(now_ns, tx_of(a), sink_);
    return;
  }
  if (a.boot.starting() && s == NmtState::kOperational) axis_operational(a, now_ns);
  if (a.boot.ready()) supervisor_.check_nmt(a.index, before, s, phase_ == Phase::kShutdown, now_ns, sink_);
}

void ServoMaster::on_error_frame(int bus, const CanFrame& f, std::int64_t now_ns) noexcept {
  const std::size_t b = static_cast<std::size_t>(bus);
  const BusErrorInfo e = decode_error_frame(f);
  ++sink_.counters().bus_errors;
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
    ++sink_.counters().error_passive;
    event(ServoEvent::Level::kWarn, "bus %d (%s): error-passive: %s", bus, config_.buses[b].c_str(), text);
    return;
  }
  // Other error frames (no ack, protocol errors...) can come by the thousand: counted, and
  // logged at most once a second.
  if (last_error_frame_log_ns_ == 0 || now_ns - last_error_frame_log_ns_ >= 1000 * kMs) {
    last_error_frame_log_ns_ = now_ns;
    event(ServoEvent::Level::kWarn, "bus %d: error frame: %s (%llu bus errors so far)", bus, text,
          static_cast<unsigned long long>(sink_.counters().bus_errors));
  }
}

void ServoMaster::on_transport_error(int bus, const char* what, std::int64_t now_ns) noexcept {
  ++sink_.counters().bus_errors;
  latch(msg::STOP_BUS_FAULT, true, now_ns, "bus %d (%s): %s", bus,
        config_.buses[static_cast<std::size_t>(bus)].c_str(), what);
}

void ServoMaster::on_command(const msg::JointCommand& c, std::int64_t now_ns) noexcept {
  ServoCounters& counters = sink_.counters();
  ++counters.commands;
  const msg::ControlMode expected = config_.mode == DriveMode::kCst ? msg::MODE_TORQUE : msg::MODE_VELOCITY;
  const auto& values = config_.mode == DriveMode::kCst ? c.torque() : c.velocity();
  bool finite = true;
  for (double v : values) finite = finite && std::isfinite(v);
  if (!finite || c.mode() != expected) {
    ++counters.invalid_commands;
    supervisor_.drop_command();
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
    supervisor_.drop_command();
    if (phase_ != Phase::kBoot && phase_ != Phase::kShutdown) {
      latch(msg::STOP_OPERATOR, true, now_ns, "joint command with the stop flag (from %s)",
            c.header().source().c_str());
    }
    return;
  }
  supervisor_.on_command(now_ns);
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const double limit = config_.mode == DriveMode::kCst ? config_.axes[i].max_torque : config_.axes[i].max_velocity;
    double v = values[i];
    if (std::fabs(v) > limit) {
      ++counters.clamped_targets;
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
      ++sink_.counters().resets_refused;
      event(ServoEvent::Level::kWarn, "%s", stops_.refusal());
      return;
    case StopAction::kReset:
      break;
  }
  // The operator's reset. It released our stop if one was held (a reset while running, or a
  // second one, changes nothing).
  if (stops_.take_own_released() && stopped_) {
    ++sink_.counters().resets;
    event(ServoEvent::Level::kInfo, "reset from %s: re-enable once every drive is ready and fresh commands flow",
          source);
    for (Axis& a : axes_) {
      if (supervisor_.needs_boot(a.index) || supervisor_.offline(a.index) || a.boot.failed()) {
        supervisor_.set_needs_boot(a.index, false);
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
  supervisor_.set_offline(a.index, false);
  a.drive.forget_status(true);
  a.boot.start(now_ns, tx_of(a), sink_);
}

void ServoMaster::boot_failed(Axis& a, const char* why, std::int64_t now_ns) noexcept {
  supervisor_.set_needs_boot(a.index, true);
  char text[sizeof boot_error_];
  std::snprintf(text, sizeof text, "%s: %s", sink_.label(*a.cfg), why);
  event(ServoEvent::Level::kError, "boot: %s", text);
  if (phase_ == Phase::kBoot) {
    if (boot_status_ != BootStatus::kFailed) copy_text(boot_error_, sizeof boot_error_, text);  // the first
    boot_status_ = BootStatus::kFailed;
  } else if (phase_ != Phase::kShutdown) {
    latch(msg::STOP_DRIVE_FAULT, true, now_ns, "%.120s", text);
  }
}

void ServoMaster::axis_operational(Axis& a, std::int64_t now_ns) noexcept {
  a.boot.on_operational(sink_);
  supervisor_.mark_alive(a.index, now_ns);
}

// The boot state machines: SDO timeouts, boot-up and start deadlines.
void ServoMaster::step_boot(std::int64_t now_ns) noexcept {
  for (Axis& a : axes_) {
    switch (a.boot.step(now_ns, a.drive.have_status(), tx_of(a), sink_)) {
      case BootSequencer::Result::kOperational: supervisor_.mark_alive(a.index, now_ns); break;
      case BootSequencer::Result::kFailed: boot_failed(a, a.boot.failure(), now_ns); break;
      case BootSequencer::Result::kNone: break;
    }
    if (a.boot.starting() || a.boot.ready()) sync_enabled_ = !tx_.empty();
  }
}

// ---- the cycle ----------------------------------------------------------------------------

void ServoMaster::step(std::int64_t now_ns, std::int64_t wall_ns) noexcept {
  wall_offset_ns_ = wall_ns - now_ns;
  ++sink_.counters().cycles;
  for (std::size_t b = 0; b < tx_.size(); ++b) frames_last_cycle_[b] = tx_[b].size();

  if (!started_) {
    started_ = true;
    next_master_heartbeat_ns_ = now_ns;
    event(ServoEvent::Level::kInfo, "boot: NMT reset of the 7 drives");
    for (Axis& a : axes_) start_boot(a, now_ns);
  }

  if (sync_sent_) check_tpdo_sets(now_ns);  // TPDOs of the previous SYNC
  step_boot(now_ns);

  if (phase_ == Phase::kBoot) {
    bool all_ready = true;
    for (const Axis& a : axes_) all_ready = all_ready && a.boot.ready();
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

// The TPDOs of the previous SYNC: every ready, online axis must have sent its set.
void ServoMaster::check_tpdo_sets(std::int64_t now_ns) noexcept {
  for (Axis& a : axes_) {
    const bool complete = a.drive.take_tpdo_set(config_.tpdos.size());
    if (!a.boot.ready() || supervisor_.offline(a.index)) continue;
    supervisor_.on_tpdo_set(a.index, complete, a.drive, phase_ == Phase::kEnabled && !stopped_, command_[a.index],
                            phase_ == Phase::kShutdown, now_ns, sink_);
  }
}

void ServoMaster::supervise(std::int64_t now_ns) noexcept {
  for (Axis& a : axes_) {
    if (a.boot.ready()) supervisor_.check_axis(a.index, a.drive, now_ns, sink_);
  }
  for (std::size_t b = 0; b < tx_.size(); ++b) {
    if (bus_off_[b] && !bus_recovery_sent_[b] && now_ns - bus_off_since_ns_[b] >= kBusOffRestartNs) {
      bus_recovery_sent_[b] = true;
      bus_recovery_request_[b] = true;
      event(ServoEvent::Level::kWarn, "bus %zu: asking for a controller restart after bus-off", b);
    }
  }
  supervisor_.check_command((phase_ == Phase::kEnabling || phase_ == Phase::kEnabled) && !stopped_, now_ns, sink_);
}

bool ServoMaster::commands_small() const noexcept {
  for (double v : command_) {
    if (std::fabs(v) > config_.resume_max_velocity) return false;
  }
  return true;
}

void ServoMaster::try_enable(std::int64_t now_ns) noexcept {
  if (phase_ != Phase::kIdle && phase_ != Phase::kStopped) return;
  if (stops_.active() || !supervisor_.stream_fresh(now_ns)) return;  // own stop not reset, others' requests
  for (const Axis& a : axes_) {
    if (!a.boot.ready() || supervisor_.offline(a.index) || !a.drive.have_status()) return;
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
    a.drive.prepare_enable();
    supervisor_.clear_fault_report(a.index);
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
        goal = (config_.stop_mode == StopMode::kZeroVelocity && a.drive.state() == Cia402State::kOperationEnabled)
                   ? Cia402Goal::kEnabled
                   : Cia402Goal::kQuickStop;
        break;
      // Shutdown: quick stop until every axis rests, then disable (never disable a moving axis:
      // without power it coasts into the partner).
      case Phase::kShutdown: goal = shutdown_stage_ == 0 ? Cia402Goal::kQuickStop : Cia402Goal::kDisabled; break;
      default: goal = Cia402Goal::kDisabled; break;
    }
    a.drive.drive(goal, a.boot.ready(), supervisor_.offline(a.index), now_ns, sink_);
    if (a.drive.state() != Cia402State::kOperationEnabled || !axis_online(a.index)) all_enabled = false;

    // Targets: the commands only while every drive follows; otherwise zero.
    const bool follow = phase_ == Phase::kEnabled && !stopped_;
    a.drive.set_command(follow ? command_[a.index] : 0.0, config_.mode);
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
      if (!a.boot.ready() && !a.boot.starting()) continue;
      for (std::size_t n = 0; n < config_.rpdos.size(); ++n) {
        std::int64_t values[kMaxPdoEntries] = {};
        a.drive.rpdo_values(config_.rpdos[n], values);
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
    ++sink_.counters().master_heartbeats;
    for (std::size_t b = 0; b < tx_.size(); ++b) {
      push(static_cast<int>(b), encode_heartbeat(config_.master_node_id, NmtState::kOperational));
    }
  }
}

void ServoMaster::fill_joint_state(std::int64_t wall_ns) noexcept {
  msg::JointState& m = state_msg_;
  m.header().stamp_ns(last_sync_wall_ns_ != 0 ? last_sync_wall_ns_ : wall_ns);
  for (const Axis& a : axes_) {
    a.drive.fill_joint_state(m, a.index, axis_online(a.index), supervisor_.emcy_code(a.index));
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
        if (!axis_online(a.index) || !a.drive.have_status()) continue;
        const double v = std::fabs(a.drive.velocity_si());
        const Cia402State state = a.drive.state();
        const bool ramping = state == Cia402State::kOperationEnabled ||
                             state == Cia402State::kFaultReactionActive ||
                             (state == Cia402State::kQuickStopActive && v > kShutdownRestVelocity);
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
        if (!axis_online(a.index) || !a.drive.have_status()) continue;
        const Cia402State state = a.drive.state();
        if (state != Cia402State::kSwitchOnDisabled && !is_fault(state) && state != Cia402State::kNotReadyToSwitchOn) {
          all_disabled = false;
        }
      }
      if (all_disabled || now_ns > shutdown_deadline_ns_) {
        if (!all_disabled) event(ServoEvent::Level::kWarn, "shutdown: not every drive disabled in time");
        shutdown_stage_ = 2;
        shutdown_deadline_ns_ = now_ns + static_cast<std::int64_t>((config_.sdo_retries + 1) * config_.sdo_timeout_s * 1e9) + 10 * kMs;
        for (Axis& a : axes_) {
          a.boot.sdo().reset();
          if (config_.master_timeout_ms > 0 && axis_online(a.index)) {
            a.boot.sdo().download(od::kConsumerHeartbeat, 1, 0, 4, now_ns, tx_of(a));
          }
        }
      }
      break;
    }
    case 2: {  // stop the drives' consumer of our heartbeat (we are leaving)
      bool busy = false;
      for (Axis& a : axes_) {
        a.boot.sdo().step(now_ns, tx_of(a));
        busy = busy || a.boot.sdo().status() == SdoClient::Status::kBusy;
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
