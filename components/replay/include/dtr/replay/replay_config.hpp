#pragma once
// dtr-replay settings (config/replay.yaml), strict, validated.
#include <string>
#include <vector>

namespace dtr {
class ConfigNode;
}

namespace dtr::replay {

struct ReplayConfig {
  double wait_for_readers_s = 1.0;  // publish: time for readers to match before the first sample
  double linger_s = 1.0;            // after the last sample: time for reliable readers to acknowledge
  double loop_gap_s = 0.1;          // --loop: pause between two passes (recording time)
  struct Regression {
    std::vector<std::string> cores;          // "coach", "admittance"
    std::vector<std::string> ignore_fields;  // not compared ("header.seq", ...)
    std::string coach_config;                // "" = attachment coach.yaml, else config/coach.yaml
    std::string coach_mode;                  // "" = the coach configuration's; "pt" / "constant"
    std::string student;                     // name of the fresh student the coach core scores
    std::string admittance_config;           // "" = config/admittance.yaml
    std::string admittance_lesson;           // "" = the recording's lesson.yaml attachment, else the configuration's lesson
  } regression;

  static ReplayConfig load_file(const std::string& path);
  static ReplayConfig from_node(const ConfigNode& root);
  void validate(const std::string& source) const;
};

}  // namespace dtr::replay
