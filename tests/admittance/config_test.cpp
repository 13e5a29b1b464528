// config/admittance.yaml and config/lesson.yaml load strictly; errors name the file, the key,
// the value and the allowed range; the core refuses a lesson the drives cannot dance.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dtr/common/config.hpp"
#include "test_support.hpp"

namespace dtr::admittance {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

TEST(AdmittanceConfig, DefaultsAreThePapersValues) {
  const auto s = testing::Setup::load();
  const AdmittanceConfig& c = s.cfg;
  EXPECT_EQ(c.mode, ControlMode::velocity);
  EXPECT_EQ(c.axes[kX].fd_min, -60.0);
  EXPECT_EQ(c.axes[kX].fd_max, 32.0);
  EXPECT_EQ(c.axes[kY].fd_min, -34.0);
  EXPECT_EQ(c.axes[kY].fd_max, 34.0);
  EXPECT_EQ(c.axes[kPhi].fd_min, -10.0);
  EXPECT_EQ(c.axes[kPhi].fd_max, 10.0);
  EXPECT_EQ(c.safety.hard_limit_factor, 1.25);
  EXPECT_EQ(AdmittanceConfig::load_file(testing::config_path("admittance.yaml")).wrench_sign,
            WrenchSign::partner_on_robot);  // dtr-ft-sensor's ATI convention
  EXPECT_EQ(c.stability.partner_mass_kg, 70.0);
  EXPECT_EQ(s.lesson.tempo_bars_per_min, 30.0);
  EXPECT_EQ(s.lesson.figures.size(), 6u);
  EXPECT_NO_THROW(c.validate_against(s.model, "admittance.yaml"));
  // Md from the URDF: the robot's mass on x and y.
  auto core = s.core();
  EXPECT_NEAR(core->md()[kX], s.model.total_mass(), 1e-9);
  EXPECT_NEAR(core->md()[kY], s.model.total_mass(), 1e-9);
  EXPECT_GT(core->md()[kPhi], 0.0);
}

// Issue 15 (docs/admittance.md "The wrench deadline"): a silent F/T sensor must stop the robot
// within the servo's command deadline, the detection part of every stop's budget
// (docs/fault-matrix.md); the shipped deadlines of the controller and of dtr-ft-sensor say so,
// and leave at least 10 samples so that one late datagram does not stop a lesson.
TEST(AdmittanceConfig, TheShippedWrenchDeadlinesAreWithinTheServosCommandDeadline) {
  const std::string dir = DTR_CONFIG_DIR;
  const AdmittanceConfig c = AdmittanceConfig::load_file(dir + "/admittance.yaml");
  const double command = dtr::ConfigNode::load_file(dir + "/joint_servo.yaml").child("commands").get<double>("timeout_s");
  EXPECT_LE(c.safety.wrench_timeout_s, command);
  EXPECT_GE(c.safety.wrench_timeout_s * c.rate_hz, 10.0);
  const dtr::ConfigNode ft = dtr::ConfigNode::load_file(dir + "/ft_sensor.yaml").child("sensor");
  EXPECT_LE(ft.get<double>("stream_timeout_s"), command);
  EXPECT_GE(ft.get<double>("stream_timeout_s") * ft.get<double>("rate_hz"), 10.0);
}

TEST(AdmittanceConfig, StrictKeysAndRanges) {
  const std::string dir = DTR_CONFIG_DIR;
  const std::string good = read(dir + "/admittance.yaml");
  // Relative paths in the file resolve against the file's directory: keep them absolute.
  auto with_paths = [&](std::string t) {
    t = replace(t, "urdf: robot.urdf", "urdf: " + dir + "/robot.urdf");
    t = replace(t, "figures: figures", "figures: " + dir + "/figures");
    t = replace(t, "lesson: lesson.yaml", "lesson: " + dir + "/lesson.yaml");
    return t;
  };
  EXPECT_NO_THROW(AdmittanceConfig::load_file(write_temp("ok.yaml", with_paths(good))));
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"rate_hz: 1000", "rate_hz: 1000\nextra_key: 1", "extra_key"},
      {"mode: velocity", "mode: position", "'mode'"},
      {"fd_mode: clamp", "fd_mode: limit", "fd_mode"},
      {"fd: [-60, 32]", "fd: [10, 32]", "axes.x.fd[0]"},
      {"kd_per_s: 100", "kd_per_s: -1", "gain_rate.kd_per_s"},
      {"hard_limit_factor: 1.25", "hard_limit_factor: 0.9", "safety.hard_limit_factor"},
      {"partner_mass_kg: 70", "partner_mass_kg: 0", "stability.partner_mass_kg"},
      {"forgetting: 0.995", "forgetting: 1.5", "stability.forgetting"},
      {"wrench_sign: partner_on_robot", "wrench_sign: up", "wrench_sign"},
  };
  for (const Case& c : cases) {
    const std::string path = write_temp("bad.yaml", replace(with_paths(good), c.from, c.to));
    try {
      AdmittanceConfig::load_file(path);
      ADD_FAILURE() << "accepted " << c.to;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(c.expect), std::string::npos) << m;
    }
  }
  // A missing key.
  const std::string missing = replace(with_paths(good), "  kf_per_s: 1.0            # 1/s\n", "");
  EXPECT_THROW(AdmittanceConfig::load_file(write_temp("missing.yaml", missing)), ConfigError);
}

TEST(AdmittanceConfig, StopRampMustFitTheDrives) {
  auto s = testing::Setup::load();
  s.cfg.axes[kY].stop_deceleration = 5.0;  // wheel_1 would need 10 x 5 rad/s^2 > 20
  try {
    s.cfg.validate_against(s.model, "admittance.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_1_joint"), std::string::npos) << e.what();
  }
}

TEST(LessonPlan, StrictAndNamesTheFigure) {
  const std::string good = read(std::string(DTR_CONFIG_DIR) + "/lesson.yaml");
  EXPECT_NO_THROW(LessonPlan::load_file(write_temp("lesson.yaml", good)));
  const std::string bad = replace(good, "cclf, cclb", "cclf, tango");
  try {
    LessonPlan::load_file(write_temp("lesson_bad.yaml", bad));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tango"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("figures[3]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LessonPlan::load_file(write_temp("l2.yaml", replace(good, "tempo_bars_per_min: 30",
                                                                   "tempo_bars_per_min: 90"))),
               ConfigError);
  EXPECT_THROW(LessonPlan::load_file(write_temp("l3.yaml", replace(good, "step_length: 1.0",
                                                                   "step_length: 3"))),
               ConfigError);
  const LessonPlan p = LessonPlan::load_file(write_temp("lesson.yaml", good));
  EXPECT_EQ(p.sequence().size(), p.figures.size() * p.repeat);
  const Axes k = p.k_s();
  EXPECT_EQ(k[kX], p.step_length);
  EXPECT_EQ(k[kAxisQ1], p.height);
  EXPECT_EQ(k[kPhi], 1.0);
}

TEST(AdmittanceCore, RefusesALessonTheDrivesCannotDance) {
  auto s = testing::Setup::load();
  s.lesson.tempo_bars_per_min = 40.0;  // accelerations x 1.78
  s.lesson.step_length = 1.2;
  try {
    s.core();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acceleration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("figure"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtr::admittance
