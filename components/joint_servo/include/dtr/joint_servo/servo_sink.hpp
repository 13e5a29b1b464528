#pragma once
// What the parts of the servo core (BootSequencer, Cia402Axis, Supervisor) report to the
// composing ServoMaster while they work: log events, stops (latched by the master's
// StopLatch, in the order they happen) and counters. The parts never own the stop state:
// a stop raised in the middle of a loop over the axes acts on the axes at once (the master's
// latch resets every axis's transition watch), as when the master was one class.
//
// ServoMaster implements it; the unit tests of the parts record what they get. Formatting
// is done into fixed buffers: no allocation, no exception.
#include <cstdarg>
#include <cstdint>
#include <cstdio>

#include <dtr/msg/dtr.h>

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
  std::uint64_t implausible_tpdos = 0; // TPDOs dropped for impossible contents (Cia402Axis::on_tpdo)
  std::uint64_t stale_feedback = 0;    // stops for feedback frozen while moving (Supervisor)
  std::uint64_t master_heartbeats = 0; // heartbeats the master produced (per bus: each counts once)
};

class ServoSink {
 public:
  // The text of a stop (StopEvent::detail) and of an event (ServoEvent::text) is cut there.
  static constexpr std::size_t kStopText = sizeof(StopEvent{}.detail);
  static constexpr std::size_t kEventText = sizeof(ServoEvent{}.text);

  virtual ~ServoSink() = default;
  // A stop cause (published on dtr/safety/stop unless the servo is already stopped).
  virtual void stop(msg::StopReason reason, std::int64_t now_ns, const char* text) noexcept = 0;
  virtual void log(ServoEvent::Level level, const char* text) noexcept = 0;

  void stopf(msg::StopReason reason, std::int64_t now_ns, const char* fmt, ...) noexcept
      __attribute__((format(printf, 4, 5))) {
    char text[kStopText];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    stop(reason, now_ns, text);
  }
  void logf(ServoEvent::Level level, const char* fmt, ...) noexcept __attribute__((format(printf, 3, 4))) {
    char text[kEventText];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    log(level, text);
  }
  ServoCounters& counters() noexcept { return counters_; }
  const ServoCounters& counters() const noexcept { return counters_; }
  // "q2 (bus 0, node 5)", in a scratch buffer that the next call overwrites.
  const char* label(const AxisConfig& axis) noexcept {
    std::snprintf(label_, sizeof label_, "%s (bus %d, node %u)", axis.name.c_str(), axis.bus, axis.node_id);
    return label_;
  }

 private:
  ServoCounters counters_;
  char label_[48] = "";
};

}  // namespace dtr::joint_servo
