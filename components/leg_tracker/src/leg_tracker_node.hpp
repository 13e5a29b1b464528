#pragma once
// The dtr-leg-tracker shell: SCIP clients for the LRFs, the tracker core, DDS writers for
// dtr/legs, dtr/laser/scan and dtr/health. One thread: a poll() loop over the sensors'
// sockets.
#include <memory>
#include <string>
#include <vector>

#include "dtr/common/cli.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/rate_meter.hpp"
#include "dtr/leg_tracker/leg_tracker.hpp"
#include "dtr/leg_tracker/node_config.hpp"
#include "dtr/leg_tracker/scan_pairing.hpp"
#include "dtr/leg_tracker/scip_client.hpp"

namespace dtr::leg_tracker {

class LegTrackerNode : public Component {
 public:
  LegTrackerNode(CommonOptions options, std::vector<std::string> lrf_arguments);
  ~LegTrackerNode() override;
  const char* name() const noexcept override { return "leg-tracker"; }
  void configure() override;
  void activate() override;
  int run() override;
  void deactivate() noexcept override;

 private:
  struct Sensor {
    std::unique_ptr<ScipClient> client;
    DecodedScan pending;  // the newest scan since the last step (pairing_ says whether)
    HealthCounters<ClientCounters> health;  // "<frame>.scans"...
    ClientState last_state = ClientState::kIdle;
    std::uint64_t last_error_seq = 0;
  };
  void publish_scan(const Sensor& s, const DecodedScan& scan) noexcept;
  void step_tracker(std::int64_t mono_ns, std::int64_t wall_ns) noexcept;
  void update_health(std::int64_t wall_ns) noexcept;
  // The newest dtr/joints/state into the base's twist (wheel speeds through the URDF's
  // wheels_to_base()); non-finite wheel speeds give a non-finite twist (the core then
  // reports it invalid and falls back).
  void read_joint_state() noexcept;

  CommonOptions options_;
  std::vector<std::string> lrf_arguments_;
  NodeConfig config_;
  std::vector<MountPose> mounts_;
  std::unique_ptr<LegTracker> tracker_;
  std::unique_ptr<Participant> participant_;
  Writer<msg::LegTracks> legs_writer_;
  Writer<msg::LaserScan> scan_writer_;
  Reader<msg::JointState> joints_r_;
  msg::JointState joint_msg_;
  Eigen::Matrix3d wheels_to_base_ = Eigen::Matrix3d::Zero();
  BaseTwist twist_;
  bool have_twist_ = false;
  char odometry_problem_[160] = {0};
  std::unique_ptr<HealthReporter> health_;
  std::vector<Sensor> sensors_;
  std::unique_ptr<ScanPairing> pairing_;
  std::vector<std::uint8_t> streaming_;  // per sensor, for pairing_->due()
  msg::LegTracks legs_msg_;
  msg::LaserScan scan_msg_;
  std::vector<ScanInput> inputs_;
  static const HealthCounter<ClientCounters> kSensorHealth[6];
  static const HealthCounter<LegTrackerNode> kHealthCounters[6];
  HealthCounters<LegTrackerNode> health_counters_;
  RateMeter rate_;  // steps per second, over each health period
  double proc_max_us_ = 0.0, proc_sum_us_ = 0.0;
  double period_proc_max_us_ = 0.0, period_proc_mean_us_ = 0.0;  // of the last health period
  std::uint64_t proc_n_ = 0;
  std::uint64_t stale_scans_ = 0;
  TrackerStatus last_status_ = TrackerStatus::kSearching;
};

}  // namespace dtr::leg_tracker
