#include "dtr/admittance/admittance_config.hpp"

#include <cmath>
#include <string>

#include "dtr/common/config.hpp"
#include "dtr/common/config_helpers.hpp"
#include "dtr/common/robot_model.hpp"

namespace dtr::admittance {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const char* mode_name(ControlMode m) noexcept {
  return m == ControlMode::velocity ? "velocity" : "torque";
}

const char* fd_mode_name(FdMode m) noexcept {
  return m == FdMode::clamp ? "clamp" : "setpoint";
}

AdmittanceConfig AdmittanceConfig::load_file(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  AdmittanceConfig c = from_node(root, directory_of(path));
  root.finish();
  c.validate(path);
  return c;
}

AdmittanceConfig AdmittanceConfig::from_node(const ConfigNode& root, const std::string& base) {
  AdmittanceConfig c;
  const ConfigValidator check(root.source());
  c.urdf = resolve_beside(base, root.get<std::string>("urdf"));
  c.figures_dir = resolve_beside(base, root.get<std::string>("figures"));
  c.lesson = resolve_beside(base, root.get<std::string>("lesson"));
  const std::string mode = root.get<std::string>("mode");
  check.require(mode == "velocity" || mode == "torque", root.path("mode"), mode,
                "velocity or torque");
  c.mode = mode == "velocity" ? ControlMode::velocity : ControlMode::torque;
  c.rate_hz = root.get<double>("rate_hz");
  c.max_dt_s = root.get<double>("max_dt_s");
  const std::string sign = root.get<std::string>("wrench_sign");
  check.require(sign == "robot_on_partner" || sign == "partner_on_robot", root.path("wrench_sign"),
                sign, "robot_on_partner or partner_on_robot");
  c.wrench_sign =
      sign == "robot_on_partner" ? WrenchSign::robot_on_partner : WrenchSign::partner_on_robot;
  const std::string fd_mode = root.get<std::string>("fd_mode");
  check.require(fd_mode == "clamp" || fd_mode == "setpoint", root.path("fd_mode"), fd_mode,
                "clamp or setpoint");
  c.fd_mode = fd_mode == "clamp" ? FdMode::clamp : FdMode::setpoint;

  const ConfigNode axes = root.child("axes");
  for (std::size_t i = 0; i < kAxes; ++i) {
    const ConfigNode a = axes.child(kAxisNames[i]);
    AxisConfig& ax = c.axes[i];
    ax.interaction = a.get<bool>("interaction");
    const auto fd = a.get_list<double>("fd", 2);
    ax.fd_min = fd[0];
    ax.fd_max = fd[1];
    ax.kd = a.get<double>("kd");
    ax.kf = a.get<double>("kf");
    ax.gains_from_message = a.get<bool>("gains_from_message");
    ax.stop_deceleration = a.get<double>("stop_deceleration");
  }
  const ConfigNode gr = root.child("gain_rate");
  c.gain_rate.kd_per_s = gr.get<double>("kd_per_s");
  c.gain_rate.kf_per_s = gr.get<double>("kf_per_s");

  const ConfigNode s = root.child("safety");
  SafetyConfig& sf = c.safety;
  sf.wrench_timeout_s = s.get<double>("wrench_timeout_s");
  sf.joint_state_timeout_s = s.get<double>("joint_state_timeout_s");
  sf.hard_limit_factor = s.get<double>("hard_limit_factor");
  sf.hard_limit_hold_s = s.get<double>("hard_limit_hold_s");
  sf.scale_start_ratio = s.get<double>("scale_start_ratio");
  sf.scale_zero_ratio = s.get<double>("scale_zero_ratio");
  sf.scale_rate_down_per_s = s.get<double>("scale_rate_down_per_s");
  sf.scale_rate_up_per_s = s.get<double>("scale_rate_up_per_s");
  sf.scale_lookahead_s = s.get<double>("scale_lookahead_s");
  sf.position_margin_m = s.get<double>("position_margin_m");
  sf.position_margin_rad = s.get<double>("position_margin_rad");
  sf.auto_clear_s = s.get<double>("auto_clear_s");
  sf.require_drives_enabled = s.get<bool>("require_drives_enabled");

  const ConfigNode st = root.child("stability");
  StabilityConfig& g = c.stability;
  g.enabled = st.get<bool>("enabled");
  g.partner_mass_kg = st.get<double>("partner_mass_kg");
  g.partner_inertia_kgm2 = st.get<double>("partner_inertia_kgm2");
  g.robot_time_constant_s = st.get<double>("robot_time_constant_s");
  g.loop_delay_s = st.get<double>("loop_delay_s");
  g.min_decay_rate = st.get<double>("min_decay_rate");
  const auto kh = st.get_list<double>("prior_kh", kForceAxes);
  const auto dh = st.get_list<double>("prior_dh", kForceAxes);
  for (std::size_t i = 0; i < kForceAxes; ++i) {
    g.prior_kh[i] = kh[i];
    g.prior_dh[i] = dh[i];
  }
  g.forgetting = st.get<double>("forgetting");
  g.min_updates = st.get<unsigned>("min_updates");
  g.min_confidence = st.get<double>("min_confidence");
  g.kh_max = st.get<double>("kh_max");
  g.dh_max = st.get<double>("dh_max");

  const ConfigNode o = root.child("output");
  c.output.couple_state_decimation = o.get<unsigned>("couple_state_decimation");
  c.output.health_period_s = o.get<double>("health_period_s");
  return c;
}

void AdmittanceConfig::validate(const std::string& source) const {
  const ConfigValidator c(source);
  c.require(!urdf.empty(), "urdf", urdf, "a URDF file");
  c.require(!figures_dir.empty(), "figures", figures_dir, "a directory");
  c.require(!lesson.empty(), "lesson", lesson, "a lesson plan file");
  c.in_range("rate_hz", rate_hz, 10.0, 10000.0);
  c.in_range("max_dt_s", max_dt_s, 1.0 / rate_hz, 0.1);
  for (std::size_t i = 0; i < kAxes; ++i) {
    const AxisConfig& a = axes[i];
    const std::string k = std::string("axes.") + kAxisNames[i];
    if (i < kForceAxes) {
      c.require(a.interaction, k + ".interaction", "false",
                "true (x, y and phi carry the guidance force of section IV-A)");
    } else {
      c.require(!a.interaction, k + ".interaction", "true",
                "false (the Fd ranges of section IV-A are for x, y and phi only)");
    }
    if (a.interaction) {
      c.in_interval(k + ".fd[0]", a.fd_min, -1000.0, false, 0.0, true);
      c.in_interval(k + ".fd[1]", a.fd_max, 0.0, true, 1000.0, false);
    } else {
      c.require(a.fd_min == 0.0 && a.fd_max == 0.0, k + ".fd",
                "[" + num(a.fd_min) + ", " + num(a.fd_max) + "]",
                "[0, 0] on an axis without interaction");
    }
    c.in_interval(k + ".kd", a.kd, 0.0, true, 1.0e5, false);
    c.in_range(k + ".kf", a.kf, 0.0, 1.0);
    c.in_interval(k + ".stop_deceleration", a.stop_deceleration, 0.0, true, 100.0, false);
  }
  c.in_interval("gain_rate.kd_per_s", gain_rate.kd_per_s, 0.0, true, 1.0e6, false);
  c.in_interval("gain_rate.kf_per_s", gain_rate.kf_per_s, 0.0, true, 1.0e3, false);
  const SafetyConfig& s = safety;
  c.in_range("safety.wrench_timeout_s", s.wrench_timeout_s, 1.0 / rate_hz, 1.0);
  c.in_range("safety.joint_state_timeout_s", s.joint_state_timeout_s, 1.0 / rate_hz, 1.0);
  c.in_interval("safety.hard_limit_factor", s.hard_limit_factor, 1.0, true, 3.0, false);
  c.in_range("safety.hard_limit_hold_s", s.hard_limit_hold_s, 0.0, 0.5);
  c.in_interval("safety.scale_start_ratio", s.scale_start_ratio, 0.0, false, 1.0, false);
  c.in_interval("safety.scale_zero_ratio", s.scale_zero_ratio, s.scale_start_ratio, true,
                s.hard_limit_factor, true);
  c.in_interval("safety.scale_rate_down_per_s", s.scale_rate_down_per_s, 0.0, true, 1000.0, false);
  c.in_interval("safety.scale_rate_up_per_s", s.scale_rate_up_per_s, 0.0, true, 1000.0, false);
  c.in_range("safety.scale_lookahead_s", s.scale_lookahead_s, 0.0, 1.0);
  c.in_range("safety.position_margin_m", s.position_margin_m, 0.0, 0.05);
  c.in_range("safety.position_margin_rad", s.position_margin_rad, 0.0, 0.5);
  c.in_range("safety.auto_clear_s", s.auto_clear_s, 0.0, 3600.0);
  const StabilityConfig& g = stability;
  c.in_interval("stability.partner_mass_kg", g.partner_mass_kg, 0.0, true, 500.0, false);
  c.in_interval("stability.partner_inertia_kgm2", g.partner_inertia_kgm2, 0.0, true, 100.0, false);
  c.in_interval("stability.robot_time_constant_s", g.robot_time_constant_s, 0.0, true, 1.0, false);
  c.in_range("stability.loop_delay_s", g.loop_delay_s, 0.0, 0.1);
  c.in_range("stability.min_decay_rate", g.min_decay_rate, 0.0, 100.0);
  c.in_interval("stability.kh_max", g.kh_max, 0.0, true, 1.0e7, false);
  c.in_interval("stability.dh_max", g.dh_max, 0.0, true, 1.0e5, false);
  for (std::size_t i = 0; i < kForceAxes; ++i) {
    c.in_range("stability.prior_kh[" + std::to_string(i) + "]", g.prior_kh[i], 0.0, g.kh_max);
    c.in_range("stability.prior_dh[" + std::to_string(i) + "]", g.prior_dh[i], 0.0, g.dh_max);
  }
  c.in_interval("stability.forgetting", g.forgetting, 0.9, false, 1.0, false);
  c.in_range("stability.min_updates", g.min_updates, 1, 1000000);
  c.in_range("stability.min_confidence", g.min_confidence, 0.0, 1.0);
  c.in_range("output.couple_state_decimation", output.couple_state_decimation, 1, 100000);
  c.in_range("output.health_period_s", output.health_period_s, 0.05, 60.0);
}

void AdmittanceConfig::validate_against(const RobotModel& model, const std::string& source) const {
  // The stop ramp scales all axes together, so each wheel's deceleration is at most
  // sum_j |B_ij| d_j (B = base_to_wheels, d = the stop decelerations of x, y, phi).
  const ConfigValidator c(source);
  const auto& lim = model.limits();
  const Eigen::Matrix3d& b = model.base_to_wheels();
  for (int w = 0; w < 3; ++w) {
    double acc = 0.0;
    for (int j = 0; j < 3; ++j) acc += std::abs(b(w, j)) * axes[static_cast<std::size_t>(j)].stop_deceleration;
    c.require(acc <= lim[static_cast<std::size_t>(w)].max_acceleration * (1.0 + 1e-9),
              "axes.{x,y,phi}.stop_deceleration",
              num(axes[0].stop_deceleration) + ", " + num(axes[1].stop_deceleration) + ", " +
                  num(axes[2].stop_deceleration),
              "a ramp " + model.joint_names()[static_cast<std::size_t>(w)] + " can follow (needs " +
                  num(acc) + " rad/s^2, limit " +
                  num(lim[static_cast<std::size_t>(w)].max_acceleration) + ")");
  }
  for (std::size_t j = kAxisQ1; j < kAxes; ++j) {
    c.require(axes[j].stop_deceleration <= lim[j].max_acceleration * (1.0 + 1e-9),
              std::string("axes.") + kAxisNames[j] + ".stop_deceleration",
              num(axes[j].stop_deceleration),
              "at most the drive's acceleration limit " + num(lim[j].max_acceleration));
  }
}

}  // namespace dtr::admittance
