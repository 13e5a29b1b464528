#include "dtr/ft_sensor/ft_sensor_config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "dtr/rdt/protocol.hpp"
#include "dtr/rdt/units.hpp"
#include "dtr/common/config_helpers.hpp"

namespace dtr::ft {
namespace {

std::uint16_t get_port(const ConfigNode& n, const std::string& key) {
  const unsigned p = n.get<unsigned>(key);
  if (p < 1 || p > 65535) {
    throw ConfigError(n.where(key) + " = " + std::to_string(p) +
                      " is out of range; allowed: [1, 65535]");
  }
  return static_cast<std::uint16_t>(p);
}

// A relative path: next to the configuration file if it is there, else the project's
// configuration folder (default_config_path: $DTR_CONFIG_DIR, the source tree, /etc/dtr).
std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || path[0] == '/') return path;
  if (!base_dir.empty()) {
    const std::string beside = base_dir + "/" + path;
    if (std::ifstream(beside).good()) return beside;
  }
  return default_config_path(path);
}

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

const char* payload_source_name(PayloadSource p) noexcept {
  return p == PayloadSource::kUrdf ? "urdf" : "config";
}

const char* missing_joint_state_name(MissingJointState m) noexcept {
  return m == MissingJointState::kFault ? "fault" : "nominal";
}

FtSensorConfig parse_ft_sensor_config(const std::string& yaml, const std::string& source,
                                      const std::string& base_dir) {
  const ConfigNode root = ConfigNode::from_string(yaml, source);
  FtSensorConfig c;
  c.source = source;

  const ConfigNode s = root.child("sensor");
  c.host = s.get<std::string>("host");
  c.udp_port = get_port(s, "udp_port");
  c.rate_hz = s.get<double>("rate_hz");
  c.max_records_per_datagram = s.get<unsigned>("max_records_per_datagram");
  c.connect_timeout_s = s.get<double>("connect_timeout_s");
  c.stream_timeout_s = s.get<double>("stream_timeout_s");
  c.restart_interval_s = s.get<double>("restart_interval_s");

  const ConfigNode cal = root.child("calibration");
  c.counts_per_force = cal.get<double>("counts_per_force");
  c.counts_per_torque = cal.get<double>("counts_per_torque");
  c.force_unit = cal.get<std::string>("force_unit");
  c.torque_unit = cal.get<std::string>("torque_unit");
  c.calibration_tcp_port = get_port(cal, "tcp_port");
  c.calibration_timeout_s = cal.get<double>("timeout_s");

  const ConfigNode f = root.child("faults");
  c.force_range_n = get_array<3>(f, "force_range_n");
  c.torque_range_nm = get_array<3>(f, "torque_range_nm");
  c.malformed_limit = f.get<unsigned>("malformed_limit");
  c.recovery_records = f.get<unsigned>("recovery_records");
  c.stop_repeat_s = f.get<double>("stop_repeat_s");

  const ConfigNode b = root.child("bias");
  c.bias_at_startup = b.get<bool>("at_startup");
  c.bias_samples = b.get<unsigned>("samples");

  const ConfigNode fl = root.child("filter");
  c.cutoff_hz = fl.get<double>("cutoff_hz");

  const ConfigNode fr = root.child("frames");
  c.urdf = resolve(fr.get<std::string>("urdf"), base_dir);
  c.sensor_frame = fr.get<std::string>("sensor_frame");
  c.output_frame = fr.get<std::string>("output_frame");

  const ConfigNode g = root.child("gravity");
  c.gravity_enabled = g.get<bool>("enabled");
  const std::string payload = g.get<std::string>("payload");
  if (payload == "urdf") {
    c.payload = PayloadSource::kUrdf;
  } else if (payload == "config") {
    c.payload = PayloadSource::kConfig;
  } else {
    throw ConfigError(g.where("payload") + " = '" + payload + "' is invalid; allowed: urdf, config");
  }
  c.payload_mass_kg = g.get<double>("mass_kg");
  c.payload_com_m = get_array<3>(g, "com_m");
  c.gravity_mps2 = g.get<double>("g");

  const ConfigNode j = root.child("joint_state");
  c.joint_state_timeout_s = j.get<double>("timeout_s");
  const std::string missing = j.get<std::string>("when_missing");
  if (missing == "fault") {
    c.when_missing = MissingJointState::kFault;
  } else if (missing == "nominal") {
    c.when_missing = MissingJointState::kNominal;
  } else {
    throw ConfigError(j.where("when_missing") + " = '" + missing +
                      "' is invalid; allowed: fault, nominal");
  }
  c.nominal_positions = get_array<7>(j, "nominal_positions");

  const ConfigNode h = root.child("health");
  c.health_period_s = h.get<double>("period_s");

  root.finish();
  validate(c);
  return c;
}

FtSensorConfig load_ft_sensor_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_ft_sensor_config(text.str(), path, directory_of(path));
}

void validate(const FtSensorConfig& c) {
  const ConfigValidator v(c.source);
  v.require(!c.host.empty(), "sensor.host", "''", "a host name or IPv4 address");
  v.in_range("sensor.rate_hz", c.rate_hz, 1.0, 10000.0);
  v.in_range("sensor.max_records_per_datagram", c.max_records_per_datagram, 1,
             static_cast<double>(rdt::kMaxRecordsPerDatagram));
  v.in_range("sensor.connect_timeout_s", c.connect_timeout_s, 0.01, 600.0);
  // The timeout must span a few records, or an ordinary scheduling hiccup is a fault.
  v.in_range("sensor.stream_timeout_s", c.stream_timeout_s, 3.0 / c.rate_hz, 10.0);
  v.in_range("sensor.restart_interval_s", c.restart_interval_s, 0.001, 10.0);

  const bool cpf = c.counts_per_force != 0.0, cpt = c.counts_per_torque != 0.0;
  v.require(cpf == cpt, "calibration.counts_per_force",
            number(c.counts_per_force) + " with counts_per_torque " + number(c.counts_per_torque),
            "both 0 (read READCALINFO from the sensor) or both positive");
  if (cpf) {
    v.in_range("calibration.counts_per_force", c.counts_per_force, 1e-3, 4294967295.0);
    v.in_range("calibration.counts_per_torque", c.counts_per_torque, 1e-3, 4294967295.0);
  }
  v.require(rdt::force_unit_code(c.force_unit) != 0, "calibration.force_unit",
            "'" + c.force_unit + "'", rdt::force_unit_names());
  v.require(rdt::torque_unit_code(c.torque_unit) != 0, "calibration.torque_unit",
            "'" + c.torque_unit + "'", rdt::torque_unit_names());
  v.in_range("calibration.timeout_s", c.calibration_timeout_s, 0.01, 60.0);

  for (std::size_t i = 0; i < 3; ++i) {
    v.in_interval("faults.force_range_n[" + std::to_string(i) + "]", c.force_range_n[i], 0.0, true,
                  1e6, false);
    v.in_interval("faults.torque_range_nm[" + std::to_string(i) + "]", c.torque_range_nm[i], 0.0,
                  true, 1e5, false);
  }
  v.in_range("faults.malformed_limit", c.malformed_limit, 1, 1000);
  v.in_range("faults.recovery_records", c.recovery_records, 1, 100000);
  if (c.stop_repeat_s != 0.0) v.in_range("faults.stop_repeat_s", c.stop_repeat_s, 0.05, 60.0);
  v.in_range("bias.samples", c.bias_samples, 1, 100000);

  // Strictly below Nyquist (above 0.45 fs the pre-warped design is badly conditioned) and
  // at least 1 Hz (below, a direct-form biquad loses precision and the lag is useless for
  // an interaction force).
  if (c.cutoff_hz != 0.0) {
    v.in_range("filter.cutoff_hz", c.cutoff_hz, 1.0, 0.45 * c.rate_hz);
  }

  v.require(!c.urdf.empty(), "frames.urdf", "''", "the robot's URDF file");
  v.require(!c.sensor_frame.empty(), "frames.sensor_frame", "''", "a URDF link name");
  v.require(!c.output_frame.empty(), "frames.output_frame", "''", "a URDF link name");

  v.in_range("gravity.mass_kg", c.payload_mass_kg, 0.0, 500.0);
  for (std::size_t i = 0; i < 3; ++i) {
    v.in_range("gravity.com_m[" + std::to_string(i) + "]", c.payload_com_m[i], -5.0, 5.0);
  }
  v.in_range("gravity.g", c.gravity_mps2, 9.7, 9.9);

  v.in_range("joint_state.timeout_s", c.joint_state_timeout_s, 0.001, 10.0);
  for (std::size_t i = 0; i < 7; ++i) {
    v.finite("joint_state.nominal_positions[" + std::to_string(i) + "]", c.nominal_positions[i]);
  }
  v.in_range("health.period_s", c.health_period_s, 0.05, 10.0);
}

void apply_sensor_address(FtSensorConfig& c, const std::string& address) {
  const std::string where = "--sensor '" + address + "'";
  if (address.empty()) throw ConfigError(where + ": empty; expected HOST[:UDP_PORT]");
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) {
    c.host = address;
    return;
  }
  if (address.find(':') != colon) {
    throw ConfigError(where + ": expected HOST[:UDP_PORT] (IPv6 addresses are not supported)");
  }
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  if (host.empty()) throw ConfigError(where + ": the host is empty; expected HOST[:UDP_PORT]");
  bool digits = !port.empty() && port.size() <= 5;
  for (const char ch : port) digits = digits && ch >= '0' && ch <= '9';
  const long p = digits ? std::stol(port) : 0;
  if (!digits || p < 1 || p > 65535) {
    throw ConfigError(where + ": port '" + port + "' is invalid; allowed: 1..65535");
  }
  c.host = host;
  c.udp_port = static_cast<std::uint16_t>(p);
}

}  // namespace dtr::ft
