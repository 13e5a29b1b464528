#pragma once
// Configuration of dtr-joint-servo (config/joint_servo.yaml), loaded strictly (every key
// required, unknown keys refused) and checked in validate(): the cycle, the buses, the drive
// identity the master checks at boot, the PDO layout, the seven axes (order wheel_1, wheel_2,
// wheel_3, q1, q2, q3, q4: node id, bus, unit scaling, velocity limit, stop ramps), the
// drives' own reactions (0x6007, 0x605A, 0x605E), the stop policy, and the bus-load ceiling (bus_load() computes the load of each bus from this configuration).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dtr/canopen/bus_load.hpp"
#include "dtr/canopen/pdo.hpp"

namespace dtr::joint_servo {

inline constexpr std::size_t kAxisCount = 7;
inline constexpr std::size_t kMaxBuses = 4;
// JointState / JointCommand order.
inline constexpr std::array<const char*, kAxisCount> kAxisNames = {
    "wheel_1", "wheel_2", "wheel_3", "q1", "q2", "q3", "q4"};

// Objects the master knows how to map into PDOs.
enum class PdoObject : std::uint8_t {
  kControlword,      // 0x6040 u16 (RPDO)
  kTargetVelocity,   // 0x60FF i32 (RPDO, CSV)
  kTargetTorque,     // 0x6071 i16 (RPDO, CST)
  kStatusword,       // 0x6041 u16 (TPDO)
  kPositionActual,   // 0x6064 i32 (TPDO)
  kVelocityActual,   // 0x606C i32 (TPDO)
  kTorqueActual,     // 0x6077 i16 (TPDO)
  kErrorCode,        // 0x603F u16 (TPDO)
};
canopen::PdoEntry pdo_entry(PdoObject o) noexcept;
const char* pdo_object_name(PdoObject o) noexcept;

enum class DriveMode : std::uint8_t { kCsv, kCst };
enum class StopMode : std::uint8_t {
  kQuickStop,     // controlword quick stop: the drive ramps down on its quick-stop ramp
  kZeroVelocity,  // stay in operation enabled with a zero target (holds position actively)
};

struct AxisConfig {
  std::string name;
  int bus = 0;
  std::uint8_t node_id = 1;
  double position_counts_per_unit = 1.0;  // increments per rad (or m)
  double velocity_counts_per_unit = 1.0;  // velocity units per rad/s (or m/s)
  double rated_torque = 1.0;              // N m (or N) = 1000 per mille of 0x6077 / 0x6071
  double max_velocity = 1.0;              // rad/s (or m/s): commands are clamped to it
  double max_torque = 1.0;                // N m (or N): CST commands are clamped to it
  // The drive's own stop ramps, rad/s^2 (or m/s^2), written at boot in the drive's
  // acceleration units (velocity units per second, CiA 402 default: this x
  // velocity_counts_per_unit): 0x6085 quick stop deceleration (quick stop, a lost master);
  // 0x6084 profile deceleration, the slow-down ramp of the fault reaction.
  double quick_stop_deceleration = 1.0;
  double slow_down_deceleration = 1.0;

  // `deceleration` (rad/s^2, m/s^2) in the drive's acceleration units, rounded.
  std::uint32_t acceleration_units(double deceleration) const noexcept;
};

struct JointServoConfig {
  double cycle_hz = 250.0;
  double bitrate = 1e6;
  double bus_load_ceiling = 0.7;
  std::vector<std::string> buses;        // default addresses; --bus overrides in order

  std::uint8_t master_node_id = 127;     // node id of the master's heartbeat
  // Sent from the real-time cycle (a hung servo stops it), so the effective period is a whole
  // number of cycles: master_heartbeat_period_ms().
  std::uint16_t master_heartbeat_ms = 4;

  // Drives (the same for all seven).
  DriveMode mode = DriveMode::kCsv;
  std::uint32_t device_type = 0x00020192;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint16_t heartbeat_ms = 100;          // 0x1017 written into each drive
  std::uint16_t heartbeat_timeout_ms = 350;  // master's consumer of each drive
  std::uint16_t master_timeout_ms = 20;      // 0x1016:01 in the drives (>= 3 master heartbeat periods)
  std::int16_t quick_stop_option = 6;        // 0x605A: 1, 2, 5 or 6 (a ramp)
  std::int16_t abort_connection_option = 3;  // 0x6007: 1 (fault) or 3 (quick stop) on a lost master
  std::int16_t fault_reaction_option = 1;    // 0x605E: 1 (slow-down ramp) or 2 (quick-stop ramp)
  int tpdo_timeout_cycles = 5;
  // Plausibility of the feedback (a frozen encoder or feedback buffer whose TPDOs go on):
  // position and velocity actual bit-for-bit unchanged for stale_feedback_cycles cycles while
  // the axis is commanded or measured above stale_feedback_velocity (SI) is a stop.
  int stale_feedback_cycles = 5;
  double stale_feedback_velocity = 0.02;

  // Boot.
  double bootup_timeout_s = 2.0;
  double sdo_timeout_s = 0.05;
  int sdo_retries = 2;
  double transition_timeout_s = 0.5;

  // Commands and stops.
  double command_timeout_s = 0.02;
  StopMode stop_mode = StopMode::kQuickStop;
  double resume_fresh_s = 0.2;
  double resume_max_velocity = 0.05;

  std::vector<std::vector<PdoObject>> rpdos;
  std::vector<std::vector<PdoObject>> tpdos;
  std::array<AxisConfig, kAxisCount> axes;

  // Throws ConfigError (file, key, value, allowed range).
  static JointServoConfig load(const std::string& path);
  static JointServoConfig from_string(const std::string& yaml, const std::string& source);
  void validate(const std::string& source) const;

  // The master heartbeat's longest gap: master_heartbeat_ms rounded up to whole cycles (ms).
  double master_heartbeat_period_ms() const noexcept;

  int bus_count() const noexcept { return static_cast<int>(buses.size()); }
  canopen::PdoMapping rpdo_mapping(std::size_t n) const noexcept;
  canopen::PdoMapping tpdo_mapping(std::size_t n) const noexcept;
  // Load of one bus: SYNC + every axis' RPDOs and TPDOs per cycle, heartbeats of its drives
  // and of the master spread over time.
  canopen::BusLoadCalculator bus_load(int bus) const noexcept;
};

}  // namespace dtr::joint_servo
