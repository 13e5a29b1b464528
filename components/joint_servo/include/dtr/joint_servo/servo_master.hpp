#pragma once
// The CANopen CiA 402 master of the seven drives: the servo's functional core.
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
#include "dtr/canopen/sdo_client.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/stop_latch.hpp"
#include "dtr/joint_servo/boot_plan.hpp"
#include "dtr/joint_servo/fixed_queue.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"

namespace dtr::joint_servo {

struct StopEvent {
  msg::StopCommand command = msg::STOP_CMD_STOP;  // STOP, or CLEAR_OWN on re-enable
  msg::StopReason reason = msg::STOP_NONE;
  char detail[128] = "";
};

struct ServoEvent {
  enum class Level : std::uint8_t { kDebug, kInfo, kWarn, kError };
  Level level = Level::kInfo;
  char text[320] = "";
};

struct ServoCounters {
  std::uint64_t cycles = 0;
  std::uint64_t commands = 0;
  std::uint64_t invalid_commands = 0;
  std::uint64_t clamped_targets = 0;
  std::uint64_t tpdo_missed = 0;       // axis-cycles without a complete TPDO set
  std::uint64_t emcy = 0;
  std::uint64_t stops = 0;
  std::uint64_t heartbeats_lost = 0;
  std::uint64_t bus_errors = 0;        // error frames and transport errors
  std::uint64_t error_passive = 0;
  std::uint64_t resets = 0;            // accepted resets (the operator's, after a stop)
  std::uint64_t resets_refused = 0;    // resets from another source than the operator
  std::uint64_t reboots = 0;           // drives configured again at run time
  std::uint64_t tx_overflow = 0;       // frames dropped by a full tx queue
  std::uint64_t implausible_tpdos = 0; // TPDOs dropped for impossible contents (on_tpdo)
  std::uint64_t stale_feedback = 0;    // stops for feedback frozen while moving (check_feedback)
  std::uint64_t master_heartbeats = 0; // heartbeats the master produced (per bus: each counts once)
};

// An actual velocity above this many times the axis's max_velocity is no measurement.
inline constexpr double kImplausibleVelocityFactor = 10.0;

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
  canopen::Cia402State axis_state(std::size_t axis) const noexcept { return axes_[axis].state; }
  bool axis_online(std::size_t axis) const noexcept;
  const ServoCounters& counters() const noexcept { return counters_; }
  const JointServoConfig& config() const noexcept { return config_; }
  // Frames the core queued per cycle on `bus` in the last step (SYNC, RPDOs, heartbeat).
  std::size_t frames_last_cycle(int bus) const noexcept { return frames_last_cycle_[static_cast<std::size_t>(bus)]; }

 private:
  enum class Phase : std::uint8_t { kBoot, kIdle, kEnabling, kEnabled, kStopped, kShutdown };
  enum class AxisBoot : std::uint8_t { kReset, kWaitBootUp, kConfiguring, kStarting, kReady, kFailed };

  struct Axis {
    const AxisConfig* cfg = nullptr;
    std::size_t index = 0;
    std::vector<BootStep> plan;
    canopen::SdoClient sdo{1, 1, 0};
    AxisBoot boot = AxisBoot::kReset;
    std::size_t boot_step = 0;
    bool verifying = false;           // the write of plan[boot_step] is being read back
    std::int64_t boot_deadline_ns = 0;
    bool needs_boot = false;          // reconfigure at the next reset (lost, left operational)
    bool offline = false;             // heartbeat or TPDOs lost
    // heartbeat consumer
    std::int64_t last_heartbeat_ns = 0;
    canopen::NmtState nmt = canopen::NmtState::kBootUp;
    // process data
    std::uint16_t statusword = 0;
    std::int64_t position = 0, velocity = 0, torque = 0;
    std::uint16_t drive_error_code = 0;  // 0x603F if mapped
    bool have_status = false;
    std::array<bool, canopen::kMaxPdos> tpdo_seen{};
    int missed_cycles = 0;
    // stale feedback: the position and velocity of the last complete TPDO set, and for how
    // many cycles in a row they did not change while the axis should move
    std::int64_t last_position = 0, last_velocity = 0;
    bool have_last_feedback = false;
    int stale_cycles = 0;
    // CiA 402
    canopen::Cia402State state = canopen::Cia402State::kUnknown;
    std::uint16_t controlword = 0;
    canopen::Cia402State watched_state = canopen::Cia402State::kUnknown;
    canopen::Cia402Goal watched_goal = canopen::Cia402Goal::kDisabled;
    std::int64_t stuck_since_ns = -1;
    bool resetting_fault = false;     // a fault reset of this drive is in progress
    bool escalated = false;           // quick stop refused: disable voltage
    bool fault_reported = false;
    // EMCY
    std::uint16_t emcy_code = 0;
    std::uint8_t emcy_register = 0;
    char emcy_text[112] = "";
    // targets (raw units)
    std::int64_t target_velocity = 0;
    std::int64_t target_torque = 0;
  };

  // boot
  void start_boot(Axis& a, std::int64_t now_ns) noexcept;
  void boot_step(Axis& a, std::int64_t now_ns) noexcept;
  void issue_boot_step(Axis& a, std::int64_t now_ns) noexcept;
  void boot_failed(Axis& a, const char* why, std::int64_t now_ns) noexcept;
  // frames
  void on_heartbeat(Axis& a, canopen::NmtState s, std::int64_t now_ns) noexcept;
  void on_emcy(Axis& a, const canopen::CanFrame& f) noexcept;
  void on_tpdo(Axis& a, int n, const canopen::CanFrame& f) noexcept;
  void on_error_frame(int bus, const canopen::CanFrame& f, std::int64_t now_ns) noexcept;
  // supervision and stops
  void supervise(std::int64_t now_ns) noexcept;
  // One complete TPDO set of `a` arrived for the last SYNC: is its feedback plausible?
  void check_feedback(Axis& a, std::int64_t now_ns) noexcept;
  void latch(msg::StopReason reason, bool publish, std::int64_t now_ns, const char* fmt, ...) noexcept
      __attribute__((format(printf, 5, 6)));
  void try_enable(std::int64_t now_ns) noexcept;
  bool stream_fresh(std::int64_t now_ns) const noexcept;
  bool commands_small() const noexcept;
  void drive_axes(std::int64_t now_ns) noexcept;
  void emit_cycle_frames(std::int64_t now_ns) noexcept;
  void fill_joint_state(std::int64_t wall_ns) noexcept;
  void shutdown_step(std::int64_t now_ns) noexcept;
  void event(ServoEvent::Level level, const char* fmt, ...) noexcept __attribute__((format(printf, 3, 4)));
  void push(int bus, const canopen::CanFrame& f) noexcept;
  Axis* axis_for(int bus, std::uint8_t node) noexcept;
  const char* axis_label(const Axis& a) noexcept;  // "q2 (bus 0, node 5)" in a scratch buffer

  JointServoConfig config_;
  std::string self_name_;
  std::vector<canopen::FrameQueue> tx_;
  std::array<Axis, kAxisCount> axes_;
  std::array<std::array<std::int8_t, 128>, kMaxBuses> axis_of_{};
  std::array<canopen::PdoMapping, canopen::kMaxPdos> rpdo_maps_{};
  std::array<canopen::PdoMapping, canopen::kMaxPdos> tpdo_maps_{};
  std::array<std::size_t, kMaxBuses> frames_last_cycle_{};
  std::int64_t cycle_ns_;
  std::int64_t command_timeout_ns_;
  std::int64_t transition_timeout_ns_;
  std::int64_t heartbeat_timeout_ns_;

  Phase phase_ = Phase::kBoot;
  BootStatus boot_status_ = BootStatus::kBooting;
  char boot_error_[384] = "";
  bool started_ = false;
  bool sync_enabled_ = false;
  bool sync_sent_ = false;
  std::int64_t last_sync_wall_ns_ = 0;
  std::int64_t wall_offset_ns_ = 0;
  std::int64_t next_master_heartbeat_ns_ = 0;

  // commands
  bool have_command_ = false;
  std::int64_t last_command_ns_ = 0;
  std::int64_t stream_start_ns_ = 0;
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
  ServoCounters counters_;
  char label_[48] = "";
};

}  // namespace dtr::joint_servo
