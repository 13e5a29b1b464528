#include "dtr/replay/replay_config.hpp"

#include "dtr/common/config.hpp"

namespace dtr::replay {

ReplayConfig ReplayConfig::from_node(const ConfigNode& root) {
  ReplayConfig c;
  c.wait_for_readers_s = root.get<double>("wait_for_readers_s");
  c.linger_s = root.get<double>("linger_s");
  c.loop_gap_s = root.get<double>("loop_gap_s");
  const ConfigNode r = root.child("regression");
  c.regression.cores = r.get_list<std::string>("cores");
  c.regression.ignore_fields = r.get_list<std::string>("ignore_fields");
  c.regression.coach_config = r.get<std::string>("coach_config");
  c.regression.coach_mode = r.get<std::string>("coach_mode");
  c.regression.student = r.get<std::string>("student");
  c.regression.admittance_config = r.get<std::string>("admittance_config");
  c.regression.admittance_lesson = r.get<std::string>("admittance_lesson");
  root.finish();
  c.validate(root.source());
  return c;
}

ReplayConfig ReplayConfig::load_file(const std::string& path) {
  return from_node(ConfigNode::load_file(path));
}

void ReplayConfig::validate(const std::string& source) const {
  ConfigValidator v(source);
  v.in_range("wait_for_readers_s", wait_for_readers_s, 0, 60);
  v.in_range("linger_s", linger_s, 0, 60);
  v.in_range("loop_gap_s", loop_gap_s, 0, 3600);
  for (const auto& c : regression.cores) {
    v.require(c == "coach" || c == "admittance", "regression.cores", c, "coach, admittance");
  }
  v.require(regression.coach_mode.empty() || regression.coach_mode == "pt" || regression.coach_mode == "constant",
            "regression.coach_mode", regression.coach_mode, "\"\", pt, constant");
  v.require(!regression.student.empty() && regression.student.size() <= 63, "regression.student",
            regression.student, "1 to 63 characters");
}

}  // namespace dtr::replay
