#include "ft_sensor_node.hpp"

#include <algorithm>
#include <csignal>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/ft_sensor/calibration_client.hpp"
#include "dtr/rdt/units.hpp"

namespace dtr::ft {

// The health counters on dtr/health (names relied on by tools, the fault matrix and docs).
#define DTR_FT_COUNTER(name, expr) \
  HealthCounter<FtSensorNode> { name, [](const FtSensorNode& n) noexcept { return static_cast<double>(expr); } }
const HealthCounter<FtSensorNode> FtSensorNode::kHealthCounters[] = {
    DTR_FT_COUNTER("records", n.core_->counters().accepted),
    DTR_FT_COUNTER("rate_hz", n.records_rate_hz_),
    DTR_FT_COUNTER("lost", n.core_->sequence().lost()),
    DTR_FT_COUNTER("malformed", n.core_->counters().malformed),
    DTR_FT_COUNTER("faults", n.core_->counters().faults),
    DTR_FT_COUNTER("out_of_order", n.core_->sequence().old()),
    DTR_FT_COUNTER("skipped_stale", n.skipped_),
    DTR_FT_COUNTER("stream_restarts", n.core_->sequence().restarts()),
    DTR_FT_COUNTER("implausible", n.core_->sequence().implausible()),
    DTR_FT_COUNTER("status_faults", n.core_->counters().status_faults),
    DTR_FT_COUNTER("timeouts", n.core_->counters().timeouts),
    DTR_FT_COUNTER("saturation_faults", n.core_->counters().saturation_faults),
    DTR_FT_COUNTER("nonfinite_faults", n.core_->counters().nonfinite_faults),
    DTR_FT_COUNTER("joint_state_faults", n.core_->counters().joint_state_faults),
    DTR_FT_COUNTER("latency_p50_us", n.latency_.percentile_us(50.0)),
    DTR_FT_COUNTER("latency_p99_us", n.latency_.percentile_us(99.0)),
    DTR_FT_COUNTER("latency_max_us", n.latency_.max_us()),
};
#undef DTR_FT_COUNTER
namespace {

volatile std::sig_atomic_t g_bias_requested = 0;
extern "C" void on_bias_signal(int) { g_bias_requested = 1; }

void install_bias_signal() {
  struct sigaction sa {};
  sa.sa_handler = on_bias_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGUSR1, &sa, nullptr);
}

constexpr std::int64_t kWaitNs = 2000000;  // longest sleep of the loop (timer resolution)

}  // namespace

FtSensorNode::FtSensorNode(CommonOptions options, std::string sensor_address)
    : options_(std::move(options)), sensor_address_(std::move(sensor_address)) {}

void FtSensorNode::configure() {
  config_ = load_ft_sensor_config(options_.config);
  if (!sensor_address_.empty()) apply_sensor_address(config_, sensor_address_);
  model_.emplace(RobotModel::load(config_.urdf));

  if (config_.counts_per_force != 0.0) {
    const std::uint8_t fu = rdt::force_unit_code(config_.force_unit);
    const std::uint8_t tu = rdt::torque_unit_code(config_.torque_unit);
    calibration_.force_per_count = rdt::force_unit_factor(fu) / config_.counts_per_force;
    calibration_.torque_per_count = rdt::torque_unit_factor(tu) / config_.counts_per_torque;
    spdlog::info("calibration from {}: {} counts/{}, {} counts/{}", config_.source,
                 config_.counts_per_force, config_.force_unit, config_.counts_per_torque,
                 config_.torque_unit);
  } else {
    const rdt::CalibrationInfo info = read_calibration(config_.host, config_.calibration_tcp_port,
                                                       config_.calibration_timeout_s);
    calibration_.force_per_count =
        rdt::force_unit_factor(info.force_unit) / static_cast<double>(info.counts_per_force);
    calibration_.torque_per_count =
        rdt::torque_unit_factor(info.torque_unit) / static_cast<double>(info.counts_per_torque);
    spdlog::info("calibration from READCALINFO {}:{}: {} counts/{}, {} counts/{}", config_.host,
                 config_.calibration_tcp_port, info.counts_per_force,
                 rdt::force_unit_name(info.force_unit), info.counts_per_torque,
                 rdt::torque_unit_name(info.torque_unit));
  }

  core_ = std::make_unique<FtCore>(config_, calibration_, *model_);
  client_ = std::make_unique<RdtClient>(config_.host, config_.udp_port);

  participant_ = std::make_unique<Participant>(options_.dds(identity::kFtSensor));
  wrench_writer_ = participant_->make_writer<msg::Wrench>(topics::kWrench);
  stop_writer_ = participant_->make_writer<msg::StopRequest>(topics::kStop);
  joint_reader_ = participant_->make_reader<msg::JointState>(topics::kJointState.name,
                                                             "dtr_stream_20ms_nodeadline");  // docs/performance.md
  health_.emplace(*participant_, identity::kFtSensor, config_.rate_hz, config_.health_period_s);
  health_counters_ = HealthCounters<FtSensorNode>(kHealthCounters);
  health_counters_.register_on(*health_);
  health_->set_state(msg::LC_INACTIVE);

  wrench_msg_.frame_id(config_.output_frame.substr(0, 31));
  install_bias_signal();
  spdlog::info("F/T sensor {} at {} Hz, output frame {}, low-pass {} Hz, gravity {} ({}), "
               "joint state {}",
               client_->peer(), config_.rate_hz, config_.output_frame, config_.cutoff_hz,
               config_.gravity_enabled ? "on" : "off", payload_source_name(config_.payload),
               core_->needs_joint_state() ? missing_joint_state_name(config_.when_missing)
                                          : "not needed");
}

void FtSensorNode::activate() {
  // Start the stream; the start request is a UDP datagram that can be lost, so repeat it
  // until the first record arrives or the connect timeout passes.
  const std::int64_t start = monotonic_ns();
  const auto timeout = static_cast<std::int64_t>(config_.connect_timeout_s * 1e9);
  const auto retry = static_cast<std::int64_t>(config_.restart_interval_s * 1e9);
  std::int64_t next_send = start;
  while (!core_->streaming()) {
    const std::int64_t now = monotonic_ns();
    if (now - start > timeout) {
      throw std::runtime_error("no RDT record from the F/T sensor at " + client_->peer() +
                               " within " + std::to_string(config_.connect_timeout_s) +
                               " s (is it powered, reachable and its RDT port right?)");
    }
    if (StopSignal::requested()) return;
    if (now >= next_send) {
      client_->send(rdt::Command::kStartRealTime, 0);
      next_send = now + retry;
    }
    client_->wait_readable(std::min(next_send - now, kWaitNs));
    const std::int64_t t = monotonic_ns();
    poll_joint_state(t);
    drain(t);
  }
  rate_.start(monotonic_ns());
  health_->set_state(msg::LC_ACTIVE);
  spdlog::info("RDT stream from {} started", client_->peer());
}

int FtSensorNode::run() {
  while (!StopSignal::requested()) {
    client_->wait_readable(kWaitNs);
    const std::int64_t now = monotonic_ns();
    poll_joint_state(now);
    if (g_bias_requested != 0) {
      g_bias_requested = 0;
      core_->request_bias();
      spdlog::info("bias requested (SIGUSR1): averaging the next {} records",
                   config_.bias_samples);
    }
    drain(now);
    handle(core_->on_tick(now, wall_time_ns()), nullptr);
    report(now, false);
  }
  return 0;
}

void FtSensorNode::deactivate() noexcept {
  spdlog::info("stopping: RDT stream off, last stop request out");
  if (client_) {
    // A lost stop request leaves the sensor streaming into a closed port: send it twice.
    client_->send(rdt::Command::kStopStreaming, 0);
    client_->send(rdt::Command::kStopStreaming, 0);
  }
  if (core_ && participant_) {
    WrenchOut last;
    last.stamp_ns = wall_time_ns();
    last.rdt_sequence = core_->sequence().last();
    last.fault = true;
    publish_wrench(last, false);
    publish_stop(msg::STOP_CMD_STOP, msg::STOP_SENSOR_FAULT, "dtr-ft-sensor stopped: no force data");
    if (stop_writer_.raw() != nullptr) {
      stop_writer_.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 300000000));
    }
    // A reader drops the not yet notified samples of a writer that disappears: give the
    // last stop request a moment to be handed over before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (health_) {
    health_->set_state(msg::LC_FINALIZED);
    report(monotonic_ns(), true);
  }
}

void FtSensorNode::poll_joint_state(std::int64_t now_ns) noexcept {
  if (joint_reader_.take_latest(joint_msg_) == 0) return;
  JointPositions q{};
  for (std::size_t i = 0; i < kJointCount; ++i) q[i] = joint_msg_.position()[i];
  handle(core_->on_joint_state(now_ns, q), nullptr);
}

void FtSensorNode::drain(std::int64_t now_ns) noexcept {
  Batch batch;
  while (true) {
    const std::size_t n = client_->receive_batch();
    for (std::size_t i = 0; i < n; ++i) {
      const RdtClient::Datagram& d = client_->datagram(i);
      std::size_t count = 0;
      const rdt::DecodeError e =
          d.truncated ? rdt::DecodeError::kWrongLength
                      : rdt::decode_records(d.data, d.length, config_.max_records_per_datagram,
                                            records_.data(), count);
      if (e != rdt::DecodeError::kNone) {
        handle(core_->on_malformed(now_ns, d.stamp_ns, e, d.length), &batch);
        continue;
      }
      for (std::size_t k = 0; k < count; ++k) {
        handle(core_->on_record(now_ns, d.stamp_ns, records_[k]), &batch);
      }
    }
    if (n < RdtClient::kBatch) break;
  }
  // Drain and keep the newest: every record went through the core (filter, checks), only
  // the newest result is published.
  if (batch.have) {
    skipped_ += batch.publishable - 1;
    publish_wrench(batch.wrench, true);
  }
}

void FtSensorNode::handle(const FtEvent& ev, Batch* batch) noexcept {
  if (ev.stop) {
    if (!ev.repeat) spdlog::warn("fault: {}", ev.detail);
    latch_.raise(ev.reason, ev.detail, monotonic_ns());
    publish_stop(msg::STOP_CMD_STOP, ev.reason, ev.detail);
    if (health_) health_->set_last_error(ev.detail);
  }
  if (ev.clear) {
    spdlog::info("{}", ev.detail);
    // Also with nothing latched: the first healthy wrench of a process withdraws a request an
    // earlier run left standing (docs/safety.md).
    latch_.set_cause(false, monotonic_ns());
    latch_.take_own_released();
    publish_stop(msg::STOP_CMD_CLEAR_OWN, ev.reason, ev.detail);
  }
  if (ev.resend_start && client_) {
    client_->send(rdt::Command::kStartRealTime, 0);
  }
  if (ev.publish) {
    if (batch != nullptr) {
      batch->have = true;
      batch->wrench = ev.wrench;
      ++batch->publishable;
    } else {
      publish_wrench(ev.wrench, false);
    }
  }
}

void FtSensorNode::publish_wrench(const WrenchOut& w, bool measure_latency) noexcept {
  wrench_msg_.header().stamp_ns(w.stamp_ns);
  wrench_msg_.force({w.value[0], w.value[1], w.value[2]});
  wrench_msg_.torque({w.value[3], w.value[4], w.value[5]});
  wrench_msg_.sensor_status(w.status);
  wrench_msg_.rdt_sequence(w.rdt_sequence);
  wrench_msg_.fault(w.fault);
  if (const char* e = wrench_writer_.write(wrench_msg_)) {
    if (write_errors_++ == 0) spdlog::error("dtr/ft/wrench: {}", e);
    return;
  }
  ++published_;
  rate_.tick(monotonic_ns());
  if (measure_latency) latency_.add(wall_time_ns() - w.stamp_ns);
}

void FtSensorNode::publish_stop(msg::StopCommand command, std::uint8_t reason, const char* detail) noexcept {
  stop_msg_.header().stamp_ns(wall_time_ns());
  stop_msg_.command(command);
  stop_msg_.reason(reason);
  stop_msg_.detail(detail);
  if (const char* e = stop_writer_.write(stop_msg_)) spdlog::error("dtr/safety/stop: {}", e);
}

void FtSensorNode::report(std::int64_t now_ns, bool force) noexcept {
  if (!health_ || !core_) return;
  if (!force && now_ns < next_report_ns_) return;
  next_report_ns_ = now_ns + static_cast<std::int64_t>(config_.health_period_s * 1e9);
  const FtCounters& c = core_->counters();
  const double window_s = rate_.close_window(now_ns);
  if (window_s > 0.0) {
    records_rate_hz_ = static_cast<double>(c.accepted - window_accepted_) / window_s;
    health_->set_loop_rate(rate_.hz());  // the wrenches published per second
  }
  window_accepted_ = c.accepted;
  health_counters_.publish(*health_, *this);
  health_->set_deadline_misses(wrench_writer_.counters().deadline_missed.load());
  health_->maybe_publish(wall_time_ns(), true);
}

}  // namespace dtr::ft
