#include "leg_tracker_node.hpp"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "dtr/common/identity.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/log.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/leg_tracker/urdf_mount.hpp"

namespace dtr::leg_tracker {
namespace {

constexpr double kPi = 3.14159265358979323846;

// "lrf_left_link" -> "left" (health counter names are at most 31 characters).
std::string short_name(std::string s) {
  if (s.rfind("lrf_", 0) == 0) s = s.substr(4);
  if (s.size() > 5 && s.compare(s.size() - 5, 5, "_link") == 0) s = s.substr(0, s.size() - 5);
  return s.substr(0, 12);
}

std::string resolve_config_file(const std::string& name) {
  return (!name.empty() && name[0] == '/') ? name : default_config_path(name);
}

}  // namespace

LegTrackerNode::LegTrackerNode(CommonOptions options, std::vector<std::string> lrf_arguments)
    : options_(std::move(options)), lrf_arguments_(std::move(lrf_arguments)) {}

LegTrackerNode::~LegTrackerNode() = default;

void LegTrackerNode::configure() {
  config_ = load_node_config(options_.config);
  if (!lrf_arguments_.empty()) {
    config_.lrfs.clear();
    std::set<std::string> seen;
    for (const std::string& a : lrf_arguments_) {
      LrfEndpoint e = parse_lrf_argument(a);
      if (!seen.insert(e.frame).second) throw ConfigError("--lrf " + e.frame + " given twice");
      config_.lrfs.push_back(e);
    }
    validate(config_, options_.config + " with --lrf");
  }
  const RobotModel model = RobotModel::load(resolve_config_file(config_.robot_urdf));
  for (const LrfEndpoint& e : config_.lrfs) mounts_.push_back(mount_from_model(model, e.frame));
  tracker_ = std::make_unique<LegTracker>(config_.tracker, mounts_, DecodedScan::kMaxSteps);
  // Odometry: the base twist from the three wheels' speeds, with the robot model's omni-base
  // kinematics (the same matrix the admittance's MotionKinematics uses).
  wheels_to_base_ = model.wheels_to_base();

  participant_ = std::make_unique<Participant>(options_.dds(identity::kLegTracker));
  legs_writer_ = participant_->make_writer<msg::LegTracks>(topics::kLegTracks);
  scan_writer_ = participant_->make_writer<msg::LaserScan>(topics::kLaserScan);
  joints_r_ = participant_->make_reader<msg::JointState>(topics::kJointState.name,
                                                         "dtr_stream_20ms_nodeadline");  // docs/performance.md
  health_ = std::make_unique<HealthReporter>(*participant_, identity::kLegTracker, config_.rate_hz,
                                             config_.health_period_s);
  sensors_.resize(config_.lrfs.size());
  pairing_ = std::make_unique<ScanPairing>(sensors_.size(), config_.pairing_timeout_s, config_.rate_hz);
  streaming_.assign(sensors_.size(), 0);
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const std::string n = short_name(config_.lrfs[i].frame);
    sensors_[i].health = HealthCounters<ClientCounters>(kSensorHealth);
    sensors_[i].health.register_on(*health_, n);
  }
  health_counters_ = HealthCounters<LegTrackerNode>(kHealthCounters);
  health_counters_.register_on(*health_);
  scan_msg_.ranges().reserve(msg::MAX_SCAN_POINTS);
  inputs_.reserve(sensors_.size());
  health_->set_state(msg::LC_INACTIVE);
  for (std::size_t i = 0; i < config_.lrfs.size(); ++i) {
    spdlog::info("LRF {} at {}:{} mounted at x={:.3f} y={:.3f} yaw={:.1f} deg", config_.lrfs[i].frame,
                 config_.lrfs[i].host, config_.lrfs[i].port, mounts_[i].x, mounts_[i].y,
                 mounts_[i].yaw * 180.0 / kPi);
  }
}

void LegTrackerNode::activate() {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    sensors_[i].client = std::make_unique<ScipClient>(config_.lrfs[i], config_.driver);
  }
  health_->set_state(msg::LC_ACTIVE);
  const std::int64_t now = monotonic_ns();
  rate_.start(now);
  pairing_->start(now);
}

void LegTrackerNode::publish_scan(const Sensor& s, const DecodedScan& scan) noexcept {
  scan_msg_.header().stamp_ns(std::max<std::int64_t>(0, scan.stamp_ns));
  scan_msg_.header().source("");
  scan_msg_.frame_id(s.client->endpoint().frame);
  scan_msg_.angle_min(static_cast<float>(scan.angle_min));
  scan_msg_.angle_increment(static_cast<float>(scan.angle_increment));
  scan_msg_.range_min(static_cast<float>(scan.range_min));
  scan_msg_.range_max(static_cast<float>(scan.range_max));
  scan_msg_.sensor_stamp_ms(scan.sensor_ms);
  auto& r = scan_msg_.ranges();
  r.resize(std::min(scan.count, static_cast<std::size_t>(msg::MAX_SCAN_POINTS)));  // reserved
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = scan.ranges[i];
  if (const char* e = scan_writer_.write(scan_msg_)) spdlog::warn("dtr/laser/scan not written: {}", e);
}

void LegTrackerNode::read_joint_state() noexcept {
  if (joints_r_.take_latest(joint_msg_) == 0) return;
  twist_ = base_twist_from_wheels(wheels_to_base_, joint_msg_.velocity()[kWheel1],
                                  joint_msg_.velocity()[kWheel2], joint_msg_.velocity()[kWheel3],
                                  joint_msg_.header().stamp_ns());
  have_twist_ = true;
}

void LegTrackerNode::step_tracker(std::int64_t mono_ns, std::int64_t wall_ns) noexcept {
  inputs_.clear();  // capacity reserved: no allocation
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    Sensor& s = sensors_[i];
    if (!pairing_->pending(i)) continue;
    const DecodedScan& d = s.pending;
    ScanInput in;
    in.sensor = i;
    in.stamp_ns = d.stamp_ns;
    in.angle_min = d.angle_min;
    in.angle_increment = d.angle_increment;
    in.time_increment_s = d.time_increment_s;
    in.range_min = d.range_min;
    in.range_max = d.range_max;
    in.ranges = d.ranges.data();
    in.count = d.count;
    inputs_.push_back(in);
  }
  const std::int64_t time_ns = ScanPairing::step_time(inputs_.data(), inputs_.size(), wall_ns);
  const std::int64_t t0 = monotonic_ns();
  read_joint_state();
  const LegTrackerOutput& out =
      tracker_->step(time_ns, inputs_.data(), inputs_.size(), have_twist_ ? &twist_ : nullptr);
  const double us = static_cast<double>(monotonic_ns() - t0) * 1e-3;
  proc_max_us_ = std::max(proc_max_us_, us);
  proc_sum_us_ += us;
  ++proc_n_;
  stale_scans_ += out.scans_stale;
  pairing_->stepped(mono_ns);

  auto fill = [](msg::LegTrack& t, const LegEstimate& e) {
    t.position({e.position.x(), e.position.y()});
    t.velocity({e.velocity.x(), e.velocity.y()});
    t.covariance({e.covariance(0, 0), e.covariance(0, 1), e.covariance(1, 0), e.covariance(1, 1)});
    t.confidence(e.confidence);
    t.visible(e.visible());
  };
  legs_msg_.header().stamp_ns(std::max<std::int64_t>(0, out.stamp_ns));
  legs_msg_.header().source("");
  fill(legs_msg_.left(), out.left);
  fill(legs_msg_.right(), out.right);
  legs_msg_.partner_position({out.partner_position.x(), out.partner_position.y()});
  legs_msg_.partner_velocity({out.partner_velocity.x(), out.partner_velocity.y()});
  legs_msg_.confidence(out.confidence);
  if (const char* e = legs_writer_.write(legs_msg_)) spdlog::warn("dtr/legs not written: {}", e);
  rate_.tick(mono_ns);
  if (out.status != last_status_) {
    if (out.status == TrackerStatus::kTracking) {
      spdlog::info("tracking both legs (partner at x={:.2f} y={:.2f} m)", out.partner_position.x(),
                   out.partner_position.y());
    } else if (out.status != TrackerStatus::kPredicting) {
      spdlog::warn("{}: {}", tracker_status_name(out.status), out.reason);
    }
    last_status_ = out.status;
  }
}

// The health counters on dtr/health (names relied on by tools, the fault matrix and docs):
// six per LRF ("<frame>.scans"...), then the tracker's. step_us_*: over the last period.
#define DTR_LRF_COUNTER(name, field) \
  HealthCounter<ClientCounters> { name, [](const ClientCounters& c) noexcept { return static_cast<double>(c.field); } }
const HealthCounter<ClientCounters> LegTrackerNode::kSensorHealth[] = {
    DTR_LRF_COUNTER(".scans", scans),
    DTR_LRF_COUNTER(".checksum_errors", checksum_errors),
    DTR_LRF_COUNTER(".corrupt_lines", corrupt_lines),
    DTR_LRF_COUNTER(".status_errors", status_errors),
    DTR_LRF_COUNTER(".reconnects", reconnects),
    DTR_LRF_COUNTER(".implausible_stamps", implausible_stamps),
};
#undef DTR_LRF_COUNTER
const HealthCounter<LegTrackerNode> LegTrackerNode::kHealthCounters[] = {
    {"track_losses",
     [](const LegTrackerNode& n) noexcept { return static_cast<double>(n.tracker_->output().track_losses); }},
    {"legs_confidence", [](const LegTrackerNode& n) noexcept { return static_cast<double>(n.tracker_->output().confidence); }},
    {"stale_scans", [](const LegTrackerNode& n) noexcept { return static_cast<double>(n.stale_scans_); }},
    {"step_us_max", [](const LegTrackerNode& n) noexcept { return n.period_proc_max_us_; }},
    {"step_us_mean", [](const LegTrackerNode& n) noexcept { return n.period_proc_mean_us_; }},
    {"odometry",
     [](const LegTrackerNode& n) noexcept { return n.tracker_->output().odometry == OdometryStatus::kUsed ? 1.0 : 0.0; }},
};

void LegTrackerNode::update_health(std::int64_t wall_ns) noexcept {
  const LegTrackerOutput& out = tracker_->output();
  const char* problem = nullptr;
  for (Sensor& s : sensors_) {
    s.health.publish(*health_, s.client->counters());
    if (s.client->state() != ClientState::kStreaming && s.client->last_error()[0] != 0 && !problem) {
      problem = s.client->last_error();
    }
  }
  // Current problem: the legs first (what the controller acts on), then a sensor down, then
  // the odometry (the tracker falls back to filtering in the base frame).
  if (out.status != TrackerStatus::kTracking && out.reason[0] != 0) problem = out.reason;
  if (!problem && out.odometry != OdometryStatus::kUsed && out.odometry != OdometryStatus::kDisabled) {
    std::snprintf(odometry_problem_, sizeof odometry_problem_,
                  "no odometry (dtr/joints/state %s): legs filtered in the base frame",
                  out.odometry == OdometryStatus::kMissing ? "not received"
                  : out.odometry == OdometryStatus::kStale ? "stale"
                                                           : "wheel velocities not finite");
    problem = odometry_problem_;
  }
  health_->set_last_error(problem ? problem : "");
  const std::int64_t now = monotonic_ns();
  if (rate_.window_elapsed_s(now) >= config_.health_period_s) {
    rate_.close_window(now);
    health_->set_loop_rate(rate_.hz());
    period_proc_max_us_ = proc_max_us_;
    period_proc_mean_us_ = proc_n_ ? proc_sum_us_ / static_cast<double>(proc_n_) : 0.0;
    proc_max_us_ = proc_sum_us_ = 0.0;
    proc_n_ = 0;
  }
  health_counters_.publish(*health_, *this);
  health_->maybe_publish(wall_ns);
}

int LegTrackerNode::run() {
  std::vector<pollfd> fds(sensors_.size());
  std::vector<int> index(sensors_.size());
  while (!StopSignal::requested()) {
    std::int64_t mono = monotonic_ns();
    std::int64_t wake = mono + 10000000;  // at most 10 ms
    std::size_t n = 0;
    for (std::size_t i = 0; i < sensors_.size(); ++i) {
      ScipClient& c = *sensors_[i].client;
      wake = std::min(wake, c.next_deadline_ns());
      if (c.fd() >= 0 && c.events() != 0) {
        fds[n] = {c.fd(), c.events(), 0};
        index[n] = static_cast<int>(i);
        ++n;
      }
    }
    wake = std::min(wake, pairing_->deadline());
    const int timeout_ms = static_cast<int>(std::clamp<std::int64_t>((wake - mono) / 1000000 + 1, 0, 10));
    ::poll(fds.data(), n, timeout_ms);
    mono = monotonic_ns();
    const std::int64_t wall = wall_time_ns();
    for (std::size_t i = 0; i < sensors_.size(); ++i) {
      short rev = 0;
      for (std::size_t k = 0; k < n; ++k) {
        if (index[k] == static_cast<int>(i)) rev = fds[k].revents;
      }
      Sensor& s = sensors_[i];
      s.client->service(rev, mono, wall);
      if (const DecodedScan* d = s.client->take_scan()) {
        s.pending = *d;
        pairing_->on_scan(i, mono);
        publish_scan(s, s.pending);
      }
      if (s.client->state() != s.last_state) {
        if (s.client->state() == ClientState::kStreaming) {
          const auto& p = s.client->parameters();
          spdlog::info("{}: streaming from {} {} (serial {}, firmware {}), {} steps, {} rpm",
                       s.client->endpoint().frame, s.client->version().vendor.c_str(),
                       p.model.c_str(), s.client->version().serial.c_str(),
                       s.client->version().firmware.c_str(), p.steps(), p.scan_rpm);
        } else if (s.client->state() == ClientState::kIdle && s.client->last_error()[0]) {
          spdlog::warn("{}", s.client->last_error());
        }
        s.last_state = s.client->state();
      }
    }
    // Step when every streaming sensor delivered, when the first pending scan waited the
    // pairing timeout, or (no scans at all) at the scan rate so the estimate keeps flowing.
    for (std::size_t i = 0; i < sensors_.size(); ++i) {
      streaming_[i] = sensors_[i].client->state() == ClientState::kStreaming ? 1 : 0;
    }
    if (pairing_->due(mono, streaming_.data())) step_tracker(mono, wall);
    update_health(wall);
  }
  return 0;
}

void LegTrackerNode::deactivate() noexcept {
  for (Sensor& s : sensors_) {
    if (s.client) s.client->shutdown(config_.driver.shutdown_timeout_s);
  }
  if (health_) {
    health_->set_state(msg::LC_INACTIVE);
    health_->set_last_error("stopped");
    health_->maybe_publish(wall_time_ns(), true);
  }
}

}  // namespace dtr::leg_tracker
