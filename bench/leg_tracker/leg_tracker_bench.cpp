// Leg tracker benchmark: a lesson of the six Waltz figures (forward, backward and the four
// close changes, `--repeats` rounds) walked by a follower in front of the robot
// (dtr::sim_lrf::WaltzGait), seen by the two UST-10LX of config/robot.urdf
// (lrf_left_link, lrf_right_link), each step of each scan ray-cast at its own time with range
// noise and mixed pixels, the two sensors unsynchronised. The tracker core runs on the scans
// exactly as dtr-leg-tracker runs it (a step when both sensors have delivered); its output
// is compared with the gait's ground truth at the output's time stamp.
//
// Prints: processing time per pair of 1081-point scans (median, p99, max), leg position
// and velocity RMSE (all frames, frames with the leg seen, frames predicted), identity
// swaps, time the legs are occluded in the ground truth and the time lost, per figure type.
//   bench_leg_tracker [--repeats 10] [--noise 0.01] [--mixed-pixels 0.5] [--seed 1]
//                     [--lasers both|left|right] [--config FILE] [--csv FILE]
//                     [--odometry on|off] [--odom-rate 100] [--odom-latency 0.01]
//                     [--odom-wheel-noise 0.05] [--odom-wheel-scale 0.02] [--base-yaw-deg 0]
//                     [--lag S]
//
// Fixed-lag smoother (tracker.smoother.lag_s, or --lag): the output is the estimate of an
// earlier step, stamped with that step's time; the truth is taken at the output's stamp, and
// the rays on each leg (occlusion statistics) are those of the scans of the step it is for.
//
// Odometry: the tracker is given the base's twist as dtr-leg-tracker computes it from
// dtr/joints/state: the gait's true base twist (base frame) turned into the three wheel
// speeds (RobotModel::base_to_wheels() of config/robot.urdf), each wheel's speed read with a
// scale error (wheel radius / slip, drawn once per wheel, sd --odom-wheel-scale) and white
// noise (--odom-wheel-noise rad/s), back through wheels_to_base(); the newest joint state at
// --odom-rate Hz, --odom-latency s before the step. A second tracker on the same scans
// without odometry gives the figures of the fallback (the base-frame filters) in the same run.
// The reference velocity in the base frame: v_b = R^T (v_leg - v_base) - omega x r_b with
// r_b = R^T (p_leg - p_base) (with the gait's base yaw 0, as by default, v_leg - v_base).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "dtr/common/config.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/leg_tracker/leg_tracker.hpp"
#include "dtr/leg_tracker/node_config.hpp"
#include "dtr/sim_lrf/scan_synthesizer.hpp"
#include "dtr/sim_lrf/sim_lrf_config.hpp"
#include "dtr/sim_lrf/waltz_gait.hpp"

namespace lt = dtr::leg_tracker;
namespace sl = dtr::sim_lrf;

namespace {

struct Sensor {
  std::string frame;
  sl::Pose2D mount;
  double phase_s;  // step 0 of scan k at k T + phase
  std::unique_ptr<sl::ScanSynthesizer> synth;
  std::vector<std::uint32_t> mm;
  std::vector<signed char> hits;
  std::vector<float> ranges;
  lt::ScanInput input;
  int left_hits = 0, right_hits = 0;
};

struct Errors {
  double pos_sq = 0, vel_sq = 0;
  std::size_t n = 0;
  void add(double p2, double v2) {
    pos_sq += p2;
    vel_sq += v2;
    ++n;
  }
  double pos_rmse() const { return n ? std::sqrt(pos_sq / n) : 0.0; }
  double vel_rmse() const { return n ? std::sqrt(vel_sq / n) : 0.0; }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Leg tracker benchmark: a six-figure Waltz lesson against ground truth", "bench_leg_tracker"};
  std::size_t repeats = 10;
  double noise = 0.01;
  double mixed = 0.5;
  unsigned long long seed = 1;
  std::string csv;
  std::string lasers = "both";
  std::string config = std::string(DTR_CONFIG_DIR) + "/leg_tracker.yaml";
  app.add_option("--repeats", repeats, "Rounds of the six figures")->capture_default_str();
  app.add_option("--noise", noise, "Range noise sigma (m)")->capture_default_str();
  app.add_option("--mixed-pixels", mixed, "Probability of a mixed pixel at an edge")->capture_default_str();
  app.add_option("--seed", seed, "Noise seed")->capture_default_str();
  app.add_option("--config", config, "Tracker configuration")->capture_default_str();
  app.add_option("--csv", csv, "Write per-frame truth and estimates here");
  app.add_option("--lasers", lasers, "Which lasers the tracker uses: both, left, right")
      ->check(CLI::IsMember({"both", "left", "right"}))
      ->capture_default_str();
  std::string odometry = "on";
  double odom_rate = 100.0, odom_latency = 0.01, odom_wheel_noise = 0.05, odom_wheel_scale = 0.02;
  double base_yaw_deg = 0.0;
  double lag = -1.0;
  app.add_option("--odometry", odometry, "Give the tracker the base's odometry: on, off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--odom-rate", odom_rate, "Joint state rate (Hz)")->capture_default_str();
  app.add_option("--odom-latency", odom_latency, "Age of the newest joint state at a step (s)")
      ->capture_default_str();
  app.add_option("--odom-wheel-noise", odom_wheel_noise, "Wheel speed noise sigma (rad/s)")
      ->capture_default_str();
  app.add_option("--odom-wheel-scale", odom_wheel_scale,
                 "Wheel speed scale error sigma (drawn once per wheel)")->capture_default_str();
  app.add_option("--base-yaw-deg", base_yaw_deg,
                 "The base turns A sin(2 pi t / 4 s) (deg; 0: never, the default gait)")
      ->capture_default_str();
  app.add_option("--lag", lag, "Fixed-lag smoother lag (s; default: the configuration's smoother.lag_s)");
  CLI11_PARSE(app, argc, argv);

  lt::NodeConfig node = lt::load_node_config(config);
  if (lag >= 0.0) {
    node.tracker.smoother.lag_s = lag;
    lt::validate(node.tracker, "--lag");
  }
  const std::string urdf = std::string(DTR_CONFIG_DIR) + "/robot.urdf";
  sl::SensorModel model;
  sl::NoiseModel nm;
  nm.range_sigma = noise;
  nm.mixed_pixel_probability = mixed;
  std::vector<Sensor> sensors;
  const char* frames[] = {"lrf_left_link", "lrf_right_link"};
  for (int i = 0; i < 2; ++i) {
    Sensor s;
    s.frame = frames[i];
    s.mount = sl::mount_pose_from_urdf(urdf, s.frame);
    s.phase_s = i == 0 ? 0.0 : 0.011;  // unsynchronised
    s.synth = std::make_unique<sl::ScanSynthesizer>(model, nm, seed * 7919 + static_cast<unsigned>(i));
    s.mm.resize(static_cast<std::size_t>(model.steps()));
    s.hits.resize(s.mm.size());
    s.ranges.resize(s.mm.size());
    sensors.push_back(std::move(s));
  }
  std::vector<lt::MountPose> mounts;
  for (const Sensor& s : sensors) mounts.push_back({s.mount.x, s.mount.y, s.mount.yaw});
  lt::LegTracker tracker(node.tracker, mounts, 1081);
  // The same scans without odometry: the fallback's figures (not timed).
  lt::LegTracker fallback(node.tracker, mounts, 1081);
  const dtr::RobotModel robot = dtr::RobotModel::load(urdf);
  std::mt19937_64 odom_rng(seed * 104729 + 17);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d wheel_scale;
  for (int i = 0; i < 3; ++i) wheel_scale[i] = 1.0 + odom_wheel_scale * gauss(odom_rng);
  Errors fb_all, fb_phase[2];
  std::size_t fb_swaps = 0;
  bool fb_swapped = false;
  int fb_swap_run = 0;
  // Baseline in the same run: only projecting the scans into the base frame and the dance
  // area (the least any tracker of these scans does), timed the same way.
  lt::ScanProjector projector(mounts, lt::Polygon(node.tracker.dance_area),
                              node.tracker.segmentation.max_range, 1081);
  std::vector<lt::ScanPoint> projected(2 * 1081);
  std::vector<double> baseline_cpu_us;
  std::size_t baseline_points = 0;

  sl::WaltzGaitParams gp;
  gp.base_yaw_amplitude = base_yaw_deg * 3.14159265358979323846 / 180.0;
  const sl::WaltzGait gait(gp, sl::WaltzGait::six_figure_lesson(repeats));
  sl::Scene room;
  const Eigen::Vector2d a(-4, -4), b(4, -4), c(4, 4), d(-4, 4);
  room.walls = {{a, b}, {b, c}, {c, d}, {d, a}};
  sl::LegPair legs_proto;
  legs_proto.radius = gp.leg_radius;

  const double T = model.scan_period_s(), dt_step = model.step_time_s();
  const double sweep = (model.amax - model.amin) * dt_step;
  const double duration = gait.duration_s();
  std::vector<double> step_us, step_cpu_us;
  struct DetStat {
    double n = 0, radial = 0, radial2 = 0, tang2 = 0, sigma2 = 0;
  } det[2];
  std::size_t max_segments = 0, max_candidates = 0, sum_candidates = 0, max_points = 0;
  Errors all, seen, predicted, partner;
  // Velocity error split: the foot standing / swinging (world), by leg, seen by both lasers
  // or hidden from one.
  Errors by_phase[2], by_leg[2], by_view[2];
  std::map<std::string, Errors> per_figure;
  std::size_t frames_total = 0, swaps = 0, swapped_frames = 0, lost_frames = 0;
  std::size_t occluded_frames[2] = {0, 0}, occluded_lost[2] = {0, 0}, occluded_seen[2] = {0, 0};
  std::size_t predicted_frames = 0;
  std::size_t half_occluded_frames[2] = {0, 0};
  bool swapped = false;
  int swap_run = 0;
  double conf_sum = 0.0, conf_min = 1.0;
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "t,figure,true_lx,true_ly,true_rx,true_ry,lx,ly,rx,ry,true_lvx,true_lvy,true_rvx,true_rvy,"
           "lvx,lvy,rvx,rvy,left_state,right_state,confidence,left_rays,right_rays\n";
  }
  const double warmup = 1.0;
  // Per step: the filtered output's stamp and the rays on each leg in its scans (the
  // smoothed output is for an earlier step: its occlusion statistics are that step's).
  struct StepRays {
    std::int64_t stamp_ns;
    int left_hits[2], right_hits[2];
  };
  std::vector<StepRays> step_rays;
  double lag_sum = 0.0;
  std::size_t lag_n = 0;
  // Scans of the right sensor (later phase) trigger steps: both have delivered by then.
  for (std::size_t k = 0;; ++k) {
    const double t0_right = k * T + sensors[1].phase_s;
    if (t0_right + sweep > duration) break;
    for (Sensor& s : sensors) {
      const double t0 = k * T + s.phase_s;
      s.synth->synthesize_timed(room, [&](int i, sl::Pose2D& pose, sl::LegPair& legs) {
        const sl::GaitSample g = gait.at(t0 + i * dt_step);
        pose = g.base.compose(s.mount);
        legs = legs_proto;
        legs.left = g.left;
        legs.right = g.right;
      }, s.mm.data(), s.hits.data());
      s.left_hits = s.right_hits = 0;
      for (std::size_t i = 0; i < s.mm.size(); ++i) {
        const std::uint32_t v = s.mm[i];
        s.ranges[i] = (v < static_cast<std::uint32_t>(model.dmin) || v > static_cast<std::uint32_t>(model.dmax))
                          ? std::numeric_limits<float>::quiet_NaN()
                          : static_cast<float>(v) * 1e-3f;
        s.left_hits += s.hits[i] == sl::kHitLeftLeg;
        s.right_hits += s.hits[i] == sl::kHitRightLeg;
      }
      s.input.sensor = static_cast<std::size_t>(&s - sensors.data());
      s.input.stamp_ns = static_cast<std::int64_t>(std::llround(t0 * 1e9));
      s.input.angle_min = model.angle(model.amin);
      s.input.angle_increment = model.angle(model.amin + 1) - model.angle(model.amin);
      s.input.time_increment_s = dt_step;
      s.input.range_min = model.dmin * 1e-3;
      s.input.range_max = model.dmax * 1e-3;
      s.input.ranges = s.ranges.data();
      s.input.count = s.ranges.size();
    }
    lt::ScanInput inputs[2] = {sensors[0].input, sensors[1].input};
    std::size_t n_inputs = 2;
    if (lasers == "right") inputs[0] = inputs[1];
    if (lasers != "both") n_inputs = 1;
    // As dtr-leg-tracker does: the newest scan's middle step (the tracker stamps its output
    // at the last measurement when that is later).
    std::int64_t time_ns = 0;
    for (std::size_t i = 0; i < n_inputs; ++i) time_ns = std::max(time_ns, lt::scan_mid_time_ns(inputs[i]));
    // The newest joint state: measured at a multiple of the joint state period, odom_latency
    // before the step.
    lt::BaseTwist twist;
    {
      const double ts = std::floor((static_cast<double>(time_ns) * 1e-9 - odom_latency) * odom_rate) / odom_rate;
      const sl::GaitSample go = gait.at(ts);
      const Eigen::Vector2d vb = go.base.inverse().rotate(go.base_vel);
      const Eigen::Vector3d w = robot.base_to_wheels() * Eigen::Vector3d(vb.x(), vb.y(), go.base_yaw_rate);
      Eigen::Vector3d wm;
      for (int i = 0; i < 3; ++i) wm[i] = wheel_scale[i] * w[i] + odom_wheel_noise * gauss(odom_rng);
      const Eigen::Vector3d tw = robot.wheels_to_base() * wm;
      twist.stamp_ns = static_cast<std::int64_t>(std::llround(ts * 1e9));
      twist.vx = tw[0];
      twist.vy = tw[1];
      twist.wz = tw[2];
    }
    const lt::BaseTwist* odom = odometry == "on" ? &twist : nullptr;
    timespec cpu0{}, cpu1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    std::size_t np = 0;
    for (std::size_t i = 0; i < n_inputs; ++i) {
      np += projector.project(inputs[i], projected.data() + np, projected.size() - np);
    }
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    baseline_cpu_us.push_back(static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) * 1e6 +
                              static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec) * 1e-3);
    baseline_points += np;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    const auto c0 = std::chrono::steady_clock::now();
    const lt::LegTrackerOutput& o = tracker.step(time_ns, inputs, n_inputs, odom);
    const auto c1 = std::chrono::steady_clock::now();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    step_us.push_back(std::chrono::duration<double, std::micro>(c1 - c0).count());
    step_cpu_us.push_back(static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) * 1e6 +
                          static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec) * 1e-3);
    // Detection errors: each candidate against the nearer true leg at its scan's time.
    for (std::size_t ci = 0; ci < tracker.candidate_count(); ++ci) {
      const lt::LegCandidate& cand = tracker.candidate(ci);
      const Sensor& cs = sensors[cand.sensor];
      const Eigen::Vector2d sensor_xy(cs.mount.x, cs.mount.y);
      const Eigen::Vector2d dir0 = (cand.centre - sensor_xy).normalized();
      const double bearing = std::atan2(dir0.y(), dir0.x()) - cs.mount.yaw;
      const double tc = static_cast<double>(cs.input.stamp_ns) * 1e-9 +
                        (bearing - cs.input.angle_min) / cs.input.angle_increment * dt_step;
      const sl::GaitSample gc = gait.at(tc);
      const sl::Pose2D binv = gc.base.inverse();
      const Eigen::Vector2d l = binv.apply(gc.left), r = binv.apply(gc.right);
      const Eigen::Vector2d e = ((cand.centre - l).norm() < (cand.centre - r).norm() ? cand.centre - l : cand.centre - r);
      if (e.norm() > 0.05) continue;
      DetStat& d = det[cand.from_width ? 0 : 1];
      const double radial = e.dot(dir0);
      const double tangential = e.x() * -dir0.y() + e.y() * dir0.x();
      d.n += 1;
      d.radial += radial;
      d.radial2 += radial * radial;
      d.tang2 += tangential * tangential;
      d.sigma2 += cand.sigma * cand.sigma;
    }
    max_segments = std::max<std::size_t>(max_segments, o.segments);
    max_candidates = std::max<std::size_t>(max_candidates, o.candidates);
    sum_candidates += o.candidates;
    max_points = std::max<std::size_t>(max_points, o.points);

    step_rays.push_back({tracker.filtered_output().stamp_ns,
                         {sensors[0].left_hits, sensors[1].left_hits},
                         {sensors[0].right_hits, sensors[1].right_hits}});
    const StepRays* sr = &step_rays.back();
    for (std::size_t q = step_rays.size(); q-- > 0;) {
      if (step_rays[q].stamp_ns <= o.stamp_ns) {
        sr = &step_rays[q];
        break;
      }
    }
    lag_sum += static_cast<double>(tracker.filtered_output().stamp_ns - o.stamp_ns) * 1e-9;
    ++lag_n;
    const double t = static_cast<double>(o.stamp_ns) * 1e-9;
    const sl::GaitSample g = gait.at(t);
    // Truth in the base frame: r_b = R^T (p - b), v_b = R^T (v - v_base) - omega x r_b.
    const sl::Pose2D binv = g.base.inverse();
    const Eigen::Vector2d tl = binv.apply(g.left), tr = binv.apply(g.right);
    const auto rel_vel = [&](const Eigen::Vector2d& v, const Eigen::Vector2d& rb) {
      return Eigen::Vector2d(binv.rotate(v - g.base_vel) -
                             g.base_yaw_rate * Eigen::Vector2d(-rb.y(), rb.x()));
    };
    const Eigen::Vector2d tlv = rel_vel(g.left_vel, tl), trv = rel_vel(g.right_vel, tr);
    // The fallback (no odometry) at its own stamp (the same scans: the same stamp).
    const lt::LegTrackerOutput& fo = fallback.step(time_ns, inputs, n_inputs, nullptr);
    if (t >= warmup && fo.stamp_ns == o.stamp_ns && fo.left.active() && fo.right.active()) {
      const double straight = (fo.left.position - tl).norm() + (fo.right.position - tr).norm();
      const double crossed = (fo.left.position - tr).norm() + (fo.right.position - tl).norm();
      const bool now = crossed < straight;
      fb_swap_run = now != fb_swapped ? fb_swap_run + 1 : 0;
      if (fb_swap_run >= 3) {
        if (!fb_swapped) ++fb_swaps;
        fb_swapped = now;
        fb_swap_run = 0;
      }
      const lt::LegEstimate* fe[2] = {&fo.left, &fo.right};
      const Eigen::Vector2d tp[2] = {tl, tr}, tv[2] = {tlv, trv};
      for (int s = 0; s < 2; ++s) {
        const int ts = fb_swapped ? 1 - s : s;
        const double p2 = (fe[s]->position - tp[ts]).squaredNorm();
        const double v2 = (fe[s]->velocity - tv[ts]).squaredNorm();
        fb_all.add(p2, v2);
        fb_phase[(ts == 0 ? g.left_swing : g.right_swing) ? 1 : 0].add(p2, v2);
      }
    }
    const bool use0 = lasers != "right", use1 = lasers != "left";
    const int rays[2] = {(use0 ? sr->left_hits[0] : 0) + (use1 ? sr->left_hits[1] : 0),
                         (use0 ? sr->right_hits[0] : 0) + (use1 ? sr->right_hits[1] : 0)};
    const bool one_laser_blind[2] = {std::min(sr->left_hits[0], sr->left_hits[1]) < 3,
                                     std::min(sr->right_hits[0], sr->right_hits[1]) < 3};
    if (out) {
      out << t << "," << sl::waltz_figure_name(g.figure) << "," << tl.x() << "," << tl.y() << ","
          << tr.x() << "," << tr.y() << "," << o.left.position.x() << "," << o.left.position.y()
          << "," << o.right.position.x() << "," << o.right.position.y() << "," << tlv.x() << ","
          << tlv.y() << "," << trv.x() << "," << trv.y() << "," << o.left.velocity.x() << ","
          << o.left.velocity.y() << "," << o.right.velocity.x() << "," << o.right.velocity.y()
          << "," << lt::leg_state_name(o.left.state) << "," << lt::leg_state_name(o.right.state)
          << "," << o.confidence << "," << rays[0] << "," << rays[1] << "\n";
    }
    if (t < warmup) continue;
    ++frames_total;
    conf_sum += o.confidence;
    conf_min = std::min(conf_min, o.confidence);
    const lt::LegEstimate* est[2] = {&o.left, &o.right};
    const Eigen::Vector2d truth[2] = {tl, tr}, truth_v[2] = {tlv, trv};
    if (o.left.active() && o.right.active()) {
      const double straight = (o.left.position - tl).norm() + (o.right.position - tr).norm();
      const double crossed = (o.left.position - tr).norm() + (o.right.position - tl).norm();
      const bool now_swapped = crossed < straight;
      swap_run = now_swapped != swapped ? swap_run + 1 : 0;
      if (swap_run >= 3) {  // a change held for 3 frames
        if (!swapped) ++swaps;
        swapped = now_swapped;
        swap_run = 0;
      }
      if (swapped) ++swapped_frames;
    }
    bool any_predicted = false;
    for (int s = 0; s < 2; ++s) {
      if (one_laser_blind[s]) ++half_occluded_frames[s];
      const bool occluded = rays[s] < 3;
      if (occluded) ++occluded_frames[s];
      const lt::LegEstimate& e = *est[s];
      const int ts = swapped ? 1 - s : s;  // compare with the leg it tracks
      if (!e.active()) {
        ++lost_frames;
        if (occluded) ++occluded_lost[s];
        continue;
      }
      const double p2 = (e.position - truth[ts]).squaredNorm();
      const double v2 = (e.velocity - truth_v[ts]).squaredNorm();
      if (occluded && std::sqrt(p2) > 0.10) ++occluded_lost[s];
      if (occluded && e.visible()) ++occluded_seen[s];
      all.add(p2, v2);
      by_phase[(ts == 0 ? g.left_swing : g.right_swing) ? 1 : 0].add(p2, v2);
      by_leg[s].add(p2, v2);
      by_view[one_laser_blind[ts] ? 1 : 0].add(p2, v2);
      per_figure[sl::waltz_figure_name(g.figure)].add(p2, v2);
      (e.visible() ? seen : predicted).add(p2, v2);
      any_predicted = any_predicted || !e.visible();
    }
    predicted_frames += any_predicted;
    if (o.left.active() && o.right.active()) {
      const Eigen::Vector2d pc = 0.5 * (tl + tr), pv = 0.5 * (tlv + trv);
      partner.add((o.partner_position - pc).squaredNorm(), (o.partner_velocity - pv).squaredNorm());
    }
  }

  const double frame_s = T;
  std::printf("leg tracker benchmark: %zu rounds of the six Waltz figures (%.0f s, %zu scan pairs), "
              "UST-10LX %s (%s, %s), noise %.1f mm, mixed pixels %.0f %%\n",
              repeats, duration, step_us.size(), lasers == "both" ? "x 2" : lasers.c_str(), frames[0],
              frames[1], noise * 1e3, mixed * 100);
  std::printf("fixed-lag smoother: lag_s %.3f; published stamp behind the newest step by %.1f ms on average\n",
              node.tracker.smoother.lag_s, lag_n ? lag_sum / lag_n * 1e3 : 0.0);
  std::printf("processing time per pair of 1081-point scans (thread CPU time): median %.1f us, p99 %.1f us, "
              "max %.1f us (target < 500 us); wall clock: median %.1f us, p99 %.1f us\n",
              percentile(step_cpu_us, 0.5), percentile(step_cpu_us, 0.99), percentile(step_cpu_us, 1.0),
              percentile(step_us, 0.5), percentile(step_us, 0.99));
  std::printf("baseline, projection only (the two scans into the dance area, %.0f points on average): "
              "median %.1f us, p99 %.1f us; tracking costs %.1fx that\n",
              baseline_cpu_us.empty() ? 0.0 : static_cast<double>(baseline_points) / baseline_cpu_us.size(),
              percentile(baseline_cpu_us, 0.5), percentile(baseline_cpu_us, 0.99),
              percentile(baseline_cpu_us, 0.5) > 0 ? percentile(step_cpu_us, 0.5) / percentile(baseline_cpu_us, 0.5) : 0.0);
  const char* methods[] = {"from the arc's width", "from a circle fit"};
  for (int i = 0; i < 2; ++i) {
    const DetStat& d = det[i];
    if (d.n == 0) continue;
    const double mean = d.radial / d.n;
    std::printf("detections %s: %.0f, radial bias %.2f mm, radial sd %.2f mm, tangential rms %.2f mm, "
                "assumed sigma rms %.2f mm\n",
                methods[i], d.n, mean * 1e3, std::sqrt(std::max(0.0, d.radial2 / d.n - mean * mean)) * 1e3,
                std::sqrt(d.tang2 / d.n) * 1e3, std::sqrt(d.sigma2 / d.n) * 1e3);
  }
  std::printf("per step: points in the dance area <= %zu, segments <= %zu, candidates <= %zu (mean %.2f)\n",
              max_points, max_segments, max_candidates,
              step_us.empty() ? 0.0 : static_cast<double>(sum_candidates) / step_us.size());
  std::printf("leg position RMSE: %.2f cm (target < 1.5 cm); seen %.2f cm (%zu), predicted %.2f cm (%zu)\n",
              all.pos_rmse() * 100, seen.pos_rmse() * 100, seen.n, predicted.pos_rmse() * 100, predicted.n);
  std::printf("leg velocity RMSE: %.2f cm/s (target < 5 cm/s); seen %.2f cm/s, predicted %.2f cm/s\n",
              all.vel_rmse() * 100, seen.vel_rmse() * 100, predicted.vel_rmse() * 100);
  std::printf("leg velocity RMSE split: foot standing %.2f cm/s (%zu), swinging %.2f cm/s (%zu); left leg %.2f, "
              "right leg %.2f cm/s; seen by both lasers %.2f cm/s (%zu), hidden from one %.2f cm/s (%zu)\n",
              by_phase[0].vel_rmse() * 100, by_phase[0].n, by_phase[1].vel_rmse() * 100, by_phase[1].n,
              by_leg[0].vel_rmse() * 100, by_leg[1].vel_rmse() * 100, by_view[0].vel_rmse() * 100,
              by_view[0].n, by_view[1].vel_rmse() * 100, by_view[1].n);
  std::printf("odometry: %s (joint states %.0f Hz, %.0f ms old, wheel noise %.3f rad/s, wheel scale "
              "errors %+.1f %+.1f %+.1f %%; base yaw amplitude %.1f deg); steps with odometry used: %s\n",
              odometry.c_str(), odom_rate, odom_latency * 1e3, odom_wheel_noise, (wheel_scale[0] - 1) * 100,
              (wheel_scale[1] - 1) * 100, (wheel_scale[2] - 1) * 100, base_yaw_deg,
              lt::odometry_status_name(tracker.output().odometry));
  std::printf("without odometry (the fallback, same scans): leg position RMSE %.2f cm, velocity RMSE %.2f cm/s "
              "(foot standing %.2f, swinging %.2f cm/s), identity swaps %zu\n",
              fb_all.pos_rmse() * 100, fb_all.vel_rmse() * 100, fb_phase[0].vel_rmse() * 100,
              fb_phase[1].vel_rmse() * 100, fb_swaps);
  std::printf("partner centre (mid-point of the legs): position RMSE %.2f cm, velocity RMSE %.2f cm/s\n",
              partner.pos_rmse() * 100, partner.vel_rmse() * 100);
  std::printf("identity swaps: %zu (target 0); frames swapped %zu of %zu\n", swaps, swapped_frames,
              frames_total);
  std::printf("hidden from one of the two lasers (< 3 of its rays on the leg): left %.2f s, right %.2f s\n",
              half_occluded_frames[0] * frame_s, half_occluded_frames[1] * frame_s);
  std::printf("occluded in the ground truth (< 3 rays on the leg): left %.2f s, right %.2f s; "
              "of which lost (no track or > 10 cm off): left %.2f s, right %.2f s; "
              "tracked frames with a leg predicted: %.2f s\n",
              occluded_frames[0] * frame_s, occluded_frames[1] * frame_s, occluded_lost[0] * frame_s,
              occluded_lost[1] * frame_s, predicted_frames * frame_s);
  std::printf("time without a track (either leg): %.2f s; track losses %llu, acquisitions %llu; "
              "partner confidence mean %.3f, min %.3f\n",
              lost_frames * frame_s, static_cast<unsigned long long>(tracker.output().track_losses),
              static_cast<unsigned long long>(tracker.output().acquisitions),
              frames_total ? conf_sum / frames_total : 0.0, conf_min);
  std::printf("per figure: ");
  for (const auto& [name, e] : per_figure) {
    std::printf("%s %.2f cm %.1f cm/s; ", name.c_str(), e.pos_rmse() * 100, e.vel_rmse() * 100);
  }
  std::printf("\n");
  return 0;
}
