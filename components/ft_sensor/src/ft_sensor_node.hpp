#pragma once
// The shell of dtr-ft-sensor: wires the RDT socket, the calibration read and DDS to the
// deterministic FtCore. One thread: wait for datagrams (<= 2 ms), take the newest joint
// state, drain the socket feeding every record to the core, publish the newest wrench of
// the batch, run the core's timer, report health.
#include <memory>
#include <optional>
#include <string>

#include "dtr/common/cli.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/stop_latch.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/rate_meter.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/ft_sensor/ft_core.hpp"
#include "dtr/ft_sensor/ft_sensor_config.hpp"
#include "dtr/ft_sensor/latency_histogram.hpp"
#include "dtr/ft_sensor/rdt_client.hpp"

namespace dtr::ft {

class FtSensorNode : public Component {
 public:
  FtSensorNode(CommonOptions options, std::string sensor_address);
  const char* name() const noexcept override { return "ft-sensor"; }
  void configure() override;
  void activate() override;
  int run() override;
  void deactivate() noexcept override;

 private:
  struct Batch {
    bool have = false;
    WrenchOut wrench;
    std::size_t publishable = 0;
  };
  void handle(const FtEvent& ev, Batch* batch) noexcept;
  void drain(std::int64_t now_ns) noexcept;
  void poll_joint_state(std::int64_t now_ns) noexcept;
  void publish_wrench(const WrenchOut& w, bool measure_latency) noexcept;
  void publish_stop(msg::StopCommand command, std::uint8_t reason, const char* detail) noexcept;
  void report(std::int64_t now_ns, bool force) noexcept;

  CommonOptions options_;
  std::string sensor_address_;
  FtSensorConfig config_;
  std::optional<RobotModel> model_;
  Calibration calibration_;
  std::unique_ptr<FtCore> core_;
  std::unique_ptr<RdtClient> client_;
  std::unique_ptr<Participant> participant_;
  Writer<msg::Wrench> wrench_writer_;
  Writer<msg::StopRequest> stop_writer_;
  Reader<msg::JointState> joint_reader_;
  std::optional<HealthReporter> health_;
  msg::Wrench wrench_msg_;
  msg::StopRequest stop_msg_;
  // The sensor's own stop (docs/safety.md): raised on a fault, released as soon as the core
  // says no fault is left (auto release after 0 s), then CLEAR_OWN.
  StopLatch latch_{identity::kFtSensor, 0.0};
  msg::JointState joint_msg_;
  std::array<rdt::Record, rdt::kMaxRecordsPerDatagram> records_{};
  LatencyHistogram latency_{20000.0, 1.0};

  // the health counters (one table, ft_sensor_node.cpp) and the rate window
  static const HealthCounter<FtSensorNode> kHealthCounters[17];
  HealthCounters<FtSensorNode> health_counters_;
  RateMeter rate_;               // the wrenches published, per health report
  double records_rate_hz_ = 0.0; // records accepted per second in the last report's window
  std::uint64_t published_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t write_errors_ = 0;
  std::uint64_t window_accepted_ = 0;
  std::int64_t next_report_ns_ = 0;
};

}  // namespace dtr::ft
