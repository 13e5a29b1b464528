// The DDS shell of dtr-admittance: wires the AdmittanceCore to the topics. The loop runs on
// each dtr/ft/wrench sample (1 kHz) with the sample's source time; without wrench samples it
// keeps stepping on the clock (so a lost sensor ramps the robot to a stop), with the time
// base continued from the last wrench stamp. Inputs take effect at the first step after they
// arrive (InputMailbox); what each step used goes out on dtr/admittance/inputs, which
// dtr-replay --regression feeds back into the core.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "admittance_commands.hpp"
#include "dtr/admittance/admittance_core.hpp"
#include "dtr/admittance/input_messages.hpp"
#include "dtr/admittance/input_mailbox.hpp"
#include "dtr/admittance/output_messages.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/rate_meter.hpp"
#include "dtr/common/topics.hpp"

namespace dtr::admittance::cli {
namespace {

constexpr const char* kName = identity::kAdmittance;
// Source of the stop request the controller gives itself on SIGINT/SIGTERM (an input of the
// shutdown ramp's first step, recorded with it on dtr/admittance/inputs).
constexpr const char* kShutdownStopSource = "admittance-shutdown";

template <std::size_t N, typename S>
void copy_fixed(std::array<char, N>& out, const S& s) {
  std::snprintf(out.data(), N, "%s", s.c_str());
}

class AdmittanceNode : public Component {
 public:
  AdmittanceNode(const CommonOptions& common, const RunOptions& opts)
      : common_(common), opts_(opts) {}
  const char* name() const noexcept override { return kName; }

  void configure() override {
    cfg_ = AdmittanceConfig::load_file(common_.config);
    const std::string lesson_path = opts_.lesson.empty() ? cfg_.lesson : opts_.lesson;
    lesson_ = LessonPlan::load_file(lesson_path);
    model_ = std::make_unique<RobotModel>(RobotModel::load(cfg_.urdf));
    cfg_.validate_against(*model_, common_.config);
    figures_ = figure_db::FigureDatabase::load_directory(cfg_.figures_dir);
    core_ = std::make_unique<AdmittanceCore>(cfg_, *model_, figures_, lesson_, kName);

    participant_ = std::make_unique<Participant>(common_.dds(kName));
    // Without the readers' DDS deadline (profiles *_nodeadline, docs/performance.md): the
    // core checks every input's age itself and nobody counts those misses.
    wrench_r_ = participant_->make_reader<msg::Wrench>(topics::kWrench.name, "dtr_stream_5ms_nodeadline");
    joints_r_ = participant_->make_reader<msg::JointState>(topics::kJointState.name, "dtr_stream_20ms_nodeadline");
    legs_r_ = participant_->make_reader<msg::LegTracks>(topics::kLegTracks.name, "dtr_stream_100ms_nodeadline");
    gains_r_ = participant_->make_reader<msg::AdmittanceGains>(topics::kGains);
    stop_r_ = participant_->make_reader<msg::StopRequest>(topics::kStop);
    operator_r_ = participant_->make_reader<msg::StopRequest>(topics::kOperatorStop);
    command_w_ = participant_->make_writer<msg::JointCommand>(topics::kJointCommand);
    couple_w_ = participant_->make_writer<msg::CoupleState>(topics::kCoupleState);
    figure_w_ = participant_->make_writer<msg::FigureEvent>(topics::kFigureEvent);
    stop_w_ = participant_->make_writer<msg::StopRequest>(topics::kStop);
    inputs_w_ = participant_->make_writer<msg::AdmittanceStepInputs>(topics::kAdmittanceInputs);
    health_ = std::make_unique<HealthReporter>(*participant_, kName, cfg_.rate_hz,
                                               cfg_.output.health_period_s);
    // The health counters on dtr/health (names relied on by tools, the fault matrix, docs).
    // inputs_lost: joint-state and leg-track samples the reader never got (seq gaps).
    using C = HealthCounter<AdmittanceNode>;
    static const C kHealthCounters[] = {
        {"steps", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.steps_); }},
        {"state", [](const AdmittanceNode& n) noexcept { return static_cast<double>(static_cast<int>(n.out_.state)); }},
        {"own_stops", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.core_->counters().own_stops); }},
        {"gains_refused", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.core_->counters().gains_refused); }},
        {"gains_accepted", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.core_->counters().gains_accepted); }},
        {"time_scale", [](const AdmittanceNode& n) noexcept { return n.out_.time_scale; }},
        {"force_ratio", [](const AdmittanceNode& n) noexcept { return n.out_.force_ratio; }},
        {"figure_index", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.out_.figure_index); }},
        {"kh_x", [](const AdmittanceNode& n) noexcept { return n.core_->estimator().kh()[0]; }},
        {"dh_x", [](const AdmittanceNode& n) noexcept { return n.core_->estimator().dh()[0]; }},
        {"limited_steps", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.core_->counters().limited_steps); }},
        {"wrench_rejected", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.wrench_rejected_seen_); }},
        {"joints_rejected", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.joints_rejected_seen_); }},
        {"publish_errors", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.publish_errors_); }},
        {"clock_steps", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.clock_steps_); }},
        {"inputs_lost", [](const AdmittanceNode& n) noexcept { return static_cast<double>(n.joints_missed_ + n.legs_missed_); }},
    };
    health_counters_ = HealthCounters<AdmittanceNode>(kHealthCounters);
    health_counters_.register_on(*health_);
    spdlog::info("dtr-admittance: {} mode, lesson {} ({} figures at {} bars/min, student {}), "
                 "figures from {}",
                 mode_name(cfg_.mode), lesson_path, core_->motion_generator().lesson_length(),
                 lesson_.tempo_bars_per_min, lesson_.student_name, cfg_.figures_dir);
  }

  void activate() override {
    // A request a previous run of this controller left standing is withdrawn (docs/safety.md:
    // every stop source clears its own on start).
    stop_out_msg_.header().stamp_ns(wall_time_ns());
    stop_out_msg_.command(msg::STOP_CMD_CLEAR_OWN);
    stop_out_msg_.reason(msg::STOP_NONE);
    stop_out_msg_.detail("dtr-admittance started");
    count_error(stop_w_.write(stop_out_msg_));
    health_->set_state(msg::LC_ACTIVE);
    last_step_mono_ = monotonic_ns();
  }

  int run() override {
    ReadLoop loop;
    loop.on_data(wrench_r_, [this] { on_wrench(); });
    loop.run(std::chrono::milliseconds(1), [] { return !StopSignal::requested(); },
             [this] { on_idle(); });
    shutdown_ramp();
    return 0;
  }

  void deactivate() noexcept override {
    if (!command_w_.raw()) return;
    // The servo is told to stop, whatever the ramp achieved. These commands come from no
    // step (no dtr/admittance/inputs sample has their seq): dtr-replay notes them.
    msg::JointCommand cmd;
    cmd.header().stamp_ns(time_now());
    cmd.mode(msg::MODE_VELOCITY);
    cmd.stop(true);
    for (int i = 0; i < 3; ++i) command_w_.write(cmd);
    if (health_) {
      health_->set_state(msg::LC_FINALIZED);
      health_->maybe_publish(monotonic_ns(), true);
    }
  }

 private:
  // Time base: the last wrench stamp, continued by the monotonic clock since it arrived.
  std::int64_t time_now() const noexcept {
    if (!have_wrench_time_) return wall_time_ns();
    return last_wrench_stamp_ + (monotonic_ns() - last_wrench_mono_);
  }

  void on_wrench() noexcept {
    const std::size_t n = wrench_r_.take_latest(wrench_msg_);
    if (n == 0) {
      // Only rejected samples: the step reports it.
      if (wrench_r_.counters().rejected.load() != wrench_rejected_seen_) step(time_now());
      return;
    }
    on_wrench_sample();
    step(last_wrench_stamp_);
  }

  // The wrench in wrench_msg_ into the core's inputs.
  void on_wrench_sample() noexcept {
    have_wrench_time_ = true;
    last_wrench_stamp_ = wrench_msg_.header().stamp_ns();
    last_wrench_mono_ = monotonic_ns();
    WrenchInput& w = inputs_.wrench;
    w.present = true;
    w.stamp_ns = wrench_msg_.header().stamp_ns();
    for (std::size_t i = 0; i < 3; ++i) {
      w.force[i] = wrench_msg_.force()[i];
      w.torque[i] = wrench_msg_.torque()[i];
    }
    w.fault = wrench_msg_.fault();
    w.status = wrench_msg_.sensor_status();
    if (!(wrench_msg_.frame_id() == frame_name_)) {
      frame_name_ = wrench_msg_.frame_id();
      const auto id = model_->frame_id(frame_name_.c_str());
      frame_id_ = id ? *id : kNoFrame;
    }
    w.frame = frame_id_;
  }

  void on_idle() noexcept {
    const std::int64_t now = monotonic_ns();
    const auto period = static_cast<std::int64_t>(2.0e9 / cfg_.rate_hz);
    if (now - last_step_mono_ >= period) {
      ++clock_steps_;
      step(time_now());
    }
    health_->maybe_publish(now);
  }

  // Takes every new sample into the mailbox, then what arrived into the step's inputs: the
  // newest of each topic, every stop request (InputMailbox).
  void read_inputs() noexcept {
    while (joints_r_.take(joint_msg_)) {
      count_gap(last_joint_seq_, joint_msg_.header().seq(), joints_missed_);
      mailbox_.put_joints(joint_input(joint_msg_));
    }
    const std::uint64_t wr = wrench_r_.counters().rejected.load();
    inputs_.wrench.rejected = wr != wrench_rejected_seen_;
    wrench_rejected_seen_ = wr;
    const std::uint64_t jr = joints_r_.counters().rejected.load();
    inputs_.joints.rejected = jr != joints_rejected_seen_;
    joints_rejected_seen_ = jr;
    while (gains_r_.take(gains_msg_)) mailbox_.put_gains(gains_msg_.header().stamp_ns(), gains_input(gains_msg_));
    while (legs_r_.take(legs_msg_)) {
      count_gap(last_legs_seq_, legs_msg_.header().seq(), legs_missed_);
      mailbox_.put_legs(legs_input(legs_msg_));
    }
    // The operator's requests come on its own topic (docs/security.md); a release claiming
    // to be the operator on dtr/safety/stop is a forgery and is dropped.
    for (auto [reader, channel] : {std::pair{&stop_r_, StopChannel::stop_topic},
                                   std::pair{&operator_r_, StopChannel::operator_topic}}) {
    while (reader->take(stop_msg_)) {
      if (const char* why = admit_stop_request(stop_msg_, channel)) {
        spdlog::warn("dtr-admittance: {}", why);
        health_->set_last_error(why);
        continue;
      }
      const StopInput s = stop_input(stop_msg_);
      if (std::strcmp(s.source.data(), kName) != 0) {
        spdlog::warn("dtr-admittance: stop request from {}: {} {} ({})", s.source.data(),
                     stop_command_name(s.command), stop_reason_name(s.reason), s.detail.data());
      }
      mailbox_.put_stop(s);  // acts at the next step
    }
    }
    mailbox_.take(inputs_);
    if (joints_missed_ + legs_missed_ != missed_seen_) {
      // A best-effort sample this reader never got: the controller went on with the newest it
      // had (dtr/admittance/inputs records what each step used, so a replay is still exact).
      missed_seen_ = joints_missed_ + legs_missed_;
      spdlog::warn("dtr-admittance: samples lost before reaching the controller (seq gaps): {} joint "
                   "state(s), {} leg track(s) so far", joints_missed_, legs_missed_);
    }
    const InputMailbox::Counters& k = mailbox_.counters();
    if (k.overflow != overflow_seen_) {
      overflow_seen_ = k.overflow;
      std::snprintf(schedule_problem_.data(), schedule_problem_.size(),
                    "inputs: %llu stop request(s) dropped (more than %zu waiting for a step): stopping",
                    static_cast<unsigned long long>(k.overflow), InputMailbox::kStopCapacity);
      spdlog::warn("dtr-admittance: {}", schedule_problem_.data());
      health_->set_last_error(schedule_problem_.data());
    }
  }

  // Per-writer seq: a jump is a lost sample (a writer restart, seq going back, is not).
  // Counted once the lesson runs: while the controller waits for its inputs (start-up,
  // DDS matching) its readers are not drained in time and the gaps mean nothing.
  void count_gap(std::uint64_t& last, std::uint64_t seq, std::uint64_t& missed) noexcept {
    if (last != 0 && seq > last + 1 && core_->state() != CoreState::waiting) missed += seq - last - 1;
    last = seq;
  }

  void count_error(const char* e) noexcept {
    if (e == nullptr) return;
    ++publish_errors_;
    health_->set_last_error(e);
  }

  void step(std::int64_t t) noexcept {
    last_step_mono_ = monotonic_ns();
    read_inputs();
    inputs_.t_ns = t;
    core_->step(inputs_, out_);
    ++steps_;

    fill_joint_command(out_, t, command_msg_);
    count_error(command_w_.write(command_msg_));
    // What this step used (its seq is the command's: one of each per step).
    step_inputs_message(inputs_, inputs_msg_);
    count_error(inputs_w_.write(inputs_msg_));

    for (std::size_t i = 0; i < out_.events.size(); ++i) {
      const FigureEventData& e = out_.events[i];
      fill_figure_event(e, t, figure_msg_);
      count_error(figure_w_.write(figure_msg_));
      if (e.kind == msg::FIGURE_START) {
        spdlog::info("dtr-admittance: figure {} ({}, practice {}) starts", e.figure_index,
                     figure_name(e.figure), e.practice_index);
      } else if (e.kind == msg::LESSON_END) {
        spdlog::info("dtr-admittance: lesson ends after {} figures", e.figure_index + 1);
      }
    }

    if (out_.publish_stop) {
      fill_stop_request(out_, t, stop_out_msg_);
      count_error(stop_w_.write(stop_out_msg_));
      if (out_.stop_command == msg::STOP_CMD_STOP) {
        spdlog::error("dtr-admittance: stop: {}: {}", stop_reason_name(out_.stop_reason),
                      out_.stop_detail.data());
        health_->set_last_error(out_.stop_detail.data());
      } else {
        spdlog::warn("dtr-admittance: own stop {}", out_.stop_detail.data());
      }
    }
    if (out_.gains_decided) {
      if (out_.gains_accepted) {
        spdlog::info("dtr-admittance: {}", out_.gains_reason.data());
      } else {
        spdlog::warn("dtr-admittance: {}", out_.gains_reason.data());
        health_->set_last_error(out_.gains_reason.data());
      }
    }
    const StopLatch& latch = core_->stops();
    if (latch.resets() != resets_seen_) {
      resets_seen_ = latch.resets();
      spdlog::info("dtr-admittance: operator reset");
    }
    if (latch.resets_refused() != refused_seen_) {
      refused_seen_ = latch.resets_refused();
      spdlog::warn("dtr-admittance: {}", latch.refusal());
      health_->set_last_error(latch.refusal());
    }

    if (++decimation_ >= cfg_.output.couple_state_decimation) {
      decimation_ = 0;
      fill_couple_state(out_, t, couple_msg_);
      count_error(couple_w_.write(couple_msg_));
    }

    health_counters_.publish(*health_, *this);
    rate_.tick(last_step_mono_);
    health_->set_loop_rate(rate_.hz());
  }

  // On SIGINT/SIGTERM: an operator stop for ourselves, ramped to zero (at most 3 s), so the
  // robot is never left moving; inputs keep being read so the core sees fresh data. The
  // ramp's steps are steps like any other (their inputs recorded, the stop among them).
  void shutdown_ramp() noexcept {
    spdlog::info("dtr-admittance: shutting down: ramping to zero");
    health_->set_state(msg::LC_INACTIVE);
    StopInput s;
    std::snprintf(s.source.data(), s.source.size(), "%s", kShutdownStopSource);
    s.command = msg::STOP_CMD_STOP;
    s.reason = msg::STOP_OPERATOR;
    std::snprintf(s.detail.data(), s.detail.size(), "%s", "dtr-admittance shutting down");
    mailbox_.put_stop(s);
    const std::int64_t t0 = monotonic_ns();
    while (monotonic_ns() - t0 < 3'000'000'000LL) {
      if (wrench_r_.take_latest(wrench_msg_) > 0) on_wrench_sample();
      step(time_now());
      if (out_.state == CoreState::stopped || out_.state == CoreState::waiting) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }


  CommonOptions common_;
  RunOptions opts_;
  AdmittanceConfig cfg_;
  LessonPlan lesson_;
  std::unique_ptr<RobotModel> model_;
  figure_db::FigureDatabase figures_;
  std::unique_ptr<AdmittanceCore> core_;
  std::unique_ptr<Participant> participant_;
  Reader<msg::Wrench> wrench_r_;
  Reader<msg::JointState> joints_r_;
  Reader<msg::LegTracks> legs_r_;
  Reader<msg::AdmittanceGains> gains_r_;
  Reader<msg::StopRequest> stop_r_;
  Reader<msg::StopRequest> operator_r_;  // dtr/safety/operator (docs/security.md)
  Writer<msg::JointCommand> command_w_;
  Writer<msg::CoupleState> couple_w_;
  Writer<msg::FigureEvent> figure_w_;
  Writer<msg::StopRequest> stop_w_;
  Writer<msg::AdmittanceStepInputs> inputs_w_;
  std::unique_ptr<HealthReporter> health_;
  HealthCounters<AdmittanceNode> health_counters_;

  InputMailbox mailbox_;
  std::uint64_t last_joint_seq_ = 0;
  std::uint64_t last_legs_seq_ = 0;
  std::uint64_t joints_missed_ = 0;
  std::uint64_t legs_missed_ = 0;
  std::uint64_t missed_seen_ = 0;
  std::uint64_t overflow_seen_ = 0;
  std::array<char, 224> schedule_problem_{};
  CoreInputs inputs_{};
  CoreOutputs out_{};
  msg::Wrench wrench_msg_;
  msg::JointState joint_msg_;
  msg::LegTracks legs_msg_;
  msg::AdmittanceGains gains_msg_;
  msg::StopRequest stop_msg_;
  msg::StopRequest stop_out_msg_;
  msg::JointCommand command_msg_;
  msg::CoupleState couple_msg_;
  msg::FigureEvent figure_msg_;
  msg::AdmittanceStepInputs inputs_msg_;
  eprosima::fastrtps::fixed_string<31> frame_name_;
  std::size_t frame_id_ = kNoFrame;
  bool have_wrench_time_ = false;
  std::int64_t last_wrench_stamp_ = 0;
  std::int64_t last_wrench_mono_ = 0;
  std::int64_t last_step_mono_ = 0;
  std::uint64_t wrench_rejected_seen_ = 0;
  std::uint64_t joints_rejected_seen_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t clock_steps_ = 0;
  std::uint64_t publish_errors_ = 0;
  unsigned decimation_ = 0;
  std::uint64_t resets_seen_ = 0;
  std::uint64_t refused_seen_ = 0;
  RateMeter rate_{0.0, 1.0};  // steps per second, over windows of 1 s
};

}  // namespace

int run_node(const CommonOptions& common, const RunOptions& opts) {
  AdmittanceNode node(common, opts);
  return run_component(node);
}

}  // namespace dtr::admittance::cli
