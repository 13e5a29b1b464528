#pragma once
// Configuration of dtr-ft-sensor (config/ft_sensor.yaml; every key documented there and in
// docs/ft_sensor.md). Loaded strictly (missing or unknown keys are errors) and checked by
// one validate() whose messages name the file, the key, the value and the allowed range.
#include <array>
#include <cstdint>
#include <string>

#include "dtr/common/config.hpp"

namespace dtr::ft {

enum class PayloadSource : std::uint8_t { kUrdf, kConfig };
enum class MissingJointState : std::uint8_t {
  kFault,    // publish the wrench flagged as a fault + a StopRequest (STOP_STALE_INPUT)
  kNominal,  // use the last joint state received, or nominal_positions before the first
};

struct FtSensorConfig {
  std::string source;  // the file (or text) it came from, for messages

  // sensor: the Net F/T and its RDT stream
  std::string host = "127.0.0.1";
  std::uint16_t udp_port = 49152;
  double rate_hz = 1000.0;               // RDT output rate configured on the sensor
  unsigned max_records_per_datagram = 1; // 1 for the real-time stream (command 0x0002)
  double connect_timeout_s = 5.0;        // start-up: first record within this, else exit 1
  double stream_timeout_s = 0.02;        // a running stream silent this long is a fault
  double restart_interval_s = 0.1;       // while silent: resend the start command this often

  // calibration: counts per unit from the configuration, or READCALINFO over TCP
  double counts_per_force = 0.0;   // 0 (both) = read them from the sensor
  double counts_per_torque = 0.0;
  std::string force_unit = "N";    // unit of counts_per_force (config calibration only)
  std::string torque_unit = "N-m";
  std::uint16_t calibration_tcp_port = 49151;
  double calibration_timeout_s = 2.0;

  // faults
  std::array<double, 3> force_range_n{660.0, 660.0, 1980.0};  // |F| >= range: saturated
  std::array<double, 3> torque_range_nm{60.0, 60.0, 60.0};
  unsigned malformed_limit = 3;    // this many malformed datagrams in a row: a fault
  unsigned recovery_records = 50;  // good records in a row that clear a stream fault
  double stop_repeat_s = 1.0;      // repeat the active stop request this often (0 = never)

  // bias (tare)
  bool bias_at_startup = true;
  unsigned bias_samples = 100;

  // filter
  double cutoff_hz = 50.0;  // 0 = no filter

  // frames
  std::string urdf;  // resolved path of the robot model
  std::string sensor_frame = "ft_sensor_link";
  std::string output_frame = "base_link";

  // gravity compensation
  bool gravity_enabled = true;
  PayloadSource payload = PayloadSource::kUrdf;
  double payload_mass_kg = 0.0;               // payload: config
  std::array<double, 3> payload_com_m{0, 0, 0};  // payload: config, in the sensor frame
  double gravity_mps2 = 9.80665;

  // joint state (dtr/joints/state) for the gravity compensation and the frame transform
  double joint_state_timeout_s = 0.1;
  MissingJointState when_missing = MissingJointState::kFault;
  std::array<double, 7> nominal_positions{0, 0, 0, 0, 0, 0, 0};

  // health
  double health_period_s = 0.5;
};

// Reads and validates the file (throws ConfigError).
FtSensorConfig load_ft_sensor_config(const std::string& path);
// From YAML text; a relative frames.urdf resolves next to `base_dir` if the file is there,
// else through default_config_path().
FtSensorConfig parse_ft_sensor_config(const std::string& yaml, const std::string& source,
                                      const std::string& base_dir);
// Throws ConfigError naming the field, its value and what is allowed.
void validate(const FtSensorConfig& config);
// Applies --sensor HOST[:UDP_PORT] (throws ConfigError for a malformed address).
void apply_sensor_address(FtSensorConfig& config, const std::string& address);

const char* payload_source_name(PayloadSource p) noexcept;
const char* missing_joint_state_name(MissingJointState m) noexcept;

}  // namespace dtr::ft
