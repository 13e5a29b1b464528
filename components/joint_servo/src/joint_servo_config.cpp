#include "dtr/joint_servo/joint_servo_config.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "dtr/canopen/bus_address.hpp"
#include "dtr/canopen/object_ids.hpp"
#include "dtr/common/config.hpp"

namespace dtr::joint_servo {
namespace od = canopen::od;

canopen::PdoEntry pdo_entry(PdoObject o) noexcept {
  switch (o) {
    case PdoObject::kControlword: return {od::kControlword, 0, 16, false};
    case PdoObject::kTargetVelocity: return {od::kTargetVelocity, 0, 32, true};
    case PdoObject::kTargetTorque: return {od::kTargetTorque, 0, 16, true};
    case PdoObject::kStatusword: return {od::kStatusword, 0, 16, false};
    case PdoObject::kPositionActual: return {od::kPositionActual, 0, 32, true};
    case PdoObject::kVelocityActual: return {od::kVelocityActual, 0, 32, true};
    case PdoObject::kTorqueActual: return {od::kTorqueActual, 0, 16, true};
    case PdoObject::kErrorCode: return {od::kErrorCode, 0, 16, false};
  }
  return {};
}

const char* pdo_object_name(PdoObject o) noexcept {
  switch (o) {
    case PdoObject::kControlword: return "controlword";
    case PdoObject::kTargetVelocity: return "target_velocity";
    case PdoObject::kTargetTorque: return "target_torque";
    case PdoObject::kStatusword: return "statusword";
    case PdoObject::kPositionActual: return "position_actual";
    case PdoObject::kVelocityActual: return "velocity_actual";
    case PdoObject::kTorqueActual: return "torque_actual";
    case PdoObject::kErrorCode: return "error_code";
  }
  return "?";
}

namespace {

constexpr PdoObject kAllObjects[] = {
    PdoObject::kControlword,    PdoObject::kTargetVelocity, PdoObject::kTargetTorque,
    PdoObject::kStatusword,     PdoObject::kPositionActual, PdoObject::kVelocityActual,
    PdoObject::kTorqueActual,   PdoObject::kErrorCode};

bool is_rx_object(PdoObject o) {
  return o == PdoObject::kControlword || o == PdoObject::kTargetVelocity ||
         o == PdoObject::kTargetTorque;
}

std::vector<std::vector<PdoObject>> read_pdos(const ConfigNode& node, const std::string& key) {
  std::vector<std::vector<PdoObject>> out;
  const auto list = node.children(key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::vector<PdoObject> pdo;
    for (const std::string& name : list[i].get_list<std::string>("objects")) {
      bool found = false;
      for (PdoObject o : kAllObjects) {
        if (name == pdo_object_name(o)) {
          pdo.push_back(o);
          found = true;
        }
      }
      if (!found) {
        std::string allowed;
        for (PdoObject o : kAllObjects) allowed += std::string(allowed.empty() ? "" : ", ") + pdo_object_name(o);
        throw ConfigError(list[i].where("objects") + ": unknown object '" + name +
                          "'; allowed: " + allowed);
      }
    }
    out.push_back(pdo);
  }
  return out;
}

std::string hex(std::uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

}  // namespace

namespace {

JointServoConfig parse(const ConfigNode& root) {
  JointServoConfig c;
  c.cycle_hz = root.get<double>("cycle_hz");
  c.bitrate = root.get<double>("bitrate");
  c.bus_load_ceiling = root.get<double>("bus_load_ceiling");
  c.buses = root.get_list<std::string>("buses");

  const ConfigNode master = root.child("master");
  const unsigned master_id = master.get<unsigned>("node_id");
  const unsigned master_hb = master.get<unsigned>("heartbeat_ms");

  const ConfigNode drives = root.child("drives");
  const std::string mode = drives.get<std::string>("mode");
  const unsigned hb = drives.get<unsigned>("heartbeat_ms");
  const unsigned hb_timeout = drives.get<unsigned>("heartbeat_timeout_ms");
  const unsigned master_timeout = drives.get<unsigned>("master_timeout_ms");
  const int qs_option = drives.get<int>("quick_stop_option");
  const int abort_option = drives.get<int>("abort_connection_option");
  const int fault_option = drives.get<int>("fault_reaction_option");
  c.device_type = drives.get<unsigned>("device_type");
  c.vendor_id = drives.get<unsigned>("vendor_id");
  c.product_code = drives.get<unsigned>("product_code");
  c.tpdo_timeout_cycles = drives.get<int>("tpdo_timeout_cycles");
  c.stale_feedback_cycles = drives.get<int>("stale_feedback_cycles");
  c.stale_feedback_velocity = drives.get<double>("stale_feedback_velocity");

  const ConfigNode boot = root.child("boot");
  c.bootup_timeout_s = boot.get<double>("bootup_timeout_s");
  c.sdo_timeout_s = boot.get<double>("sdo_timeout_s");
  c.sdo_retries = boot.get<int>("sdo_retries");
  c.transition_timeout_s = boot.get<double>("transition_timeout_s");

  const ConfigNode cmd = root.child("commands");
  c.command_timeout_s = cmd.get<double>("timeout_s");
  const std::string stop_mode = cmd.get<std::string>("stop_mode");
  c.resume_fresh_s = cmd.get<double>("resume_fresh_s");
  c.resume_max_velocity = cmd.get<double>("resume_max_velocity");

  const ConfigNode pdo = root.child("pdo");
  c.rpdos = read_pdos(pdo, "rpdos");
  c.tpdos = read_pdos(pdo, "tpdos");

  const auto axes = root.children("axes");
  const ConfigValidator v(root.source());
  v.require(axes.size() == kAxisCount, "axes", std::to_string(axes.size()) + " entries",
            "exactly 7 axes in the order wheel_1, wheel_2, wheel_3, q1, q2, q3, q4");
  std::array<unsigned, kAxisCount> node_ids{};
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const ConfigNode& a = axes[i];
    AxisConfig& x = c.axes[i];
    x.name = a.get<std::string>("name");
    x.bus = a.get<int>("bus");
    node_ids[i] = a.get<unsigned>("node_id");
    x.position_counts_per_unit = a.get<double>("position_counts_per_unit");
    x.velocity_counts_per_unit = a.get<double>("velocity_counts_per_unit");
    x.rated_torque = a.get<double>("rated_torque");
    x.max_velocity = a.get<double>("max_velocity");
    x.max_torque = a.get<double>("max_torque");
    x.quick_stop_deceleration = a.get<double>("quick_stop_deceleration");
    x.slow_down_deceleration = a.get<double>("slow_down_deceleration");
  }
  root.finish();

  // Ranges that must hold before narrowing to the struct's types.
  v.in_range("master.node_id", master_id, 1, 127);
  v.in_range("master.heartbeat_ms", master_hb, 0, 65535);
  v.in_range("drives.heartbeat_ms", hb, 1, 65535);
  v.in_range("drives.heartbeat_timeout_ms", hb_timeout, 1, 65535);
  v.in_range("drives.master_timeout_ms", master_timeout, 0, 65535);
  v.in_range("drives.quick_stop_option", qs_option, -32768, 32767);
  v.in_range("drives.abort_connection_option", abort_option, -32768, 32767);
  v.in_range("drives.fault_reaction_option", fault_option, -32768, 32767);
  v.require(mode == "csv" || mode == "cst", "drives.mode", mode, "csv or cst");
  v.require(stop_mode == "quick_stop" || stop_mode == "zero_velocity", "commands.stop_mode",
            stop_mode, "quick_stop or zero_velocity");
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    v.in_range("axes[" + std::to_string(i) + "].node_id", node_ids[i], 1, 127);
    c.axes[i].node_id = static_cast<std::uint8_t>(node_ids[i]);
  }
  c.master_node_id = static_cast<std::uint8_t>(master_id);
  c.master_heartbeat_ms = static_cast<std::uint16_t>(master_hb);
  c.heartbeat_ms = static_cast<std::uint16_t>(hb);
  c.heartbeat_timeout_ms = static_cast<std::uint16_t>(hb_timeout);
  c.master_timeout_ms = static_cast<std::uint16_t>(master_timeout);
  c.quick_stop_option = static_cast<std::int16_t>(qs_option);
  c.abort_connection_option = static_cast<std::int16_t>(abort_option);
  c.fault_reaction_option = static_cast<std::int16_t>(fault_option);
  c.mode = mode == "cst" ? DriveMode::kCst : DriveMode::kCsv;
  c.stop_mode = stop_mode == "zero_velocity" ? StopMode::kZeroVelocity : StopMode::kQuickStop;
  c.validate(root.source());
  return c;
}

}  // namespace

double JointServoConfig::master_heartbeat_period_ms() const noexcept {
  const double cycle_ms = 1000.0 / cycle_hz;
  return std::ceil(static_cast<double>(master_heartbeat_ms) / cycle_ms - 1e-9) * cycle_ms;
}

JointServoConfig JointServoConfig::load(const std::string& path) {
  return parse(ConfigNode::load_file(path));
}

JointServoConfig JointServoConfig::from_string(const std::string& yaml, const std::string& source) {
  return parse(ConfigNode::from_string(yaml, source));
}

void JointServoConfig::validate(const std::string& source) const {
  const ConfigValidator v(source);
  v.in_range("cycle_hz", cycle_hz, 1.0, 2000.0);
  v.in_range("bitrate", bitrate, 10000.0, 1000000.0);
  v.in_interval("bus_load_ceiling", bus_load_ceiling, 0.0, true, 1.0, false);
  v.require(!buses.empty() && buses.size() <= kMaxBuses, "buses", std::to_string(buses.size()) + " entries",
            "1 to 4 bus addresses");
  for (std::size_t b = 0; b < buses.size(); ++b) {
    try {
      (void)canopen::BusAddress::parse(buses[b]);
    } catch (const std::exception& e) {
      v.require(false, "buses[" + std::to_string(b) + "]", buses[b], e.what());
    }
  }
  v.in_range("master.node_id", master_node_id, 1, 127);
  v.require((device_type & 0xFFFF) == od::kCia402Profile, "drives.device_type", hex(device_type),
            "a CiA 402 device type (low 16 bits 0x0192)");
  v.require(heartbeat_timeout_ms > heartbeat_ms, "drives.heartbeat_timeout_ms",
            std::to_string(heartbeat_timeout_ms),
            "more than drives.heartbeat_ms (" + std::to_string(heartbeat_ms) + ")");
  // The drives can only react to a dead master (0x6007) when they watch its heartbeat.
  v.require(master_heartbeat_ms > 0, "master.heartbeat_ms", std::to_string(master_heartbeat_ms),
            "1 to 65535 ms: the drives watch it (0x1016) to stop by themselves when the master dies");
  // At least 3 heartbeat periods (whole cycles): one lost heartbeat frame or one late cycle is
  // no dead master (docs/joint_servo.md "A dead master").
  const double hb_period = master_heartbeat_period_ms();
  char hb_text[32];
  std::snprintf(hb_text, sizeof hb_text, "%.1f", hb_period);
  v.require(master_timeout_ms >= 3.0 * hb_period - 1e-9, "drives.master_timeout_ms", std::to_string(master_timeout_ms),
            "at least 3 master heartbeat periods (3 x " + std::string(hb_text) +
                " ms: master.heartbeat_ms in whole cycles); 0 (no watch) would leave the drives running "
                "on a dead master's last target");
  // Only reactions that ramp the axes to rest: a dead master or a fault must leave the robot
  // stopped by the drives themselves, not coasting (a partner is coupled to it).
  v.require(quick_stop_option == 1 || quick_stop_option == 2 || quick_stop_option == 5 || quick_stop_option == 6,
            "drives.quick_stop_option", std::to_string(quick_stop_option),
            "1 or 5 (slow-down ramp), 2 or 6 (quick-stop ramp); 1, 2 then switch on disabled, 5, 6 "
            "stay in quick stop active");
  v.require(abort_connection_option == od::kAbortFault || abort_connection_option == od::kAbortQuickStop,
            "drives.abort_connection_option", std::to_string(abort_connection_option),
            "3 (quick stop) or 1 (fault: the fault reaction ramp); 0 (no action) keeps the last "
            "target of a dead master, 2 (disable voltage) lets the axes coast");
  v.require(fault_reaction_option == od::kFaultSlowDown || fault_reaction_option == od::kFaultQuickStop,
            "drives.fault_reaction_option", std::to_string(fault_reaction_option),
            "1 (slow-down ramp) or 2 (quick-stop ramp); 0 lets the axes coast");
  v.in_range("drives.tpdo_timeout_cycles", tpdo_timeout_cycles, 1, 1000);
  v.in_range("drives.stale_feedback_cycles", stale_feedback_cycles, 2, 1000);
  v.in_interval("drives.stale_feedback_velocity", stale_feedback_velocity, 0.0, false, 1e6, false);
  v.in_interval("boot.bootup_timeout_s", bootup_timeout_s, 0.0, true, 60.0, false);
  v.in_interval("boot.sdo_timeout_s", sdo_timeout_s, 0.0, true, 10.0, false);
  v.in_range("boot.sdo_retries", sdo_retries, 0, 10);
  v.in_interval("boot.transition_timeout_s", transition_timeout_s, 0.0, true, 10.0, false);
  v.require(command_timeout_s >= 1.5 / cycle_hz && command_timeout_s <= 1.0, "commands.timeout_s",
            std::to_string(command_timeout_s),
            "[1.5 cycles (" + std::to_string(1.5 / cycle_hz) + " s), 1 s]");
  v.in_range("commands.resume_fresh_s", resume_fresh_s, 0.0, 10.0);
  v.non_negative("commands.resume_max_velocity", resume_max_velocity);

  v.require(!rpdos.empty() && rpdos.size() <= canopen::kMaxPdos, "pdo.rpdos",
            std::to_string(rpdos.size()) + " PDOs", "1 to 4 RPDOs");
  v.require(!tpdos.empty() && tpdos.size() <= canopen::kMaxPdos, "pdo.tpdos",
            std::to_string(tpdos.size()) + " PDOs", "1 to 4 TPDOs");
  std::set<PdoObject> rx, tx;
  for (std::size_t n = 0; n < rpdos.size(); ++n) {
    const std::string key = "pdo.rpdos[" + std::to_string(n) + "].objects";
    v.require(rpdo_mapping(n).bits() <= 64 && !rpdos[n].empty(), key,
              std::to_string(rpdo_mapping(n).bits()) + " bits", "1 to 64 bits (8 bytes)");
    for (PdoObject o : rpdos[n]) {
      v.require(is_rx_object(o), key, pdo_object_name(o),
                "controlword, target_velocity, target_torque");
      v.require(rx.insert(o).second, key, pdo_object_name(o), "each object mapped once");
    }
  }
  for (std::size_t n = 0; n < tpdos.size(); ++n) {
    const std::string key = "pdo.tpdos[" + std::to_string(n) + "].objects";
    v.require(tpdo_mapping(n).bits() <= 64 && !tpdos[n].empty(), key,
              std::to_string(tpdo_mapping(n).bits()) + " bits", "1 to 64 bits (8 bytes)");
    for (PdoObject o : tpdos[n]) {
      v.require(!is_rx_object(o), key, pdo_object_name(o),
                "statusword, position_actual, velocity_actual, torque_actual, error_code");
      v.require(tx.insert(o).second, key, pdo_object_name(o), "each object mapped once");
    }
  }
  v.require(rx.count(PdoObject::kControlword) == 1, "pdo.rpdos", "no controlword",
            "the controlword mapped in an RPDO");
  const PdoObject target = mode == DriveMode::kCst ? PdoObject::kTargetTorque : PdoObject::kTargetVelocity;
  v.require(rx.count(target) == 1, "pdo.rpdos", std::string("no ") + pdo_object_name(target),
            std::string(pdo_object_name(target)) + " mapped in an RPDO for drives.mode " +
                (mode == DriveMode::kCst ? "cst" : "csv"));
  v.require(tx.count(PdoObject::kStatusword) == 1, "pdo.tpdos", "no statusword",
            "the statusword mapped in a TPDO");

  std::set<std::pair<int, int>> used;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const AxisConfig& a = axes[i];
    const std::string k = "axes[" + std::to_string(i) + "]";
    v.require(a.name == kAxisNames[i], k + ".name", a.name,
              std::string("'") + kAxisNames[i] + "' (order wheel_1, wheel_2, wheel_3, q1, q2, q3, q4)");
    v.in_range(k + ".bus", a.bus, 0, static_cast<double>(buses.size()) - 1);
    v.in_range(k + ".node_id", a.node_id, 1, 127);
    v.require(a.node_id != master_node_id, k + ".node_id", std::to_string(a.node_id),
              "a node id other than master.node_id");
    v.require(used.insert({a.bus, a.node_id}).second, k + ".node_id", std::to_string(a.node_id),
              "a node id unique on its bus");
    v.positive(k + ".position_counts_per_unit", a.position_counts_per_unit);
    v.positive(k + ".velocity_counts_per_unit", a.velocity_counts_per_unit);
    v.positive(k + ".rated_torque", a.rated_torque);
    v.positive(k + ".max_velocity", a.max_velocity);
    v.positive(k + ".max_torque", a.max_torque);
    v.require(a.max_velocity * a.velocity_counts_per_unit < 2147483647.0, k + ".max_velocity",
              std::to_string(a.max_velocity), "max_velocity * velocity_counts_per_unit below 2^31");
    struct Ramp {
      const char* key;
      double value;
      const char* object;
    };
    for (const Ramp& r : {Ramp{"quick_stop_deceleration", a.quick_stop_deceleration, "0x6085"},
                          Ramp{"slow_down_deceleration", a.slow_down_deceleration, "0x6084"}}) {
      const double units = r.value * a.velocity_counts_per_unit;
      v.require(std::isfinite(r.value) && r.value > 0.0 && units >= 1.0 && units <= 4294967295.0,
                k + "." + r.key, std::to_string(r.value),
                std::string("> 0 with ") + r.key + " * velocity_counts_per_unit in [1, 2^32 - 1] (" +
                    r.object + " is UNSIGNED32 in velocity units/s)");
    }
    v.require(a.max_torque <= 32.767 * a.rated_torque, k + ".max_torque", std::to_string(a.max_torque),
              "at most 32.767 x rated_torque (int16 per mille)");
    // The stale-feedback check needs an encoder that ticks at that velocity: at least 10
    // increments within the window, else a slow axis whose position legitimately did not
    // change would stop the robot.
    const double counts = stale_feedback_velocity * a.position_counts_per_unit * stale_feedback_cycles / cycle_hz;
    v.require(counts >= 10.0, "drives.stale_feedback_velocity", std::to_string(stale_feedback_velocity),
              "enough for " + k + " (" + a.name + ") to move at least 10 increments in stale_feedback_cycles (" +
                  std::to_string(counts) + " now): raise it or stale_feedback_cycles");
  }
  v.in_range("commands.resume_max_velocity", resume_max_velocity, 0.0, 1e9);
}

std::uint32_t AxisConfig::acceleration_units(double deceleration) const noexcept {
  const double u = std::round(deceleration * velocity_counts_per_unit);
  if (!(u >= 0.0)) return 0;
  if (u > 4294967295.0) return 0xFFFFFFFFu;
  return static_cast<std::uint32_t>(u);
}

canopen::PdoMapping JointServoConfig::rpdo_mapping(std::size_t n) const noexcept {
  canopen::PdoMapping m;
  if (n < rpdos.size()) {
    for (PdoObject o : rpdos[n]) m.add(pdo_entry(o));
  }
  return m;
}

canopen::PdoMapping JointServoConfig::tpdo_mapping(std::size_t n) const noexcept {
  canopen::PdoMapping m;
  if (n < tpdos.size()) {
    for (PdoObject o : tpdos[n]) m.add(pdo_entry(o));
  }
  return m;
}

canopen::BusLoadCalculator JointServoConfig::bus_load(int bus) const noexcept {
  canopen::BusLoadCalculator calc(bitrate, cycle_hz);
  calc.add_cyclic(0);  // SYNC
  int drives = 0;
  for (const AxisConfig& a : axes) {
    if (a.bus != bus) continue;
    ++drives;
    for (std::size_t n = 0; n < rpdos.size(); ++n) calc.add_cyclic(rpdo_mapping(n).bytes());
    for (std::size_t n = 0; n < tpdos.size(); ++n) calc.add_cyclic(tpdo_mapping(n).bytes());
    calc.add_periodic(1, heartbeat_ms * 1e-3);
  }
  if (master_heartbeat_ms > 0) calc.add_periodic(1, master_heartbeat_ms * 1e-3);
  (void)drives;
  return calc;
}

}  // namespace dtr::joint_servo
