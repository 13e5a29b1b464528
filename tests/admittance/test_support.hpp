#pragma once
// Shared helpers of the admittance tests: the default configuration, model, figures and
// lesson from config/, fresh inputs, and a simple robot (drives track their velocity targets
// through a first-order lag; the base pose integrates the wheel twist).
#include <array>
#include <memory>
#include <string>

#include "dtr/admittance/admittance_config.hpp"
#include "dtr/admittance/admittance_core.hpp"
#include "dtr/admittance/core_io.hpp"
#include "dtr/admittance/lesson_plan.hpp"
#include "dtr/admittance/odometry.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/figure_db/figure_database.hpp"

namespace dtr::admittance::testing {

inline std::string config_path(const std::string& name) {
  return std::string(DTR_CONFIG_DIR) + "/" + name;
}

struct Setup {
  AdmittanceConfig cfg;
  RobotModel model;
  figure_db::FigureDatabase figures;
  LessonPlan lesson;

  static Setup load() {
    AdmittanceConfig cfg = AdmittanceConfig::load_file(config_path("admittance.yaml"));
    // The tests give the wrench as Fi (the robot on the partner); the shipped sign (the
    // ATI convention of dtr-ft-sensor) is tested on its own (config_test, stop_test).
    cfg.wrench_sign = WrenchSign::robot_on_partner;
    RobotModel model = RobotModel::load(cfg.urdf);
    figure_db::FigureDatabase figures = figure_db::FigureDatabase::load_directory(cfg.figures_dir);
    LessonPlan lesson = LessonPlan::load_file(cfg.lesson);
    return Setup{std::move(cfg), std::move(model), std::move(figures), std::move(lesson)};
  }
  std::unique_ptr<AdmittanceCore> core() const {
    return std::make_unique<AdmittanceCore>(cfg, model, figures, lesson);
  }
};

constexpr std::int64_t kMs = 1'000'000;

// The robot seen by the controller: drive velocities follow the targets with a lag.
class RobotSim {
 public:
  explicit RobotSim(const RobotModel& model, double tau = 0.0)
      : kin_(model), tau_(tau), ft_(*model.frame_id("ft_sensor_link")) {}

  void step(double dt, const Axes& drive_target) {
    for (std::size_t i = 0; i < kAxes; ++i) {
      const double a = tau_ > 0.0 ? std::min(1.0, dt / tau_) : 1.0;
      vel_[i] += a * (drive_target[i] - vel_[i]);
      pos_[i] += vel_[i] * dt;
    }
    const Axes twist = kin_.from_drives(vel_);
    pose_ = Se2Integrator::integrate(pose_, twist[0], twist[1], twist[2], dt);
  }
  // Fresh joint state at t.
  void fill(JointInput& j, std::int64_t t) const {
    j.present = true;
    j.rejected = false;
    j.stamp_ns = t;
    j.position = pos_;
    j.velocity = vel_;
    j.drive_state.fill(msg::DRIVE_OPERATION_ENABLED);
  }
  const std::array<double, 3>& pose() const { return pose_; }
  const Axes& drive_velocity() const { return vel_; }
  Axes twist() const { return kin_.from_drives(vel_); }
  std::size_t ft_frame() const { return ft_; }

 private:
  MotionKinematics kin_;
  double tau_;
  std::size_t ft_;
  Axes pos_{};
  Axes vel_{};
  std::array<double, 3> pose_{0.0, 0.0, 0.0};
};

// A fresh wrench at t with the given sensor-frame numbers.
inline void fill_wrench(WrenchInput& w, std::int64_t t, std::size_t frame,
                        const std::array<double, 3>& f = {0, 0, 0},
                        const std::array<double, 3>& m = {0, 0, 0}) {
  w.present = true;
  w.rejected = false;
  w.stamp_ns = t;
  w.frame = frame;
  w.force = f;
  w.torque = m;
  w.fault = false;
  w.status = 0;
}

inline StopInput stop_input(const char* source, msg::StopCommand command, msg::StopReason reason,
                            const char* detail = "") {
  StopInput s;
  std::snprintf(s.source.data(), s.source.size(), "%s", source);
  s.command = command;
  s.reason = reason;
  std::snprintf(s.detail.data(), s.detail.size(), "%s", detail);
  return s;
}

}  // namespace dtr::admittance::testing
