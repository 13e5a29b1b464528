// config/leg_tracker.yaml: strict loading, validation messages naming file, key and value,
// the --lrf argument, and the defaults in the structs matching the file.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <fstream>
#include <sstream>
#include <string>

#include "dtr/leg_tracker/node_config.hpp"

namespace dtr::leg_tracker {
namespace {

using ::testing::HasSubstr;

std::string file_text() {
  std::ifstream in(std::string(DTR_CONFIG_DIR) + "/leg_tracker.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = file_text();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

NodeConfig parse(const std::string& text) {
  NodeConfig c = parse_node_config(ConfigNode::from_string(text, "<test>"));
  validate(c, "<test>");
  return c;
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LegTrackerConfig, TheFileLoads) {
  const NodeConfig c = load_node_config(std::string(DTR_CONFIG_DIR) + "/leg_tracker.yaml");
  ASSERT_EQ(c.lrfs.size(), 2u);
  EXPECT_EQ(c.lrfs[0].frame, "lrf_left_link");
  EXPECT_EQ(c.lrfs[1].frame, "lrf_right_link");
  EXPECT_EQ(c.lrfs[0].host, "127.0.0.1");
  EXPECT_EQ(c.driver.expected_steps, 1081);
  EXPECT_EQ(c.tracker.dance_area.size(), 4u);
}

TEST(LegTrackerConfig, TheStructDefaultsAreTheFilesValues) {
  const LegTrackerConfig f = parse(file_text()).tracker;
  const LegTrackerConfig d = default_leg_tracker_config();
  ASSERT_EQ(f.dance_area.size(), d.dance_area.size());
  for (std::size_t i = 0; i < f.dance_area.size(); ++i) EXPECT_EQ(f.dance_area[i], d.dance_area[i]);
#define SAME(field) EXPECT_EQ(f.field, d.field) << #field
  SAME(segmentation.jump_distance); SAME(segmentation.jump_angle_factor);
  SAME(segmentation.max_gap_points); SAME(segmentation.min_points); SAME(segmentation.max_range);
  SAME(legs.radius); SAME(legs.radius_sigma); SAME(legs.min_radius); SAME(legs.max_radius);
  SAME(legs.min_width); SAME(legs.max_width); SAME(legs.max_pair_width); SAME(legs.point_sigma);
  SAME(legs.max_fit_rms); SAME(legs.straight_ratio); SAME(legs.min_curvature_f); SAME(legs.split_depth);
  SAME(tracking.acceleration_sigma); SAME(tracking.acceleration_sigma_per_speed);
  SAME(tracking.acceleration_sigma_max); SAME(tracking.maneuver_nis_span); SAME(tracking.maneuver_gain);
  SAME(tracking.velocity_jerk_sigma);
  SAME(tracking.measurement_sigma); SAME(tracking.fit_sigma); SAME(tracking.initial_velocity_sigma);
  SAME(tracking.gate_chi2); SAME(tracking.gate_sigma_floor); SAME(tracking.gate_distance);
  SAME(tracking.guided_margin); SAME(tracking.guided_min_points); SAME(tracking.guided_sigma);
  SAME(tracking.occluded_velocity_decay_s); SAME(tracking.max_occluded_s);
  SAME(tracking.max_missing_s); SAME(tracking.max_position_sigma); SAME(tracking.max_leg_separation);
  SAME(tracking.init_min_separation); SAME(tracking.init_max_separation);
  SAME(tracking.expected_partner); SAME(tracking.init_max_distance);
  SAME(tracking.initial_confidence); SAME(tracking.confidence_gain); SAME(tracking.occluded_decay_s);
  SAME(tracking.missing_decay_s); SAME(tracking.max_scan_age_s); SAME(tracking.no_scan_timeout_s);
  SAME(tracking.max_dt_s); SAME(tracking.left_negative_y);
  SAME(odometry.enabled); SAME(odometry.max_age_s); SAME(odometry.stance_sigma);
  SAME(odometry.swing_jerk_sigma); SAME(odometry.mean_stance_s); SAME(odometry.mean_swing_s);
  SAME(odometry.warmup_updates);
  SAME(smoother.lag_s); SAME(smoother.frame);
#undef SAME
}

TEST(LegTrackerConfig, UnknownAndMissingKeysAreErrors) {
  EXPECT_THAT(error_of(replaced("rate_hz: 40", "rate_hz: 40\nrate_hertz: 40")),
              HasSubstr("'rate_hertz' is unknown"));
  EXPECT_THAT(error_of(replaced("    min_points: 4\n", "")),
              HasSubstr("key 'tracker.segmentation.min_points' is missing"));
  EXPECT_THAT(error_of(replaced("    split_depth: 0.025", "    split_depth: 0.025\n    split: 1")),
              HasSubstr("'tracker.legs.split' is unknown"));
}

TEST(LegTrackerConfig, ValuesOutOfRangeNameKeyValueAndRange) {
  const std::string e = error_of(replaced("    radius: 0.05 ", "    radius: 0.5 "));
  EXPECT_THAT(e, HasSubstr("<test>"));
  EXPECT_THAT(e, HasSubstr("tracker.legs.radius"));
  EXPECT_THAT(e, HasSubstr("0.5"));
  EXPECT_THAT(error_of(replaced("port: 10941}", "port: 0}")), HasSubstr("lrfs[1].port"));
  EXPECT_THAT(error_of(replaced("    - {x: 1.60, y: 1.0}\n", "    - {x: 0.32, y: -1.0}\n")),
              HasSubstr("tracker.dance_area"));
  EXPECT_THAT(error_of(replaced("frame: lrf_right_link", "frame: lrf_left_link")),
              HasSubstr("each frame once"));
  EXPECT_THAT(error_of(replaced("left_leg_side: negative_y", "left_leg_side: left")),
              HasSubstr("negative_y, positive_y"));
  EXPECT_THAT(error_of(replaced("reconnect_max_s: 2.0", "reconnect_max_s: 0.01")),
              HasSubstr("driver.reconnect_max_s"));
  const std::string o = error_of(replaced("    max_age_s: 0.1 ", "    max_age_s: 5 "));
  EXPECT_THAT(o, HasSubstr("tracker.odometry.max_age_s"));
  EXPECT_THAT(o, HasSubstr("5"));
  EXPECT_THAT(error_of(replaced("mean_swing_s: 0.3 ", "mean_swing_s: 0 ")),
              HasSubstr("tracker.odometry.mean_swing_s"));
  EXPECT_THAT(error_of(replaced("    enabled: true\n", "")),
              HasSubstr("key 'tracker.odometry.enabled' is missing"));
  const std::string l = error_of(replaced("    lag_s: 0.05 ", "    lag_s: 0.25 "));
  EXPECT_THAT(l, HasSubstr("tracker.smoother.lag_s"));
  EXPECT_THAT(l, HasSubstr("0.25"));
  EXPECT_THAT(l, HasSubstr("0.1"));
  EXPECT_THAT(error_of(replaced("    lag_s: 0.05 ", "    lag_s: -0.025 ")),
              HasSubstr("tracker.smoother.lag_s"));
  EXPECT_THAT(error_of(replaced("  smoother:\n", "  smoother:\n    lag: 1\n")),
              HasSubstr("'tracker.smoother.lag' is unknown"));
  EXPECT_THAT(error_of(replaced("  smoother:\n    lag_s:", "  smoother:\n    lags:")),
              HasSubstr("tracker.smoother.lag"));
  EXPECT_THAT(error_of(replaced("    frame: both ", "    frame: world ")),
              HasSubstr("base, odometry, both"));
  EXPECT_THAT(error_of(replaced("    frame: both ", "    frame: world ")),
              HasSubstr("tracker.smoother.frame"));
}

TEST(LegTrackerConfig, LrfArguments) {
  LrfEndpoint e = parse_lrf_argument("lrf_left_link=192.168.0.10");
  EXPECT_EQ(e.frame, "lrf_left_link");
  EXPECT_EQ(e.host, "192.168.0.10");
  EXPECT_EQ(e.port, 10940);
  e = parse_lrf_argument("lrf_right_link=127.0.0.1:20941");
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 20941);
  e = parse_lrf_argument("x=sensor.local:1");
  EXPECT_EQ(e.host, "sensor.local");
  EXPECT_EQ(e.port, 1);
  for (const char* bad : {"lrf_left_link", "=127.0.0.1", "lrf_left_link=", "a=b:", "a=b:70000",
                          "a=b:12x", "a=:10940"}) {
    EXPECT_THROW(parse_lrf_argument(bad), ConfigError) << bad;
  }
  try {
    parse_lrf_argument("a=b:70000");
  } catch (const ConfigError& err) {
    EXPECT_THAT(err.what(), HasSubstr("NAME=HOST[:PORT]"));
  }
}

}  // namespace
}  // namespace dtr::leg_tracker
