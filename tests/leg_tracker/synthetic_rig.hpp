#pragma once
// Test support: the robot's two UST-10LX (mount poses from config/robot.urdf), ray-cast by
// dtr::sim_lrf with chosen noise, turned into the tracker core's ScanInputs. The robot
// stands at the world origin (world = base frame); the sensors are unsynchronised like the
// real ones (the right one 11 ms behind). set_base() makes the robot move: the legs are then
// given in the world and each ray cast from the base's pose at its own time.
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dtr/leg_tracker/leg_tracker.hpp"
#include "dtr/sim_lrf/scan_synthesizer.hpp"
#include "dtr/sim_lrf/sim_lrf_config.hpp"

namespace dtr::leg_tracker::testing {

class SyntheticRig {
 public:
  // `frames`: which lasers (URDF frames) the rig has, in sensor index order.
  explicit SyntheticRig(sim_lrf::NoiseModel noise,
                        std::vector<std::string> frames = {"lrf_left_link", "lrf_right_link"},
                        std::uint64_t seed = 1) {
    const std::string urdf = std::string(DTR_CONFIG_DIR) + "/robot.urdf";
    for (std::size_t i = 0; i < frames.size(); ++i) {
      Laser l;
      l.frame = frames[i];
      l.mount = sim_lrf::mount_pose_from_urdf(urdf, frames[i]);
      l.phase_s = 0.011 * static_cast<double>(i);
      l.synth = std::make_unique<sim_lrf::ScanSynthesizer>(model_, noise, seed * 31 + i);
      l.mm.resize(static_cast<std::size_t>(model_.steps()));
      l.hits.resize(l.mm.size());
      l.ranges.resize(l.mm.size());
      lasers_.push_back(std::move(l));
    }
  }

  std::vector<MountPose> mounts() const {
    std::vector<MountPose> m;
    for (const Laser& l : lasers_) m.push_back({l.mount.x, l.mount.y, l.mount.yaw});
    return m;
  }

  // Scans of period k: each laser's step 0 at k T + its phase; `legs(t)` gives the legs at
  // time t (world = base frame). Returns the tracker's output after one step with all scans.
  using Legs = std::function<sim_lrf::LegPair(double t)>;
  using Base = std::function<sim_lrf::Pose2D(double t)>;
  void set_base(Base base) { base_ = std::move(base); }
  // The odometry given to each step (from the step's time, ns); none when not set.
  using Odometry = std::function<BaseTwist(std::int64_t step_ns)>;
  void set_odometry(Odometry odometry) { odometry_ = std::move(odometry); }
  const LegTrackerOutput& step(LegTracker& tracker, std::size_t k, const Legs& legs,
                               const sim_lrf::Scene& scene = {}) {
    inputs_.clear();
    std::int64_t time_ns = 0;
    const double T = model_.scan_period_s(), dt = model_.step_time_s();
    for (std::size_t i = 0; i < lasers_.size(); ++i) {
      Laser& l = lasers_[i];
      const double t0 = static_cast<double>(k) * T + l.phase_s;
      l.synth->synthesize_timed(scene, [&](int step, sim_lrf::Pose2D& pose, sim_lrf::LegPair& p) {
        pose = base_ ? base_(t0 + step * dt).compose(l.mount) : l.mount;
        p = legs(t0 + step * dt);
      }, l.mm.data(), l.hits.data());
      l.left_rays = l.right_rays = 0;
      for (std::size_t j = 0; j < l.mm.size(); ++j) {
        const std::uint32_t v = l.mm[j];
        l.ranges[j] = (v < 20u || v > 30000u) ? std::numeric_limits<float>::quiet_NaN()
                                              : static_cast<float>(v) * 1e-3f;
        l.left_rays += l.hits[j] == sim_lrf::kHitLeftLeg;
        l.right_rays += l.hits[j] == sim_lrf::kHitRightLeg;
      }
      ScanInput in;
      in.sensor = i;
      in.stamp_ns = static_cast<std::int64_t>(std::llround(t0 * 1e9));
      in.angle_min = model_.angle(model_.amin);
      in.angle_increment = model_.angle(model_.amin + 1) - in.angle_min;
      in.time_increment_s = dt;
      in.range_min = 0.02;
      in.range_max = 30.0;
      in.ranges = l.ranges.data();
      in.count = l.ranges.size();
      inputs_.push_back(in);
      time_ns = std::max(time_ns, scan_mid_time_ns(in));
    }
    if (!odometry_) return tracker.step(time_ns, inputs_.data(), inputs_.size());
    const BaseTwist odom = odometry_(time_ns);
    return tracker.step(time_ns, inputs_.data(), inputs_.size(), &odom);
  }

  // Rays that hit each leg in the last step, summed over the lasers.
  int left_rays() const {
    int n = 0;
    for (const Laser& l : lasers_) n += l.left_rays;
    return n;
  }
  int right_rays() const {
    int n = 0;
    for (const Laser& l : lasers_) n += l.right_rays;
    return n;
  }
  const std::vector<ScanInput>& inputs() const { return inputs_; }
  double period_s() const { return model_.scan_period_s(); }

 private:
  struct Laser {
    std::string frame;
    sim_lrf::Pose2D mount;
    double phase_s = 0.0;
    std::unique_ptr<sim_lrf::ScanSynthesizer> synth;
    std::vector<std::uint32_t> mm;
    std::vector<signed char> hits;
    std::vector<float> ranges;
    int left_rays = 0, right_rays = 0;
  };
  sim_lrf::SensorModel model_;
  std::vector<Laser> lasers_;
  std::vector<ScanInput> inputs_;
  Base base_;
  Odometry odometry_;
};

inline sim_lrf::NoiseModel noiseless() {
  sim_lrf::NoiseModel n;
  n.range_sigma = 0.0;
  n.mixed_pixel_probability = 0.0;
  return n;
}

inline sim_lrf::NoiseModel ust_noise(double sigma = 0.01) {
  sim_lrf::NoiseModel n;
  n.range_sigma = sigma;
  n.mixed_pixel_probability = 0.5;
  return n;
}

inline sim_lrf::LegPair legs_at(Eigen::Vector2d left, Eigen::Vector2d right, double radius = 0.05) {
  sim_lrf::LegPair p;
  p.left = left;
  p.right = right;
  p.radius = radius;
  return p;
}

}  // namespace dtr::leg_tracker::testing
