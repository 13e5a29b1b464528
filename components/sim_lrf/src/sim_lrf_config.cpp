#include "dtr/sim_lrf/sim_lrf_config.hpp"

#include <cmath>

#include "dtr/common/config_helpers.hpp"
#include "dtr/common/robot_model.hpp"

namespace dtr::sim_lrf {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string resolve(const std::string& name) {
  return (!name.empty() && name[0] == '/') ? name : default_config_path(name);
}

}  // namespace

LegPair LegScript::at(double t) const noexcept {
  LegPair p;
  p.radius = radius;
  p.left_present = p.right_present = kind != Kind::kNone;
  double s = 0.0;
  if (kind == Kind::kSway && period_s > 0.0) s = std::sin(2.0 * kPi * std::fmod(t, period_s) / period_s);
  p.left = {left[0] + amplitude[0] * s, left[1] + amplitude[1] * s};
  p.right = {right[0] - amplitude[0] * s, right[1] - amplitude[1] * s};
  return p;
}

SimLrfFileConfig parse_sim_lrf_config(const ConfigNode& root) {
  SimLrfFileConfig c;
  c.lrf.bind_address = root.get<std::string>("bind");
  c.lrf.port = static_cast<std::uint16_t>(root.get<unsigned>("port"));
  c.frame = root.get<std::string>("frame");
  c.robot_urdf = root.get<std::string>("robot_urdf");
  c.lrf.robot_radius = root.get<double>("robot_radius");
  c.lrf.seed = root.get<unsigned long long>("seed");
  c.lrf.clock_start_ms = root.get<unsigned>("clock_start_ms");
  const ConfigNode s = root.child("sensor");
  c.lrf.sensor.model = s.get<std::string>("model");
  c.lrf.sensor.serial = s.get<std::string>("serial");
  c.lrf.sensor.dmin = s.get<int>("dmin");
  c.lrf.sensor.dmax = s.get<int>("dmax");
  c.lrf.sensor.ares = s.get<int>("ares");
  c.lrf.sensor.amin = s.get<int>("amin");
  c.lrf.sensor.amax = s.get<int>("amax");
  c.lrf.sensor.afrt = s.get<int>("afrt");
  c.lrf.sensor.scan_rpm = s.get<int>("scan_rpm");
  const ConfigNode n = root.child("noise");
  c.lrf.noise.range_sigma = n.get<double>("range_sigma");
  c.lrf.noise.mixed_pixel_probability = n.get<double>("mixed_pixel_probability");
  c.lrf.noise.beam_width = n.get<double>("beam_width_deg") * kPi / 180.0;
  c.lrf.noise.edge_threshold = n.get<double>("edge_threshold");
  c.lrf.noise.dropout_probability = n.get<double>("dropout_probability");
  for (const ConfigNode& w : root.children("room")) {
    c.lrf.room.walls.push_back(
        {Eigen::Vector2d(w.get<double>("ax"), w.get<double>("ay")),
         Eigen::Vector2d(w.get<double>("bx"), w.get<double>("by"))});
  }
  const ConfigNode l = root.child("legs");
  const std::string kind = l.get<std::string>("trajectory");
  c.legs.kind = kind == "none"     ? LegScript::Kind::kNone
                : kind == "static" ? LegScript::Kind::kStatic
                : kind == "sway"   ? LegScript::Kind::kSway
                                   : LegScript::Kind::kNone;
  if (kind != "none" && kind != "static" && kind != "sway") {
    ConfigValidator(root.source()).require(false, "legs.trajectory", kind, "none, static, sway");
  }
  c.legs.radius = l.get<double>("radius");
  c.legs.left = get_array<2>(l, "left");
  c.legs.right = get_array<2>(l, "right");
  c.legs.amplitude = get_array<2>(l, "amplitude");
  c.legs.period_s = l.get<double>("period_s");
  c.lrf.leg_radius = c.legs.radius;
  root.finish();
  return c;
}

void validate(const SimLrfFileConfig& c, const std::string& source) {
  const ConfigValidator v(source);
  v.require(!c.lrf.bind_address.empty(), "bind", c.lrf.bind_address, "an IPv4 address");
  v.in_range("port", c.lrf.port, 0, 65535);
  v.in_range("robot_radius", c.lrf.robot_radius, 0.0, 1.0);
  const SensorModel& s = c.lrf.sensor;
  v.in_range("sensor.dmin", s.dmin, 1, 1000);
  v.in_range("sensor.dmax", s.dmax, s.dmin + 1, 262143);
  v.in_range("sensor.ares", s.ares, 4, 9999);
  v.in_range("sensor.amin", s.amin, 0, s.ares);
  v.in_range("sensor.amax", s.amax, s.amin, std::min(s.ares, 1080 + s.amin));
  v.in_range("sensor.afrt", s.afrt, s.amin, s.amax);
  v.in_range("sensor.scan_rpm", s.scan_rpm, 60, 6000);
  v.require(!s.model.empty() && s.model.size() < 60, "sensor.model", s.model, "1..59 characters");
  v.non_negative("noise.range_sigma", c.lrf.noise.range_sigma);
  v.in_range("noise.mixed_pixel_probability", c.lrf.noise.mixed_pixel_probability, 0.0, 1.0);
  v.in_range("noise.beam_width_deg", c.lrf.noise.beam_width * 180.0 / kPi, 0.0, 5.0);
  v.non_negative("noise.edge_threshold", c.lrf.noise.edge_threshold);
  v.in_range("noise.dropout_probability", c.lrf.noise.dropout_probability, 0.0, 1.0);
  v.in_range("legs.radius", c.legs.radius, 0.01, 0.3);
  v.positive("legs.period_s", c.legs.period_s);
  for (double x : {c.legs.left[0], c.legs.left[1], c.legs.right[0], c.legs.right[1],
                   c.legs.amplitude[0], c.legs.amplitude[1]}) {
    v.finite("legs", x);
  }
}

SimLrfFileConfig load_sim_lrf_config(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  SimLrfFileConfig c = parse_sim_lrf_config(root);
  validate(c, path);
  return c;
}

Pose2D mount_pose_from_urdf(const std::string& urdf_path, const std::string& frame) {
  const RobotModel model = RobotModel::load(resolve(urdf_path));
  const auto id = model.frame_id(frame);
  if (!id) throw ConfigError("frame '" + frame + "' is not a link of " + model.source());
  if (!model.is_fixed_to_base(*id)) {
    throw ConfigError("frame '" + frame + "' is not rigidly fixed to base_link in " + model.source());
  }
  const Eigen::Isometry3d T = model.frame_in_base(*id, JointPositions{});
  const Eigen::Vector3d z = T.linear().col(2);
  if (z.z() < std::cos(2.0 * kPi / 180.0)) {
    throw ConfigError("frame '" + frame + "' is tilted by more than 2 deg; the scan plane must be level");
  }
  return {T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

}  // namespace dtr::sim_lrf
