#include "dtr/sim_ft/sim_ft_config.hpp"

#include <fstream>
#include <sstream>

#include "dtr/rdt/units.hpp"
#include "dtr/common/config_helpers.hpp"

namespace dtr::sim_ft {
namespace {

std::uint16_t get_port(const ConfigNode& n, const std::string& key) {
  const unsigned p = n.get<unsigned>(key);
  if (p > 65535) {
    throw ConfigError(n.where(key) + " = " + std::to_string(p) +
                      " is out of range; allowed: [0, 65535] (0 = any free port)");
  }
  return static_cast<std::uint16_t>(p);
}

std::uint32_t get_u32(const ConfigNode& n, const std::string& key) {
  const unsigned long long v = n.get<unsigned long long>(key);
  if (v > 0xFFFFFFFFull) {
    throw ConfigError(n.where(key) + " = " + std::to_string(v) +
                      " is out of range; allowed: [0, 4294967295]");
  }
  return static_cast<std::uint32_t>(v);
}

}  // namespace

const char* fault_kind_name(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kDropout: return "dropout";
    case FaultKind::kStatus: return "status";
    case FaultKind::kMalformed: return "malformed";
    case FaultKind::kSaturation: return "saturation";
    case FaultKind::kOffline: return "offline";
  }
  return "?";
}

SimFtConfig parse_sim_ft_config(const std::string& yaml, const std::string& source) {
  const ConfigNode root = ConfigNode::from_string(yaml, source);
  SimFtConfig c;
  c.source = source;
  c.bind_address = root.get<std::string>("bind_address");
  c.udp_port = get_port(root, "udp_port");
  c.tcp_port = get_port(root, "tcp_port");
  c.rate_hz = root.get<double>("rate_hz");
  const ConfigNode cal = root.child("calibration");
  c.counts_per_force = get_u32(cal, "counts_per_force");
  c.counts_per_torque = get_u32(cal, "counts_per_torque");
  c.force_unit = cal.get<std::string>("force_unit");
  c.torque_unit = cal.get<std::string>("torque_unit");
  const ConfigNode range = root.child("range");
  c.force_range_n = get_array<3>(range, "force_n");
  c.torque_range_nm = get_array<3>(range, "torque_nm");
  const ConfigNode w = root.child("wrench");
  const auto f = get_array<3>(w, "force_n");
  const auto t = get_array<3>(w, "torque_nm");
  c.wrench = {f[0], f[1], f[2], t[0], t[1], t[2]};
  c.noise_counts = root.get<double>("noise_counts");
  c.seed = get_u32(root, "seed");
  for (const ConfigNode& n : root.children("faults")) {
    ScheduledFault s;
    const std::string kind = n.get<std::string>("kind");
    s.at_s = n.get<double>("at_s");
    if (kind == "dropout") {
      s.kind = FaultKind::kDropout;
      s.records = get_u32(n, "records");
    } else if (kind == "status") {
      s.kind = FaultKind::kStatus;
      s.word = get_u32(n, "word");
      s.duration_s = n.get<double>("duration_s");
    } else if (kind == "malformed") {
      s.kind = FaultKind::kMalformed;
      s.datagrams = get_u32(n, "datagrams");
    } else if (kind == "saturation") {
      s.kind = FaultKind::kSaturation;
      s.axis = n.get<int>("axis");
      s.duration_s = n.get<double>("duration_s");
    } else if (kind == "offline") {
      s.kind = FaultKind::kOffline;
      s.duration_s = n.get<double>("duration_s");
    } else {
      throw ConfigError(n.where("kind") + " = '" + kind +
                        "' is invalid; allowed: dropout, status, malformed, saturation, offline");
    }
    c.faults.push_back(s);
  }
  root.finish();
  validate(c);
  return c;
}

SimFtConfig load_sim_ft_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_sim_ft_config(text.str(), path);
}

void validate(const SimFtConfig& c) {
  const ConfigValidator v(c.source);
  v.require(!c.bind_address.empty(), "bind_address", "''", "an IPv4 address (127.0.0.1)");
  v.in_range("rate_hz", c.rate_hz, 1.0, 10000.0);
  v.require(c.counts_per_force > 0, "calibration.counts_per_force", "0", "[1, 4294967295]");
  v.require(c.counts_per_torque > 0, "calibration.counts_per_torque", "0", "[1, 4294967295]");
  v.require(rdt::force_unit_code(c.force_unit) != 0, "calibration.force_unit",
            "'" + c.force_unit + "'", rdt::force_unit_names());
  v.require(rdt::torque_unit_code(c.torque_unit) != 0, "calibration.torque_unit",
            "'" + c.torque_unit + "'", rdt::torque_unit_names());
  for (std::size_t i = 0; i < 3; ++i) {
    v.positive("range.force_n[" + std::to_string(i) + "]", c.force_range_n[i]);
    v.positive("range.torque_nm[" + std::to_string(i) + "]", c.torque_range_nm[i]);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    v.finite(std::string(i < 3 ? "wrench.force_n[" : "wrench.torque_nm[") +
                 std::to_string(i % 3) + "]",
             c.wrench[i]);
  }
  v.in_range("noise_counts", c.noise_counts, 0.0, 1e9);
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const std::string k = "faults[" + std::to_string(i) + "]";
    const ScheduledFault& f = c.faults[i];
    v.in_range(k + ".at_s", f.at_s, 0.0, 1e6);
    if (f.kind == FaultKind::kStatus || f.kind == FaultKind::kSaturation ||
        f.kind == FaultKind::kOffline) {
      v.in_interval(k + ".duration_s", f.duration_s, 0.0, true, 1e6, false);
    }
    if (f.kind == FaultKind::kSaturation) v.in_range(k + ".axis", f.axis, 0, 5);
    if (f.kind == FaultKind::kStatus) {
      v.require(f.word != 0, k + ".word", "0", "a non-zero status word");
    }
  }
}

}  // namespace dtr::sim_ft
