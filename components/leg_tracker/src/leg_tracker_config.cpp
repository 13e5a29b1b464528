#include "dtr/leg_tracker/leg_tracker_config.hpp"

#include <cmath>
#include <sstream>

#include "dtr/leg_tracker/polygon.hpp"

namespace dtr::leg_tracker {

LegTrackerConfig default_leg_tracker_config() {
  LegTrackerConfig c;
  c.dance_area = {{0.32, -1.0}, {1.6, -1.0}, {1.6, 1.0}, {0.32, 1.0}};
  return c;
}

LegTrackerConfig parse_leg_tracker_config(const ConfigNode& node) {
  LegTrackerConfig c;
  for (const ConfigNode& v : node.children("dance_area")) {
    c.dance_area.emplace_back(v.get<double>("x"), v.get<double>("y"));
  }
  const ConfigNode s = node.child("segmentation");
  c.segmentation.jump_distance = s.get<double>("jump_distance");
  c.segmentation.jump_angle_factor = s.get<double>("jump_angle_factor");
  c.segmentation.max_gap_points = s.get<int>("max_gap_points");
  c.segmentation.min_points = s.get<int>("min_points");
  c.segmentation.max_range = s.get<double>("max_range");
  const ConfigNode l = node.child("legs");
  c.legs.radius = l.get<double>("radius");
  c.legs.radius_sigma = l.get<double>("radius_sigma");
  c.legs.min_radius = l.get<double>("min_radius");
  c.legs.max_radius = l.get<double>("max_radius");
  c.legs.min_width = l.get<double>("min_width");
  c.legs.max_width = l.get<double>("max_width");
  c.legs.max_pair_width = l.get<double>("max_pair_width");
  c.legs.point_sigma = l.get<double>("point_sigma");
  c.legs.max_fit_rms = l.get<double>("max_fit_rms");
  c.legs.straight_ratio = l.get<double>("straight_ratio");
  c.legs.min_curvature_f = l.get<double>("min_curvature_f");
  c.legs.split_depth = l.get<double>("split_depth");
  const ConfigNode t = node.child("tracking");
  TrackingConfig& k = c.tracking;
  k.acceleration_sigma = t.get<double>("acceleration_sigma");
  k.acceleration_sigma_per_speed = t.get<double>("acceleration_sigma_per_speed");
  k.acceleration_sigma_max = t.get<double>("acceleration_sigma_max");
  k.maneuver_nis_span = t.get<double>("maneuver_nis_span");
  k.maneuver_gain = t.get<double>("maneuver_gain");
  k.velocity_jerk_sigma = t.get<double>("velocity_jerk_sigma");
  k.measurement_sigma = t.get<double>("measurement_sigma");
  k.fit_sigma = t.get<double>("fit_sigma");
  k.initial_velocity_sigma = t.get<double>("initial_velocity_sigma");
  k.gate_chi2 = t.get<double>("gate_chi2");
  k.gate_sigma_floor = t.get<double>("gate_sigma_floor");
  k.gate_distance = t.get<double>("gate_distance");
  k.guided_margin = t.get<double>("guided_margin");
  k.guided_min_points = t.get<int>("guided_min_points");
  k.guided_sigma = t.get<double>("guided_sigma");
  k.occluded_velocity_decay_s = t.get<double>("occluded_velocity_decay_s");
  k.max_occluded_s = t.get<double>("max_occluded_s");
  k.max_missing_s = t.get<double>("max_missing_s");
  k.max_position_sigma = t.get<double>("max_position_sigma");
  k.max_leg_separation = t.get<double>("max_leg_separation");
  k.init_min_separation = t.get<double>("init_min_separation");
  k.init_max_separation = t.get<double>("init_max_separation");
  const auto e = t.get_list<double>("expected_partner", 2);
  k.expected_partner = {e[0], e[1]};
  k.init_max_distance = t.get<double>("init_max_distance");
  k.initial_confidence = t.get<double>("initial_confidence");
  k.confidence_gain = t.get<double>("confidence_gain");
  k.occluded_decay_s = t.get<double>("occluded_decay_s");
  k.missing_decay_s = t.get<double>("missing_decay_s");
  k.max_scan_age_s = t.get<double>("max_scan_age_s");
  k.no_scan_timeout_s = t.get<double>("no_scan_timeout_s");
  k.max_dt_s = t.get<double>("max_dt_s");
  const std::string side = t.get<std::string>("left_leg_side");
  if (side != "negative_y" && side != "positive_y") {
    ConfigValidator(node.source())
        .require(false, node.path("tracking.left_leg_side"), side, "negative_y, positive_y");
  }
  k.left_negative_y = side == "negative_y";
  const ConfigNode o = node.child("odometry");
  OdometryConfig& od = c.odometry;
  od.enabled = o.get<bool>("enabled");
  od.max_age_s = o.get<double>("max_age_s");
  od.stance_sigma = o.get<double>("stance_sigma");
  od.swing_jerk_sigma = o.get<double>("swing_jerk_sigma");
  od.mean_stance_s = o.get<double>("mean_stance_s");
  od.mean_swing_s = o.get<double>("mean_swing_s");
  od.warmup_updates = o.get<int>("warmup_updates");
  const ConfigNode sm = node.child("smoother");
  c.smoother.lag_s = sm.get<double>("lag_s");
  const std::string frame = sm.get<std::string>("frame");
  if (frame != "base" && frame != "odometry" && frame != "both") {
    ConfigValidator(node.source()).require(false, node.path("smoother.frame"), frame, "base, odometry, both");
  }
  c.smoother.frame = frame == "odometry" ? SmootherFrame::kOdometry
                     : frame == "both"   ? SmootherFrame::kBoth
                                         : SmootherFrame::kBase;
  return c;
}

void validate(const LegTrackerConfig& c, const std::string& source) {
  const ConfigValidator v(source);
  std::ostringstream poly;
  for (const auto& p : c.dance_area) poly << "(" << p.x() << ", " << p.y() << ")";
  v.require(Polygon::is_simple(c.dance_area), "tracker.dance_area", poly.str(),
            "at least 3 finite vertices forming a simple polygon of non-zero area");
  const auto& s = c.segmentation;
  v.in_range("tracker.segmentation.jump_distance", s.jump_distance, 0.005, 0.5);
  v.in_range("tracker.segmentation.jump_angle_factor", s.jump_angle_factor, 0.0, 100.0);
  v.in_range("tracker.segmentation.max_gap_points", s.max_gap_points, 0, 20);
  v.in_range("tracker.segmentation.min_points", s.min_points, 3, 100);
  v.in_range("tracker.segmentation.max_range", s.max_range, 0.1, 30.0);
  const auto& l = c.legs;
  v.in_range("tracker.legs.radius", l.radius, 0.01, 0.2);
  v.in_range("tracker.legs.radius_sigma", l.radius_sigma, 1e-4, 0.2);
  v.in_range("tracker.legs.min_radius", l.min_radius, 0.0, l.radius);
  v.in_range("tracker.legs.max_radius", l.max_radius, l.radius, 0.5);
  v.in_range("tracker.legs.min_width", l.min_width, 0.0, l.max_width);
  v.in_range("tracker.legs.max_width", l.max_width, l.min_width, 1.0);
  v.in_range("tracker.legs.max_pair_width", l.max_pair_width, l.max_width, 2.0);
  v.in_range("tracker.legs.point_sigma", l.point_sigma, 1e-4, 0.2);
  v.in_range("tracker.legs.max_fit_rms", l.max_fit_rms, 1e-4, 0.2);
  v.in_range("tracker.legs.straight_ratio", l.straight_ratio, 0.0, 10.0);
  v.in_range("tracker.legs.min_curvature_f", l.min_curvature_f, 0.0, 1000.0);
  v.in_range("tracker.legs.split_depth", l.split_depth, 0.001, 0.5);
  const auto& k = c.tracking;
  v.in_range("tracker.tracking.acceleration_sigma", k.acceleration_sigma, 0.01, 1000.0);
  v.in_range("tracker.tracking.acceleration_sigma_per_speed", k.acceleration_sigma_per_speed, 0.0, 1000.0);
  if (k.acceleration_sigma_max != 0.0) {
    v.in_range("tracker.tracking.acceleration_sigma_max", k.acceleration_sigma_max, k.acceleration_sigma, 1000.0);
  }
  v.in_range("tracker.tracking.maneuver_nis_span", k.maneuver_nis_span, 0.1, 1000.0);
  v.in_range("tracker.tracking.maneuver_gain", k.maneuver_gain, 0.001, 1.0);
  if (k.velocity_jerk_sigma != 0.0) {
    v.in_range("tracker.tracking.velocity_jerk_sigma", k.velocity_jerk_sigma, 0.1, 1e5);
  }
  v.in_range("tracker.tracking.measurement_sigma", k.measurement_sigma, 1e-4, 0.5);
  v.in_range("tracker.tracking.fit_sigma", k.fit_sigma, 1e-4, 0.5);
  v.in_range("tracker.tracking.initial_velocity_sigma", k.initial_velocity_sigma, 0.01, 100.0);
  v.in_range("tracker.tracking.gate_chi2", k.gate_chi2, 1.0, 1000.0);
  v.in_range("tracker.tracking.gate_sigma_floor", k.gate_sigma_floor, 0.0, 1.0);
  v.in_range("tracker.tracking.gate_distance", k.gate_distance, 0.01, 5.0);
  v.in_range("tracker.tracking.guided_margin", k.guided_margin, 0.0, 0.5);
  v.in_range("tracker.tracking.guided_min_points", k.guided_min_points, 3, 1000);
  v.in_range("tracker.tracking.guided_sigma", k.guided_sigma, 1e-4, 0.5);
  v.in_range("tracker.tracking.occluded_velocity_decay_s", k.occluded_velocity_decay_s, 0.0, 100.0);
  v.in_range("tracker.tracking.max_occluded_s", k.max_occluded_s, 0.0, 60.0);
  v.in_range("tracker.tracking.max_missing_s", k.max_missing_s, 0.0, 60.0);
  v.in_range("tracker.tracking.max_position_sigma", k.max_position_sigma, 0.01, 10.0);
  v.in_range("tracker.tracking.max_leg_separation", k.max_leg_separation, 0.05, 5.0);
  v.in_range("tracker.tracking.init_min_separation", k.init_min_separation, 0.0, k.init_max_separation);
  v.in_range("tracker.tracking.init_max_separation", k.init_max_separation, k.init_min_separation,
             k.max_leg_separation);
  v.finite("tracker.tracking.expected_partner[0]", k.expected_partner.x());
  v.finite("tracker.tracking.expected_partner[1]", k.expected_partner.y());
  v.in_range("tracker.tracking.init_max_distance", k.init_max_distance, 0.0, 10.0);
  v.in_interval("tracker.tracking.initial_confidence", k.initial_confidence, 0.0, true, 1.0, false);
  v.in_interval("tracker.tracking.confidence_gain", k.confidence_gain, 0.0, true, 1.0, false);
  v.positive("tracker.tracking.occluded_decay_s", k.occluded_decay_s);
  v.positive("tracker.tracking.missing_decay_s", k.missing_decay_s);
  v.in_range("tracker.tracking.max_scan_age_s", k.max_scan_age_s, 0.0, 10.0);
  v.in_range("tracker.tracking.no_scan_timeout_s", k.no_scan_timeout_s, 0.0, 60.0);
  v.in_interval("tracker.tracking.max_dt_s", k.max_dt_s, 0.0, true, 10.0, false);
  const auto& o = c.odometry;
  v.in_interval("tracker.odometry.max_age_s", o.max_age_s, 0.0, true, 1.0, false);
  v.in_range("tracker.odometry.stance_sigma", o.stance_sigma, 1e-4, 1.0);
  v.in_range("tracker.odometry.swing_jerk_sigma", o.swing_jerk_sigma, 0.1, 1e5);
  v.in_range("tracker.odometry.mean_stance_s", o.mean_stance_s, 0.01, 100.0);
  v.in_range("tracker.odometry.mean_swing_s", o.mean_swing_s, 0.01, 100.0);
  v.in_range("tracker.odometry.warmup_updates", o.warmup_updates, 0, 1000);
  v.in_range("tracker.smoother.lag_s", c.smoother.lag_s, 0.0, 0.1);
}

}  // namespace dtr::leg_tracker
