#pragma once
// The servo's watchdogs over the seven drives and the command stream: each stop cause that
// is not a command of the master's own is found here and raised on the sink.
//
//  - heartbeat consumer: a ready drive without a heartbeat for heartbeat_timeout_ms is lost
//    (STOP_PEER_LOST); one that leaves operational is a drive fault;
//  - TPDOs: a ready drive without a complete TPDO set for more than tpdo_timeout_cycles
//    SYNC cycles is lost (STOP_PEER_LOST);
//  - frozen feedback: position and velocity actual unchanged for stale_feedback_cycles
//    complete TPDO sets while the axis follows and moves (STOP_SENSOR_FAULT);
//  - drive fault: a drive in fault (not being reset) stops once, with its last EMCY;
//  - EMCY: the last emergency message of each drive (code, register, text);
//  - stale commands: no valid joint command for command_timeout_s while enabling or
//    following (STOP_STALE_INPUT), and whether the stream is fresh enough to re-enable.
//
// A lost drive is marked offline and to be reconfigured at the next reset (needs_boot); the
// master acts on both. No allocation, no exception.
#include <array>
#include <cstdint>

#include "dtr/canopen/can_frame.hpp"
#include "dtr/canopen/nmt.hpp"
#include "dtr/joint_servo/cia402_axis.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_sink.hpp"

namespace dtr::joint_servo {

class Supervisor {
 public:
  explicit Supervisor(const JointServoConfig& config) noexcept;

  // ---- heartbeat consumer ----
  // A heartbeat (or boot-up) of axis `i`; returns the NMT state it reported before.
  canopen::NmtState on_heartbeat(std::size_t i, canopen::NmtState s, std::int64_t now_ns) noexcept;
  // A ready axis's heartbeat went from `before` to `s`: leaving operational is a stop
  // (not while `shutting_down`: we asked for it) and a reconfiguration at the next reset.
  void check_nmt(std::size_t i, canopen::NmtState before, canopen::NmtState s, bool shutting_down,
                 std::int64_t now_ns, ServoSink& sink) noexcept;
  // Axis `i` became operational now: its heartbeat and TPDO watches start over.
  void mark_alive(std::size_t i, std::int64_t now_ns) noexcept;

  // ---- EMCY ----
  void on_emcy(std::size_t i, const canopen::CanFrame& f, ServoSink& sink) noexcept;

  // ---- every cycle ----
  // After a SYNC, for a ready and online axis: whether its TPDO set was `complete`, and its
  // feedback. `following`: the servo follows the commands (enabled, not stopped);
  // `command`: the axis's command (SI).
  void on_tpdo_set(std::size_t i, bool complete, const Cia402Axis& drive, bool following, double command,
                   bool shutting_down, std::int64_t now_ns, ServoSink& sink) noexcept;
  // A ready axis: its heartbeat, and whether the drive is in fault.
  void check_axis(std::size_t i, const Cia402Axis& drive, std::int64_t now_ns, ServoSink& sink) noexcept;

  // ---- the command stream ----
  // A valid joint command (not stopping) arrived.
  void on_command(std::int64_t now_ns) noexcept;
  // An invalid command or one with the stop flag: the stream is broken.
  void drop_command() noexcept { have_command_ = false; }
  // `active`: the drives are enabling or following; the deadline missed is a stop.
  void check_command(bool active, std::int64_t now_ns, ServoSink& sink) noexcept;
  // Commands within the deadline for resume_fresh_s: a re-enable may follow.
  bool stream_fresh(std::int64_t now_ns) const noexcept;

  // ---- status ----
  bool offline(std::size_t i) const noexcept { return axes_[i].offline; }
  void set_offline(std::size_t i, bool offline) noexcept { axes_[i].offline = offline; }
  bool needs_boot(std::size_t i) const noexcept { return axes_[i].needs_boot; }
  void set_needs_boot(std::size_t i, bool needs) noexcept { axes_[i].needs_boot = needs; }
  // The next fault of axis `i` is reported again (at an enable).
  void clear_fault_report(std::size_t i) noexcept { axes_[i].fault_reported = false; }
  std::uint16_t emcy_code(std::size_t i) const noexcept { return axes_[i].emcy_code; }
  const char* emcy_text(std::size_t i) const noexcept { return axes_[i].emcy_text; }
  int missed_cycles(std::size_t i) const noexcept { return axes_[i].missed_cycles; }

 private:
  struct AxisWatch {
    bool offline = false;             // heartbeat or TPDOs lost
    bool needs_boot = false;          // reconfigure at the next reset (lost, left operational)
    std::int64_t last_heartbeat_ns = 0;
    canopen::NmtState nmt = canopen::NmtState::kBootUp;
    int missed_cycles = 0;
    // the position and velocity of the last complete TPDO set, and for how many cycles in
    // a row they did not change while the axis should move
    std::int64_t last_position = 0, last_velocity = 0;
    bool have_last_feedback = false;
    int stale_cycles = 0;
    bool fault_reported = false;
    std::uint16_t emcy_code = 0;
    std::uint8_t emcy_register = 0;
    char emcy_text[112] = "";
  };
  void check_feedback(std::size_t i, const Cia402Axis& drive, bool following, double command,
                      std::int64_t now_ns, ServoSink& sink) noexcept;

  const JointServoConfig* config_;
  std::int64_t command_timeout_ns_;
  std::int64_t heartbeat_timeout_ns_;
  std::int64_t resume_fresh_ns_;
  std::array<AxisWatch, kAxisCount> axes_{};
  bool have_command_ = false;
  std::int64_t last_command_ns_ = 0;
  std::int64_t stream_start_ns_ = 0;
};

}  // namespace dtr::joint_servo
