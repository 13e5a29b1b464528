#pragma once
// Every parameter of the admittance controller (config/admittance.yaml), loaded strictly
// through dtr::ConfigNode and checked by validate() (and, with the URDF, by
// validate_against()). Messages name the file, the key, the value and the allowed range.
#include <array>
#include <string>

#include "dtr/admittance/axes.hpp"

namespace dtr {
class ConfigNode;
class RobotModel;
}  // namespace dtr

namespace dtr::admittance {

// velocity: eq. 1 integrated for Xc', CiA 402 CSV targets (default);
// torque: eq. 3, CST targets through J^T (the door kept open, SYSTEM.md section 4).
enum class ControlMode { velocity, torque };
// Sign of dtr/ft/wrench: partner_on_robot = the ATI convention dtr-ft-sensor publishes (the
// wrench the partner applies to the robot; negated into Fi, the configured default);
// robot_on_partner = Fi of eq. 1 directly (SYSTEM.md's reading of Fi).
enum class WrenchSign { robot_on_partner, partner_on_robot };

const char* mode_name(ControlMode m) noexcept;

// The two readings of Fd in eq. 1 (SYSTEM.md section 4; docs/paper-map.md):
// clamp: Fd = clamp(Fi, Fd_min, Fd_max), the guidance-force limit: inside the range the law
//   reduces to Kd (Xc' - Xd') = (Kf - 1) Fi (with Kf = 1 the robot follows Xd' whatever the
//   partner does), beyond it the robot yields to the excess (the default);
// setpoint: Fd = clamp(M_p Xd'', Fd_min, Fd_max), the desired guiding force: what leading
//   the nominal partner of Fig. 2 (stability.partner_mass_kg, partner_inertia_kgm2 about z)
//   along the figure takes, within the same ranges; Kd (Xc' - Xd') = Kf Fd - Fi, so the robot
//   yields to any deviation of Fi from Kf Fd in proportion to 1/Kd.
enum class FdMode { clamp, setpoint };
const char* fd_mode_name(FdMode m) noexcept;

struct AxisConfig {
  bool interaction = false;   // Fi enters eq. 1 on this axis (x, y, phi); else Fi = Fd = 0
  double fd_min = 0.0;        // guidance-force range of Fd (clamp of Fi or of the setpoint)
  double fd_max = 0.0;        // (N, N m); fd_min < 0 < fd_max on interaction axes
  double kd = 0.0;            // initial damping gain (N s/m, N m s/rad)
  double kf = 1.0;            // initial force gain, [0, 1]
  bool gains_from_message = false;  // dtr/coach/gains sets kd/kf of this axis
  double stop_deceleration = 1.0;   // ramp to zero on a stop (m/s^2, rad/s^2)
};

struct GainRateConfig {
  double kd_per_s = 100.0;  // how fast Kd may move toward a new gain
  double kf_per_s = 1.0;
};

struct SafetyConfig {
  double wrench_timeout_s = 0.02;       // older wrench = stale input: stop
  double joint_state_timeout_s = 0.1;   // older joint state = stale input: stop
  double hard_limit_factor = 1.25;      // |Fi| over factor x range end = stop request
  double hard_limit_hold_s = 0.01;      // ... for at least this long
  // Time scaling of the figure (partner safety): r = max over the force axes of Fi / the
  // range end on its side (plus lookahead x its rising rate); the figure's speed factor is
  // 1 up to start_ratio, 0 at zero_ratio, linear between, approached at most at
  // rate_down / rate_up per second.
  double scale_start_ratio = 0.7;
  double scale_zero_ratio = 1.05;
  double scale_rate_down_per_s = 10.0;
  double scale_rate_up_per_s = 1.0;
  // The ratio used for s looks ahead by this long along its (filtered, rising) rate, so a
  // partner who stops abruptly slows the figure before the force gets there (0: off).
  double scale_lookahead_s = 0.1;
  double position_margin_m = 0.002;     // mu_s: an axis this close to its limit is at it
  double position_margin_rad = 0.02;
  // Own stops (force limit, stale or invalid input) latch. 0: only an operator reset (a
  // StopRequest with active = false and reason STOP_OPERATOR) clears them; > 0: they also
  // clear once their cause has been gone this long.
  double auto_clear_s = 0.0;
  bool require_drives_enabled = true;   // hold (zero) unless every drive is operation enabled
};

struct StabilityConfig {
  bool enabled = true;
  double partner_mass_kg = 70.0;          // Mh of Fig. 2 (x and y)
  double partner_inertia_kgm2 = 2.0;      // the partner about the vertical axis (phi)
  double robot_time_constant_s = 0.02;    // velocity-loop lag of the drives
  double loop_delay_s = 0.002;            // sensor-to-command delay (first-order Pade)
  double min_decay_rate = 0.0;            // every pole must have Re < -min_decay_rate (1/s)
  std::array<double, kForceAxes> prior_kh{};  // used until the estimate has converged
  std::array<double, kForceAxes> prior_dh{};
  double forgetting = 0.995;              // RLS forgetting factor per leg sample
  unsigned min_updates = 200;             // samples before the estimate replaces the prior
  double min_confidence = 0.5;            // leg-track confidence needed for an update
  double kh_max = 5.0e5;                  // estimates are clamped to [0, max] (Fig. 2 range)
  double dh_max = 1.2e3;
};

struct OutputConfig {
  unsigned couple_state_decimation = 10;  // publish dtr/couple/state every N steps
  double health_period_s = 0.5;
};

struct AdmittanceConfig {
  std::string urdf;         // resolved paths (relative ones are relative to the YAML file)
  std::string figures_dir;
  std::string lesson;
  ControlMode mode = ControlMode::velocity;
  double rate_hz = 1000.0;
  double max_dt_s = 0.005;  // a longer step is integrated as this long (and counted)
  WrenchSign wrench_sign = WrenchSign::partner_on_robot;
  FdMode fd_mode = FdMode::clamp;
  std::array<AxisConfig, kAxes> axes{};
  GainRateConfig gain_rate;
  SafetyConfig safety;
  StabilityConfig stability;
  OutputConfig output;

  static AdmittanceConfig load_file(const std::string& path);
  static AdmittanceConfig from_node(const ConfigNode& root, const std::string& base_dir);
  // Ranges of every field. Throws dtr::ConfigError.
  void validate(const std::string& source) const;
  // What needs the robot: the stop ramps must be within the drives' acceleration limits.
  void validate_against(const RobotModel& model, const std::string& source) const;
};

}  // namespace dtr::admittance
