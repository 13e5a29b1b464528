#pragma once
// The boot of one drive, step by step: NMT reset, wait for the boot-up message, the SDO
// configuration of boot_plan.hpp (every write read back and compared), NMT start, and wait
// for the node in operational (its heartbeat, or its first TPDOs). Deadlines: the boot-up
// message within bootup_timeout_s of the reset; operational within three heartbeat periods
// (+100 ms) of the start; every SDO transaction has the client's timeout and retries.
//
// It never reads a clock: the master passes the time, forwards the node's SDO responses and
// heartbeats, and calls step() every cycle. A failure (its text in failure()) is the
// master's to act on (a boot error at start, a stop at run time). The drive's SDO client
// lives here; the master uses it once more at shutdown (ServoMaster::shutdown_step).
// No allocation after construction.
#include <cstdint>
#include <vector>

#include "dtr/canopen/frame_queue.hpp"
#include "dtr/canopen/sdo_client.hpp"
#include "dtr/joint_servo/boot_plan.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_sink.hpp"

namespace dtr::joint_servo {

class BootSequencer {
 public:
  enum class State : std::uint8_t { kReset, kWaitBootUp, kConfiguring, kStarting, kReady, kFailed };
  enum class Result : std::uint8_t { kNone, kOperational, kFailed };

  BootSequencer() = default;
  BootSequencer(const JointServoConfig& config, const AxisConfig& axis);

  // NMT reset of the node; then wait for its boot-up message.
  void start(std::int64_t now_ns, canopen::FrameQueue& out, ServoSink& sink) noexcept;
  // The node's boot-up message: configure it from the first step of the plan (logged when
  // it was awaited; a node that boots by itself is the caller's to report).
  void on_boot_up(std::int64_t now_ns, canopen::FrameQueue& out, ServoSink& sink) noexcept;
  // The node's heartbeat reports operational (or its TPDOs flow) after the NMT start.
  void on_operational(ServoSink& sink) noexcept;
  // A frame of the node's SDO server channel (0x580 + node).
  Result on_sdo_response(const canopen::CanFrame& f, std::int64_t now_ns, canopen::FrameQueue& out,
                         ServoSink& sink) noexcept;
  // Every cycle: SDO timeouts, boot-up and start deadlines; `have_status`: the node's TPDOs
  // came (a node that sends them is operational).
  Result step(std::int64_t now_ns, bool have_status, canopen::FrameQueue& out, ServoSink& sink) noexcept;

  State state() const noexcept { return state_; }
  bool awaiting_boot_up() const noexcept { return state_ == State::kReset || state_ == State::kWaitBootUp; }
  bool starting() const noexcept { return state_ == State::kStarting; }
  bool ready() const noexcept { return state_ == State::kReady; }
  bool failed() const noexcept { return state_ == State::kFailed; }
  // Why the boot failed (set when a call returned kFailed).
  const char* failure() const noexcept { return failure_; }
  // The index of the plan step in progress (== plan().size() once configured).
  std::size_t plan_step() const noexcept { return step_; }
  const std::vector<BootStep>& plan() const noexcept { return plan_; }
  canopen::SdoClient& sdo() noexcept { return sdo_; }

 private:
  void issue(std::int64_t now_ns, canopen::FrameQueue& out, ServoSink& sink) noexcept;
  Result advance(std::int64_t now_ns, canopen::FrameQueue& out, ServoSink& sink) noexcept;
  Result fail() noexcept;

  const JointServoConfig* config_ = nullptr;
  const AxisConfig* axis_ = nullptr;
  std::vector<BootStep> plan_;
  canopen::SdoClient sdo_{1, 1, 0};
  State state_ = State::kReset;
  std::size_t step_ = 0;
  bool verifying_ = false;  // the write of plan_[step_] is being read back
  std::int64_t deadline_ns_ = 0;
  char failure_[320] = "";
};

}  // namespace dtr::joint_servo
