#pragma once
// A ServoSink for the unit tests of the servo's parts (BootSequencer, Cia402Axis,
// Supervisor): records every stop and log event in order.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "dtr/joint_servo/servo_sink.hpp"

namespace dtr::joint_servo::testing {

class RecordingSink final : public ServoSink {
 public:
  struct Stop {
    msg::StopReason reason;
    std::int64_t now_ns;
    std::string text;
  };
  struct Log {
    ServoEvent::Level level;
    std::string text;
  };
  void stop(msg::StopReason reason, std::int64_t now_ns, const char* text) noexcept override {
    stops.push_back({reason, now_ns, text});
  }
  void log(ServoEvent::Level level, const char* text) noexcept override { logs.push_back({level, text}); }

  bool logged(const char* part) const {
    for (const Log& l : logs) {
      if (l.text.find(part) != std::string::npos) return true;
    }
    return false;
  }

  std::vector<Stop> stops;
  std::vector<Log> logs;
};

}  // namespace dtr::joint_servo::testing
