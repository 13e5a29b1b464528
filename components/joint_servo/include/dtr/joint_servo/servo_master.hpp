#pragma once
// The CANopen CiA 402 master of the seven drives: the servo's functional core.
//
// It composes one BootSequencer (boot of one drive) and one Cia402Axis (state machine and
// motor of one drive) per axis with the Supervisor (the watchdogs), and holds what concerns
// the seven together: the phase (boot, idle, enabling, enabled, stopped, shutdown), the stop
// latch and its reset rules, the command stream, the buses and the cycle's frames.
//
// Deterministic and step-driven: it never reads a clock, a socket or DDS. The shell feeds it
// the frames of each bus (on_frame), the joint commands and stop requests it takes from DDS,
// and calls step() once per cycle; after every call it drains tx(bus) into the transports
// and publishes joint_state(), the stop events and the log events. No allocation and no
// exception after construction.
//
// Boot: NMT reset of each node, wait for its boot-up, SDO configuration (boot_plan.hpp:
// identity checks, mode, the drive's own reactions, PDO mapping, heartbeat; every write read
// back and compared), NMT start. Run: every step first checks
// the TPDOs of the last SYNC, heartbeats, faults and the command deadline, then sends one
// RPDO set (controlword + target, applied by the drives on the next SYNC) and the SYNC of
// each bus. The CiA 402 state machine of each drive is driven one transition at a time.
//
// Stops (latched): command deadline missed, a stop request (dtr/safety/stop or the command's
// stop flag), a drive in fault, a lost heartbeat or missing TPDOs, bus-off or a transport
// error, an invalid command. All drives then get quick stop (or a zero target,
// stop_mode zero_velocity) in the same cycle (a stop request acts when it arrives, whatever
// its stamp), the reason is published, and the servo does not re-enable until (1) the
// operator's reset (STOP_CMD_RESET from identity::kOperator) arrived after the stop, (2) no
// other component's stop request is active, (3) every drive is operational again (lost or
// rebooted drives are reconfigured), and (4) a fresh command stream has run for
// resume_fresh_s with |targets| <= resume_max_velocity. (1) and (2) are the StopLatch
// (dtr/common/stop_latch.hpp, docs/safety.md); a stop request after the reset needs a new
// one, a further own cause while stopped (a drive still in fault, the stop flag) is logged. On re-enable the servo publishes STOP_CMD_CLEAR_OWN.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <dtr/msg/dtr.h>

#include "dtr/canopen/cia402.hpp"
#include "dtr/canopen/frame_queue.hpp"
#include "dtr/canopen/nmt.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/stop_latch.hpp"
#include "dtr/joint_servo/boot_sequencer.hpp"
#include "dtr/joint_servo/cia402_axis.hpp"
#include "dtr/joint_servo/fixed_queue.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_sink.hpp"
#include "dtr/joint_servo/supervisor.hpp"

namespace dtr::joint_servo {

enum class BootStatus : std::uint8_t { kBooting, kReady, kFailed };

class ServoMaster {
 public:
  // `self_name`: our own source name on dtr/safety/stop (our own samples are ignored).
  explicit ServoMaster(const JointServoConfig& config, std::string self_name = identity::kJointServo);

  // ---- inputs ----
  void on_frame(int bus, const canopen::CanFrame& frame, std::int64_t now_ns) noexcept;
  void on_command(const msg::JointCommand& command, std::int64_t now_ns) noexcept;
  void on_stop_request(const msg::StopRequest& request, std::int64_t now_ns) noexcept;
  // A transport failed (send/receive error): bus fault.
  void on_transport_error(int bus, const char* what, std::int64_t now_ns) noexcept;
  // One cycle. `wall_ns` (CLOCK_REALTIME) only stamps outputs and the stop latch.
  void step(std::int64_t now_ns, std::int64_t wall_ns) noexcept;
  // Leave the drives safe: quick stop, disable, stop the drives' consumer of our heartbeat,
  // NMT pre-operational. Keep calling step() until shutdown_complete().
  void request_shutdown() noexcept;
  bool shutdown_complete() const noexcept { return shutdown_done_; }

  // ---- outputs ----
  canopen::FrameQueue& tx(int bus) noexcept { return tx_[static_cast<std::size_t>(bus)]; }
  bool pop_stop_event(StopEvent& out) noexcept { return stop_events_.pop(out); }
  bool pop_event(ServoEvent& out) noexcept { return events_.pop(out); }
  // The state of the seven axes after the last step (publish it every cycle once
  // boot_status() is kReady).
  const msg::JointState& joint_state() const noexcept { return state_msg_; }
  // True once after a bus-off: the shell should call its transport's recover().
  bool take_bus_recovery_request(int bus) noexcept;

  // ---- status ----
  BootStatus boot_status() const noexcept { return boot_status_; }
  const char* boot_error() const noexcept { return boot_error_; }
  bool stopped() const noexcept { return stopped_; }
  msg::StopReason stop_reason() const noexcept { return stopped_ ? stops_.own_reason() : msg::STOP_NONE; }
  const char* stop_detail() const noexcept { return stopped_ ? stops_.own_detail() : ""; }
  // The stop protocol state (own latched stop, other sources' requests).
  const StopLatch& stop_latch() const noexcept { return stops_; }
  // All drives in operation enabled and following the commands.
  bool following() const noexcept { return phase_ == Phase::kEnabled && !stopped_; }
  bool sync_active() const noexcept { return sync_enabled_; }
  canopen::Cia402State axis_state(std::size_t axis) const noexcept { return axes_[axis].drive.state(); }
  bool axis_online(std::size_t axis) const noexcept;
  const ServoCounters& counters() const noexcept { return sink_.counters(); }
  const JointServoConfig& config() const noexcept { return config_; }
  // Frames the core queued per cycle on `bus` in the last step (SYNC, RPDOs, heartbeat).
  std::size_t frames_last_cycle(int bus) const noexcept { return frames_last_cycle_[static_cast<std::size_t>(bus)]; }

 private:
  enum class Phase : std::uint8_t { kBoot, kIdle, kEnabling, kEnabled, kStopped, kShutdown };

  struct Axis {
    const AxisConfig* cfg = nullptr;
    std::size_t index = 0;
    BootSequencer boot;
    Cia402Axis drive;
  };
  // What the parts report (ServoSink): stops go to latch(), log events to the queue.
  class Sink final : public ServoSink {
   public:
    explicit Sink(ServoMaster& master) noexcept : master_(master) {}
    void stop(msg::StopReason reason, std::int64_t now_ns, const char* text) noexcept override;
    void log(ServoEvent::Level level, const char* text) noexcept override;

   private:
    ServoMaster& master_;
  };

  // boot
  void start_boot(Axis& a, std::int64_t now_ns) noexcept;
  void boot_failed(Axis& a, const char* why, std::int64_t now_ns) noexcept;
  void axis_operational(Axis& a, std::int64_t now_ns) noexcept;
  // frames
  void on_heartbeat(Axis& a, canopen::NmtState s, std::int64_t now_ns) noexcept;
  void on_error_frame(int bus, const canopen::CanFrame& f, std::int64_t now_ns) noexcept;
  // supervision and stops
  void check_tpdo_sets(std::int64_t now_ns) noexcept;
  void step_boot(std::int64_t now_ns) noexcept;
  void supervise(std::int64_t now_ns) noexcept;
  void latch(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* fmt, ...) noexcept
      __attribute__((format(printf, 5, 6)));
  void latch_text(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* text) noexcept;
  void try_enable(std::int64_t now_ns) noexcept;
  bool commands_small() const noexcept;
  void drive_axes(std::int64_t now_ns) noexcept;
  void emit_cycle_frames(std::int64_t now_ns) noexcept;
  void fill_joint_state(std::int64_t wall_ns) noexcept;
  void shutdown_step(std::int64_t now_ns) noexcept;
  void event(ServoEvent::Level level, const char* fmt, ...) noexcept __attribute__((format(printf, 3, 4)));
  void push(int bus, const canopen::CanFrame& f) noexcept;
  Axis* axis_for(int bus, std::uint8_t node) noexcept;
  canopen::FrameQueue& tx_of(const Axis& a) noexcept { return tx_[static_cast<std::size_t>(a.cfg->bus)]; }

  JointServoConfig config_;
  std::string self_name_;
  std::vector<canopen::FrameQueue> tx_;
  std::array<Axis, kAxisCount> axes_;
  std::array<std::array<std::int8_t, 128>, kMaxBuses> axis_of_{};
  std::array<canopen::PdoMapping, canopen::kMaxPdos> rpdo_maps_{};
  std::array<canopen::PdoMapping, canopen::kMaxPdos> tpdo_maps_{};
  std::array<std::size_t, kMaxBuses> frames_last_cycle_{};
  std::int64_t cycle_ns_;
  std::int64_t transition_timeout_ns_;
  Sink sink_{*this};
  Supervisor supervisor_;

  Phase phase_ = Phase::kBoot;
  BootStatus boot_status_ = BootStatus::kBooting;
  char boot_error_[384] = "";
  bool started_ = false;
  bool sync_enabled_ = false;
  bool sync_sent_ = false;
  std::int64_t last_sync_wall_ns_ = 0;
  std::int64_t wall_offset_ns_ = 0;
  std::int64_t next_master_heartbeat_ns_ = 0;

  // commands (the stream's deadline and freshness: supervisor_)
  std::array<double, kAxisCount> command_{};   // velocity (CSV) or torque (CST), SI

  // stops: stopped_ from a stop until the drives are enabled again; stops_ holds the own
  // stop until the operator's reset and the other sources' requests until they clear them
  bool stopped_ = false;
  StopLatch stops_;

  // buses
  std::array<bool, kMaxBuses> bus_off_{};
  std::array<std::int64_t, kMaxBuses> bus_off_since_ns_{};
  std::array<bool, kMaxBuses> bus_recovery_request_{};
  std::array<bool, kMaxBuses> bus_recovery_sent_{};
  std::int64_t last_error_frame_log_ns_ = 0;
  char while_stopped_text_[128] = {};  // the last "while stopped" cause logged, and when
  std::int64_t while_stopped_log_ns_ = 0;

  // shutdown
  int shutdown_stage_ = 0;
  std::int64_t shutdown_deadline_ns_ = 0;
  bool shutdown_done_ = false;

  msg::JointState state_msg_;
  FixedQueue<StopEvent, 8> stop_events_;
  FixedQueue<ServoEvent, 64> events_;
};

}  // namespace dtr::joint_servo
