#pragma once
// The thin shell of dtr-joint-servo: the transports (one per bus), DDS (joint commands and
// stop requests in; joint states, stop requests and health out) and the clock around the
// ServoMaster core.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "dtr/canopen/can_transport.hpp"
#include "dtr/common/cli.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/joint_servo/bus_plan.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_master.hpp"

namespace dtr::joint_servo {

class JointServoNode : public Component {
 public:
  JointServoNode(CommonOptions options, std::vector<std::string> buses)
      : options_(std::move(options)), bus_args_(std::move(buses)) {}
  const char* name() const noexcept override { return "joint-servo"; }
  void configure() override;
  void activate() override;
  int run() override;
  void deactivate() noexcept override;

 private:
  void receive_frames(std::int64_t now) noexcept;
  void take_dds_inputs(std::int64_t now) noexcept;
  void flush_frames(std::int64_t now) noexcept;
  void publish_outputs() noexcept;
  void log_events() noexcept;
  void wait_frames(std::int64_t until_ns) noexcept;

  CommonOptions options_;
  std::vector<std::string> bus_args_;
  JointServoConfig config_;
  std::unique_ptr<ServoMaster> master_;
  std::vector<std::unique_ptr<canopen::CanTransport>> transports_;
  std::vector<bool> transport_failed_;
  std::unique_ptr<Participant> participant_;
  Reader<msg::JointCommand> command_reader_;
  Reader<msg::StopRequest> stop_reader_;
  Reader<msg::StopRequest> operator_reader_;  // dtr/safety/operator (docs/security.md)
  std::uint64_t forged_releases_ = 0;         // releases claiming the operator, refused
  Writer<msg::JointState> state_writer_;
  Writer<msg::StopRequest> stop_writer_;
  std::unique_ptr<HealthReporter> health_;
  static const HealthCounter<JointServoNode> kHealthCounters[18];
  static double transport_sum(const JointServoNode& n,
                              const std::atomic<std::uint64_t> canopen::TransportCounters::*field) noexcept;
  HealthCounters<JointServoNode> health_counters_;
  msg::JointCommand command_;
  msg::StopRequest stop_in_;
  msg::JointState state_out_;
  msg::StopRequest stop_out_;
};

}  // namespace dtr::joint_servo
