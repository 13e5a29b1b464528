#include "joint_servo_node.hpp"

#include <poll.h>

#include <cstdio>
#include <stdexcept>

#include "dtr/canopen/bus_address.hpp"
#include "dtr/common/log.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/topics.hpp"

namespace dtr::joint_servo {

// The health counters on dtr/health (names relied on by tools, the fault matrix and docs).
double JointServoNode::transport_sum(const JointServoNode& n,
                                     const std::atomic<std::uint64_t> canopen::TransportCounters::*field) noexcept {
  std::uint64_t sum = 0;
  for (const auto& t : n.transports_) sum += (t->counters().*field).load();
  return static_cast<double>(sum);
}

#define DTR_SERVO_COUNTER(name, field)                                                                   \
  HealthCounter<JointServoNode> {                                                                        \
    name, [](const JointServoNode& n) noexcept { return static_cast<double>(n.master_->counters().field); } \
  }
#define DTR_TRANSPORT_COUNTER(name, field)                                                              \
  HealthCounter<JointServoNode> {                                                                       \
    name, [](const JointServoNode& n) noexcept { return transport_sum(n, &canopen::TransportCounters::field); } \
  }
const HealthCounter<JointServoNode> JointServoNode::kHealthCounters[] = {
    DTR_SERVO_COUNTER("cycles", cycles),
    DTR_SERVO_COUNTER("commands", commands),
    DTR_SERVO_COUNTER("stops", stops),
    DTR_SERVO_COUNTER("tpdo_missed", tpdo_missed),
    DTR_SERVO_COUNTER("emcy", emcy),
    DTR_SERVO_COUNTER("heartbeats_lost", heartbeats_lost),
    DTR_SERVO_COUNTER("bus_errors", bus_errors),
    DTR_SERVO_COUNTER("error_passive", error_passive),
    DTR_SERVO_COUNTER("resets", resets),
    DTR_SERVO_COUNTER("clamped_targets", clamped_targets),
    DTR_SERVO_COUNTER("invalid_commands", invalid_commands),
    DTR_SERVO_COUNTER("reboots", reboots),
    DTR_TRANSPORT_COUNTER("tx_frames", tx_frames),
    DTR_TRANSPORT_COUNTER("rx_frames", rx_frames),
    DTR_TRANSPORT_COUNTER("rx_malformed", rx_malformed),
    DTR_TRANSPORT_COUNTER("tx_dropped", tx_dropped),
    DTR_SERVO_COUNTER("stale_feedback", stale_feedback),
    DTR_SERVO_COUNTER("master_heartbeats", master_heartbeats),
};
#undef DTR_SERVO_COUNTER
#undef DTR_TRANSPORT_COUNTER

using namespace dtr::canopen;

void JointServoNode::configure() {
  config_ = JointServoConfig::load(options_.config);
  apply_bus_overrides(config_, bus_args_, options_.config);
  const BusLoadReport load = bus_load_report(config_, options_.config);
  for (const std::string& line : load.lines) {
    std::printf("dtr-joint-servo: %s\n", line.c_str());
    spdlog::info("{}", line);
  }
  std::fflush(stdout);
  if (!load.error.empty()) throw std::runtime_error(load.error);
  master_ = std::make_unique<ServoMaster>(config_, identity::kJointServo);
  for (const std::string& b : config_.buses) {
    transports_.push_back(open_transport(BusAddress::parse(b)));
    transport_failed_.push_back(false);
  }
  participant_ = std::make_unique<Participant>(options_.dds(identity::kJointServo));
  command_reader_ = participant_->make_reader<msg::JointCommand>(topics::kJointCommand);
  stop_reader_ = participant_->make_reader<msg::StopRequest>(topics::kStop);
  // Volatile: only the operator's requests sent while this servo runs. The topic is transient
  // local, and the operator's last request is usually a RESET: replayed to a restarted servo
  // it would release the stop the servo starts with (a restart would re-enable without a
  // reset). The operator's standing STOP needs no replay: the servo starts stopped anyway,
  // and only the operator's next RESET (which also releases that STOP) lets it move.
  operator_reader_ = participant_->make_reader<msg::StopRequest>(topics::kOperatorStop.name, "dtr_latched_volatile");
  state_writer_ = participant_->make_writer<msg::JointState>(topics::kJointState);
  stop_writer_ = participant_->make_writer<msg::StopRequest>(topics::kStop);
  health_ = std::make_unique<HealthReporter>(*participant_, identity::kJointServo, config_.cycle_hz);
  // The servo starts stopped until the operator's reset (ServoMaster): its STOP replaces the
  // request a previous run left standing (docs/safety.md), so the controller holds meanwhile.
  publish_outputs();
  health_counters_ = HealthCounters<JointServoNode>(kHealthCounters);
  health_counters_.register_on(*health_);
  health_->set_state(msg::LC_INACTIVE);
}

void JointServoNode::wait_frames(std::int64_t until_ns) noexcept {
  pollfd p[kMaxBuses];
  std::size_t n = 0;
  for (const auto& t : transports_) p[n++] = pollfd{t->fd(), POLLIN, 0};
  const std::int64_t wait = std::max<std::int64_t>(0, until_ns - monotonic_ns());
  timespec ts{static_cast<time_t>(wait / 1000000000), static_cast<long>(wait % 1000000000)};
  ppoll(p, n, &ts, nullptr);
}

void JointServoNode::receive_frames(std::int64_t now) noexcept {
  for (std::size_t b = 0; b < transports_.size(); ++b) {
    CanFrame f;
    for (int guard = 0; guard < 4096; ++guard) {
      const TransportStatus st = transports_[b]->receive(f);
      if (st == TransportStatus::kWouldBlock) break;
      if (st == TransportStatus::kMalformed) {  // counted by the transport; logged sparsely
        const std::uint64_t n = transports_[b]->counters().rx_malformed.load();
        if (n == 1 || n % 1000 == 0) {
          spdlog::warn("{}: malformed datagram dropped ({}; {} so far)", transports_[b]->address(),
                       transports_[b]->last_error(), n);
        }
        continue;
      }
      if (st == TransportStatus::kError) {
        if (!transport_failed_[b]) {
          transport_failed_[b] = true;
          master_->on_transport_error(static_cast<int>(b), transports_[b]->last_error(), now);
        }
        break;
      }
      master_->on_frame(static_cast<int>(b), f, now);
    }
  }
}

void JointServoNode::take_dds_inputs(std::int64_t now) noexcept {
  // The operator's requests come on its own topic (docs/security.md); a release claiming to
  // be the operator on dtr/safety/stop is a forgery and is dropped.
  while (stop_reader_.take(stop_in_)) {
    if (admit_stop_request(stop_in_, StopChannel::stop_topic) == nullptr) {
      master_->on_stop_request(stop_in_, now);
    } else {
      ++forged_releases_;
    }
  }
  while (operator_reader_.take(stop_in_)) {
    admit_stop_request(stop_in_, StopChannel::operator_topic);
    master_->on_stop_request(stop_in_, now);
  }
  if (command_reader_.take_latest(command_) > 0) master_->on_command(command_, now);
}

void JointServoNode::flush_frames(std::int64_t now) noexcept {
  for (std::size_t b = 0; b < transports_.size(); ++b) {
    FrameQueue& q = master_->tx(static_cast<int>(b));
    CanFrame f;
    while (q.pop(f)) {
      const TransportStatus st = transports_[b]->send(f);
      if (st == TransportStatus::kError && !transport_failed_[b]) {
        transport_failed_[b] = true;
        master_->on_transport_error(static_cast<int>(b), transports_[b]->last_error(), now);
      }
    }
    if (master_->take_bus_recovery_request(static_cast<int>(b)) || transport_failed_[b]) {
      if (transports_[b]->recover()) {
        if (transport_failed_[b]) spdlog::info("{}: transport recovered", transports_[b]->address());
        transport_failed_[b] = false;
      } else {
        spdlog::warn("{}: recovery failed: {}", transports_[b]->address(), transports_[b]->last_error());
      }
    }
  }
}

void JointServoNode::log_events() noexcept {
  ServoEvent e;
  while (master_->pop_event(e)) {
    switch (e.level) {
      case ServoEvent::Level::kDebug: spdlog::debug("{}", e.text); break;
      case ServoEvent::Level::kInfo: spdlog::info("{}", e.text); break;
      case ServoEvent::Level::kWarn: spdlog::warn("{}", e.text); break;
      case ServoEvent::Level::kError: spdlog::error("{}", e.text); break;
    }
  }
}

void JointServoNode::publish_outputs() noexcept {
  StopEvent s;
  while (master_->pop_stop_event(s)) {
    stop_out_.header().stamp_ns(wall_time_ns());
    stop_out_.command(s.command);
    stop_out_.reason(s.reason);
    stop_out_.detail(s.detail);
    if (const char* e = stop_writer_.write(stop_out_)) spdlog::error("stop request not published: {}", e);
    if (s.command == msg::STOP_CMD_STOP && health_) health_->set_last_error(s.detail);
  }
  log_events();
}

void JointServoNode::activate() {
  const std::int64_t period = static_cast<std::int64_t>(1e9 / config_.cycle_hz);
  const std::int64_t start = monotonic_ns();
  // Boot: answers are handled as they arrive (SDO round trips are not cycle-bound).
  const std::int64_t limit = start + static_cast<std::int64_t>((config_.bootup_timeout_s + 20.0) * 1e9);
  std::int64_t next = start;
  while (master_->boot_status() == BootStatus::kBooting && !StopSignal::requested()) {
    const std::int64_t now = monotonic_ns();
    if (now > limit) throw std::runtime_error("boot of the drives did not finish in time");
    receive_frames(now);
    flush_frames(now);
    if (now >= next) {
      next += period;
      take_dds_inputs(now);
      master_->step(now, wall_time_ns());
      flush_frames(now);
    }
    log_events();
    wait_frames(std::min(next, monotonic_ns() + 1000000));
  }
  log_events();
  if (master_->boot_status() == BootStatus::kFailed) {
    throw std::runtime_error(std::string("drive boot failed: ") + master_->boot_error());
  }
  health_->set_state(msg::LC_ACTIVE);
  spdlog::info("running: SYNC at {} Hz on {} bus(es); waiting for joint commands", config_.cycle_hz,
               config_.buses.size());
}

int JointServoNode::run() {
  PeriodicLoop loop(1.0 / config_.cycle_hz);
  while (!StopSignal::requested()) {
    const std::int64_t now = loop.wait_next();
    if (StopSignal::requested()) break;
    receive_frames(now);
    take_dds_inputs(now);
    master_->step(now, wall_time_ns());
    flush_frames(now);
    if (master_->boot_status() == BootStatus::kReady) {
      state_out_ = master_->joint_state();
      if (const char* e = state_writer_.write(state_out_)) spdlog::error("joint state not published: {}", e);
    }
    publish_outputs();
    health_counters_.publish(*health_, *this);
    const LoopStatistics st = loop.statistics();
    if (st.mean_period_s > 0) health_->set_loop_rate(1.0 / st.mean_period_s);
    health_->set_deadline_misses(st.overruns + command_reader_.counters().deadline_missed.load());
    health_->maybe_publish(wall_time_ns());
  }
  return 0;
}

void JointServoNode::deactivate() noexcept {
  if (!master_) return;
  master_->request_shutdown();
  const std::int64_t period = static_cast<std::int64_t>(1e9 / config_.cycle_hz);
  const std::int64_t limit = monotonic_ns() + 3000000000LL;
  std::int64_t next = monotonic_ns();
  while (!master_->shutdown_complete() && monotonic_ns() < limit) {
    const std::int64_t now = monotonic_ns();
    receive_frames(now);
    flush_frames(now);
    if (now >= next) {
      next += period;
      master_->step(now, wall_time_ns());
      flush_frames(now);
      if (master_->boot_status() == BootStatus::kReady) {
        state_out_ = master_->joint_state();
        state_writer_.write(state_out_);
      }
    }
    publish_outputs();
    wait_frames(next);
  }
  publish_outputs();
  if (health_) {
    health_->set_state(msg::LC_FINALIZED);
    health_->maybe_publish(wall_time_ns(), true);
  }
}

}  // namespace dtr::joint_servo
