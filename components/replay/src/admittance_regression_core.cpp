#include "dtr/replay/admittance_regression_core.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "dtr/admittance/admittance_core.hpp"
#include "dtr/admittance/output_messages.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/sample_header.hpp"

namespace dtr::replay {

using namespace dtr::admittance;

namespace {
template <std::size_t N, typename S>
void copy_fixed(std::array<char, N>& out, const S& s) {
  std::snprintf(out.data(), N, "%s", s.c_str());
}
std::string seconds(std::int64_t ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f s", static_cast<double>(ns) * 1e-9);
  return b;
}
}  // namespace

AdmittanceSetup AdmittanceSetup::load(const std::string& config_path, const std::string& lesson_path) {
  AdmittanceSetup s;
  s.config_path = config_path;
  s.config = AdmittanceConfig::load_file(config_path);
  s.lesson_path = lesson_path.empty() ? s.config.lesson : lesson_path;
  s.lesson = LessonPlan::load_file(s.lesson_path);
  s.model = std::make_shared<RobotModel>(RobotModel::load(s.config.urdf));
  s.config.validate_against(*s.model, config_path);
  s.figures = figure_db::FigureDatabase::load_directory(s.config.figures_dir);
  return s;
}

AdmittanceRegressionCore::AdmittanceRegressionCore(const AdmittanceSetup& setup, double lookahead_s,
                                                   std::map<std::uint64_t, int> gains_shift)
    : setup_(setup),
      inputs_{topics::kWrench.name, topics::kJointState.name, topics::kLegTracks.name, topics::kGains.name,
              topics::kStop.name, topics::kJointCommand.name, topics::kCoupleState.name, topics::kHealth.name},
      outputs_{topics::kJointCommand.name, topics::kCoupleState.name, topics::kFigureEvent.name,
               topics::kStop.name},
      lookahead_ns_(static_cast<std::uint64_t>(lookahead_s * 1e9)),
      gains_shift_(std::move(gains_shift)),
      decimation_(setup.config.output.couple_state_decimation) {
  if (decimation_ == 0) decimation_ = 1;
  core_ = std::make_unique<AdmittanceCore>(setup_.config, *setup_.model, setup_.figures, setup_.lesson, kSource);
}

AdmittanceRegressionCore::~AdmittanceRegressionCore() = default;

bool AdmittanceRegressionCore::own_output(const std::string&, const std::uint8_t* data, std::size_t size) const {
  tools::SampleHeaderView h;
  if (!tools::read_sample_header(data, size, h) || h.source != kSource) return false;
  // After the controller announced its shutdown: its clock-driven ramp, not compared.
  if (shutdown_log_ != 0) {
    ++shutdown_outputs_;
    return false;
  }
  return true;
}

bool AdmittanceRegressionCore::startup_output(const std::string& topic, const tools::Value& recorded) const {
  // Outputs of steps before the recording's first command (transient-local history such as
  // figure events, or samples the recorder got before the command): the core cannot have
  // made them. The first command itself is compared before it is fed as the schedule.
  if (!have_first_) return topic != topics::kJointCommand.name;
  const tools::Value* stamp = recorded.find("header.stamp_ns");
  return stamp != nullptr && stamp->as_int() < first_t_;
}

void AdmittanceRegressionCore::feed(const std::string& topic, std::uint64_t log_time_ns, const std::uint8_t* data,
                                    std::size_t size, std::vector<CoreOutput>& out) {
  const std::uint64_t order = ++order_;
  if (!problem_.empty()) return;
  if (topic == topics::kHealth.name) {
    // The controller's health going inactive after it ran: the shutdown ramp starts.
    if (have_first_ && shutdown_log_ == 0 && tools::deserialize_payload(data, size, health_msg_) &&
        std::strcmp(health_msg_.header().source().c_str(), kSource) == 0 && health_msg_.state() == msg::LC_INACTIVE) {
      shutdown_log_ = log_time_ns;
    }
    return;
  }
  if (topic == topics::kJointCommand.name) {
    if (shutdown_log_ != 0) return;  // the shutdown ramp's steps are not replayed
    tools::SampleHeaderView h;
    if (!tools::read_sample_header(data, size, h)) {
      ++undecodable_;
    } else if (h.source == kSource) {
      schedule_.push_back(Scheduled{order, log_time_ns, h.stamp_ns, h.seq});
      if (!have_first_) {
        have_first_ = true;
        first_t_ = h.stamp_ns;
        first_seq_ = h.seq;
      }
    }
  } else if (topic == topics::kCoupleState.name) {
    // The recorded x_dot identifies the joint state of its step (choose_joints).
    tools::SampleHeaderView h;
    if (tools::read_sample_header(data, size, h) && h.source == kSource &&
        tools::deserialize_payload(data, size, couple_msg_)) {
      Axes x{};
      for (std::size_t i = 0; i < kAxes; ++i) x[i] = couple_msg_.x_dot()[i];
      couple_x_dot_[h.seq] = x;
    }
  } else if (topic == topics::kWrench.name) {
    if (!tools::deserialize_payload(data, size, wrench_msg_)) {
      ++undecodable_;
    } else if (validate_message(wrench_msg_) != nullptr) {
      wrench_rejected_.push_back(order);
    } else {
      const msg::Wrench& m = wrench_msg_;
      WrenchData& w = wrenches_[m.header().stamp_ns()];
      w.stamp_ns = m.header().stamp_ns();
      for (std::size_t i = 0; i < 3; ++i) {
        w.force[i] = m.force()[i];
        w.torque[i] = m.torque()[i];
      }
      w.fault = m.fault();
      w.status = m.sensor_status();
      std::snprintf(w.frame.data(), w.frame.size(), "%s", m.frame_id().c_str());
    }
  } else if (topic == topics::kJointState.name) {
    if (!tools::deserialize_payload(data, size, joint_msg_)) {
      ++undecodable_;
    } else {
      const msg::JointState& m = joint_msg_;
      auto& p = joints_.emplace_back();
      p.order = order;
      p.valid = validate_message(m) == nullptr;
      p.sample.stamp_ns = m.header().stamp_ns();
      for (std::size_t i = 0; i < kAxes; ++i) {
        p.sample.position[i] = m.position()[i];
        p.sample.velocity[i] = m.velocity()[i];
        p.sample.drive_state[i] = m.drive_state()[i];
      }
    }
  } else if (topic == topics::kLegTracks.name) {
    if (!tools::deserialize_payload(data, size, legs_msg_)) {
      ++undecodable_;
    } else {
      const msg::LegTracks& m = legs_msg_;
      auto& p = legs_.emplace_back();
      p.order = order;
      p.valid = validate_message(m) == nullptr;
      for (std::size_t i = 0; i < 2; ++i) {
        p.sample.position[i] = m.partner_position()[i];
        p.sample.velocity[i] = m.partner_velocity()[i];
      }
      p.sample.confidence = m.confidence();
    }
  } else if (topic == topics::kGains.name) {
    ++gains_count_;
    if (!tools::deserialize_payload(data, size, gains_msg_)) {
      ++undecodable_;
    } else {
      const msg::AdmittanceGains& m = gains_msg_;
      auto& p = gains_.emplace_back();
      p.order = order;
      p.sample.index = gains_count_ - 1;
      if (auto it = gains_shift_.find(gains_count_ - 1); it != gains_shift_.end()) p.sample.shift = it->second;
      p.valid = validate_message(m) == nullptr;
      for (std::size_t i = 0; i < kAxes; ++i) {
        p.sample.kd[i] = m.kd()[i];
        p.sample.kf[i] = m.kf()[i];
      }
    }
  } else if (topic == topics::kStop.name) {
    ++stop_count_;
    if (!tools::deserialize_payload(data, size, stop_in_msg_)) {
      ++undecodable_;
    } else {
      const msg::StopRequest& m = stop_in_msg_;
      auto& p = stops_.emplace_back();
      p.order = order;
      p.valid = validate_message(m) == nullptr;
      p.sample.index = kStopKey + stop_count_ - 1;
      if (auto it = gains_shift_.find(p.sample.index); it != gains_shift_.end()) p.sample.shift = it->second;
      copy_fixed(p.sample.in.source, m.header().source());
      p.sample.in.active = m.active();
      p.sample.in.reason = m.reason();
      copy_fixed(p.sample.in.detail, m.detail());
    }
  }
  run_ready(log_time_ns, false, out);
}

// The steps within the lookahead of the recording's end: the recording may have stopped
// before their couple state (the command is there: it is the schedule).
void AdmittanceRegressionCore::finish(std::vector<CoreOutput>& out) {
  finishing_ = true;
  run_ready(0, true, out);
}

// Steps in schedule order: a step runs once its wrench is known or the lookahead passed.
void AdmittanceRegressionCore::run_ready(std::uint64_t now_log, bool all, std::vector<CoreOutput>& out) {
  while (!schedule_.empty() && problem_.empty()) {
    const Scheduled s = schedule_.front();
    const bool have_wrench = wrenches_.count(s.t) > 0;
    const bool couple_step = s.seq % decimation_ == 0;
    const bool have_couple = !couple_step || couple_x_dot_.count(s.seq / decimation_) > 0;
    // Every step waits for the lookahead: a gains sample recorded just after the command may
    // belong to it (gains_shift_, gains_suspect()).
    (void)have_couple;
    if (!all && now_log < s.log_time + lookahead_ns_) return;
    schedule_.pop_front();
    if (steps_ > 0 && s.seq != last_seq_ + 1) {
      if (s.seq <= last_seq_) {
        problem_ = "dtr/joints/command of " + std::string(kSource) + ": seq " + std::to_string(s.seq) +
                   " after " + std::to_string(last_seq_) + " (the controller restarted during the recording; "
                   "replay the two runs separately)";
        return;
      }
      // Lost commands: the steps in between are the unused wrench stamps in (t_prev, t) when
      // their number matches; otherwise the run cannot be reproduced.
      const std::uint64_t missing = s.seq - last_seq_ - 1;
      std::vector<std::int64_t> stamps;
      for (auto it = wrenches_.upper_bound(in_.t_ns); it != wrenches_.end() && it->first < s.t; ++it) {
        stamps.push_back(it->first);
      }
      if (stamps.size() != missing) {
        problem_ = "the recording lost " + std::to_string(missing) + " dtr/joints/command sample(s) of " + kSource +
                   " (seq " + std::to_string(last_seq_ + 1) + ".." + std::to_string(s.seq - 1) + ", before t=" +
                   seconds(s.t - first_t_) + " from its first command) and " + std::to_string(stamps.size()) +
                   " recorded wrench(es) lie between the steps around them: the steps in between cannot be "
                   "reconstructed";
        return;
      }
      for (std::size_t i = 0; i < stamps.size(); ++i) {
        lost_steps_ += 1;
        run_step(Scheduled{s.order, s.log_time, stamps[i], last_seq_ + 1}, true, out, false);
      }
    }
    run_step(s, have_wrench, out);
  }
}

void AdmittanceRegressionCore::use_wrench(const WrenchData& m) {
  WrenchInput& w = in_.wrench;
  w.present = true;
  w.stamp_ns = m.stamp_ns;
  w.force = m.force;
  w.torque = m.torque;
  w.fault = m.fault;
  w.status = m.status;
  if (std::strcmp(m.frame.data(), frame_name_.data()) != 0) {
    frame_name_ = m.frame;
    const auto id = setup_.model->frame_id(frame_name_.data());
    frame_id_ = id ? *id : kNoFrame;
  }
  w.frame = frame_id_;
}

// The node's read_inputs(): what its readers hold when the step runs = what the recorder
// received before the command (KEEP_LAST 1 readers: the newest valid sample of each topic;
// stop requests one at a time, up to CoreInputs::kMaxStops per step).
void AdmittanceRegressionCore::use_joints(const JointData& m) {
  JointInput& j = in_.joints;
  j.present = true;
  j.stamp_ns = m.stamp_ns;
  j.position = m.position;
  j.velocity = m.velocity;
  j.drive_state = m.drive_state;
}

// Joint states: joints_[0, joint_next_) were taken (kept as candidates: the node may not
// have received a sample yet that the recorder had), [joint_next_, end) not yet.
void AdmittanceRegressionCore::take_joints(std::size_t upto) {
  bool rejected = false;
  for (; joint_next_ < upto; ++joint_next_) {
    if (!joints_[joint_next_].valid) {
      rejected = true;
      ++rejected_inputs_;
    }
  }
  in_.joints.rejected = rejected;
  while (joint_next_ > kJointHistory) {
    joints_.pop_front();
    --joint_next_;
  }
}

// The newest valid joint state in [0, end), or -1.
long AdmittanceRegressionCore::latest_joints(std::size_t end) const {
  for (std::size_t i = end; i > 0; --i) {
    if (joints_[i - 1].valid) return static_cast<long>(i - 1);
  }
  return -1;
}

// Candidates, most likely first: the latest joint state recorded before the command, the
// ones recorded after it (the node got them before the recorder did), then the earlier ones
// (the node got the later ones after the step). The first whose velocities give the
// recorded x_dot is the one; without a match (or without the recorded couple state) the
// receive order.
void AdmittanceRegressionCore::choose_joints(const Scheduled& s) {
  std::size_t end = joint_next_;
  while (end < joints_.size() && joints_[end].order < s.order) ++end;
  const long def = latest_joints(end);
  long chosen = def;
  auto xd = couple_x_dot_.find(s.seq / decimation_);
  couple_recorded_ = xd != couple_x_dot_.end();
  if (xd != couple_x_dot_.end()) {
    const Axes want = xd->second;
    couple_x_dot_.erase(couple_x_dot_.begin(), std::next(xd));
    const auto& kin = core_->kinematics();
    auto gives = [&](long i) {
      if (i < 0 || !joints_[static_cast<std::size_t>(i)].valid) return false;
      return kin.from_drives(joints_[static_cast<std::size_t>(i)].sample.velocity) == want;
    };
    std::vector<long> order{def};
    for (std::size_t i = end; i < joints_.size(); ++i) order.push_back(static_cast<long>(i));
    for (long i = def - 1; i >= 0; --i) order.push_back(i);
    bool matched = false;
    for (long c : order) {
      if (gives(c)) {
        chosen = c;
        matched = true;
        break;
      }
    }
    if (matched) {
      ++joints_matched_;
      if (chosen != def) ++joints_reordered_;
    } else {
      ++joints_unmatched_;
      chosen = def;
    }
  }
  if (chosen >= 0) use_joints(joints_[static_cast<std::size_t>(chosen)].sample);
  take_joints(chosen >= 0 ? static_cast<std::size_t>(chosen) + 1 : end);
}

void AdmittanceRegressionCore::read_inputs(const Scheduled& s, bool couple_step) {
  if (couple_step) {
    choose_joints(s);
  } else {
    std::size_t end = joint_next_;
    while (end < joints_.size() && joints_[end].order < s.order) ++end;
    const long latest = latest_joints(end);
    // Only a sample not taken yet is new (the node's take_latest returns nothing else).
    if (latest >= static_cast<long>(joint_next_)) use_joints(joints_[static_cast<std::size_t>(latest)].sample);
    take_joints(end);
  }
  read_inputs_others(s.order);
  prev_orders_[1] = prev_orders_[0];
  prev_orders_[0] = s.order;
}

void AdmittanceRegressionCore::read_inputs_others(std::uint64_t before) {
  bool wrench_rejected = false;
  while (!wrench_rejected_.empty() && wrench_rejected_.front() < before) {
    wrench_rejected = true;
    ++rejected_inputs_;
    wrench_rejected_.pop_front();
  }
  in_.wrench.rejected = wrench_rejected;
  in_.gains.fresh = false;
  // A gains sample is delivered at the first step whose command the recorder got after it,
  // moved by its shift: -1 = the step before (command order of the next step), +1 = after.
  auto due = [&](const auto& p) {
    const int sh = p.sample.shift;
    if (sh == 0) return p.order < before;
    if (sh > 0) {
      const std::uint64_t b = sh == 1 ? prev_orders_[0] : prev_orders_[1];
      return b != 0 && p.order < b;
    }
    const std::size_t ahead = static_cast<std::size_t>(-sh) - 1;
    if (ahead >= schedule_.size()) return true;
    return p.order < schedule_[ahead].order;
  };
  while (!gains_.empty() && due(gains_.front())) {
    const auto& p = gains_.front();
    last_gains_index_ = static_cast<long long>(p.sample.index);
    last_gains_seq_ = last_seq_ + 1;
    if (p.valid) {
      in_.gains.fresh = true;
      in_.gains.kd = p.sample.kd;
      in_.gains.kf = p.sample.kf;
    } else {
      ++rejected_inputs_;
    }
    gains_.pop_front();
  }
  in_.legs.fresh = false;
  while (!legs_.empty() && legs_.front().order < before) {
    const auto& p = legs_.front();
    if (p.valid) {
      in_.legs.fresh = true;
      in_.legs.partner_position = p.sample.position;
      in_.legs.partner_velocity = p.sample.velocity;
      in_.legs.confidence = p.sample.confidence;
    } else {
      ++rejected_inputs_;
    }
    legs_.pop_front();
  }
  in_.stop_count = 0;
  while (in_.stop_count < CoreInputs::kMaxStops && !stops_.empty() && due(stops_.front())) {
    const auto& p = stops_.front();
    last_gains_index_ = static_cast<long long>(p.sample.index);
    last_gains_seq_ = last_seq_ + 1;
    if (p.valid) {
      in_.stops[in_.stop_count++] = p.sample.in;
    } else {
      ++rejected_inputs_;
    }
    stops_.pop_front();
  }
}

void AdmittanceRegressionCore::run_step(const Scheduled& s, bool wrench_step, std::vector<CoreOutput>& out,
                                        bool recorded_command) {
  read_inputs(s, s.seq % decimation_ == 0);
  if (wrench_step) {
    auto it = wrenches_.find(s.t);
    use_wrench(it->second);
    // Older wrenches can no longer be the newest of a later step.
    wrenches_.erase(wrenches_.begin(), std::next(it));
  } else {
    ++clock_steps_;
  }
  in_.t_ns = s.t;
  core_->step(in_, out_);
  ++steps_;
  last_seq_ = s.seq;
  publish(s.t, s.seq, out, recorded_command);
}

// The node's step(): what it writes after core_->step(), in its order.
void AdmittanceRegressionCore::publish(std::int64_t t, std::uint64_t step_seq, std::vector<CoreOutput>& out,
                                       bool command) {
  auto emit = [&](const char* topic, auto& sample) {
    sample.header().source(kSource);
    CoreOutput o;
    o.topic = topic;
    if (tools::serialize_payload(sample, o.payload)) out.push_back(std::move(o));
  };
  msg::JointCommand& cmd = cmd_msg_;
  admittance::fill_joint_command(out_, t, cmd);
  cmd.header().seq(step_seq);
  if (command) emit(topics::kJointCommand.name, cmd);  // not for a step whose command the recording lost

  for (std::size_t i = 0; i < out_.events.size(); ++i) {
    const FigureEventData& e = out_.events[i];
    msg::FigureEvent& m = figure_msg_;
    admittance::fill_figure_event(e, t, m);
    m.header().seq(++event_seq_);
    emit(topics::kFigureEvent.name, m);
  }

  if (out_.publish_stop) {
    msg::StopRequest& s = stop_msg_;
    admittance::fill_stop_request(out_, t, s);
    s.header().seq(++stop_seq_);
    emit(topics::kStop.name, s);
  }

  // The node counts its steps from its start: step number = the command's seq.
  if (step_seq % decimation_ == 0 && (!finishing_ || couple_recorded_)) {
    msg::CoupleState& c = couple_msg_;
    admittance::fill_couple_state(out_, t, c);
    c.header().seq(step_seq / decimation_);
    emit(topics::kCoupleState.name, c);
  }
}

long long AdmittanceRegressionCore::shift_suspect(std::uint64_t window) const noexcept {
  // A gains or stop sample recorded (within the lookahead) but not delivered yet: it may
  // belong to the step that differs.
  if (!gains_.empty() && (stops_.empty() || gains_.front().order < stops_.front().order)) {
    return static_cast<long long>(gains_.front().sample.index);
  }
  if (!stops_.empty()) return static_cast<long long>(stops_.front().sample.index);
  if (last_gains_index_ < 0 || last_seq_ > last_gains_seq_ + window) return -1;
  return last_gains_index_;
}

std::string AdmittanceRegressionCore::notes() const {
  std::string s;
  auto add = [&](const std::string& x) { s += (s.empty() ? "" : "; ") + x; };
  if (have_first_) {
    add(std::to_string(steps_) + " step(s) from step " + std::to_string(first_seq_) + " (" +
        std::to_string(clock_steps_) + " on the clock, without a new wrench" +
        (lost_steps_ > 0 ? ", " + std::to_string(lost_steps_) + " whose command the recording lost" : std::string()) +
        ")");
    if (first_seq_ > 1) {
      add("the recording starts at step " + std::to_string(first_seq_) +
          " of the controller (replayed from there: exact while the controller was still waiting for its inputs)");
    }
  } else {
    add("no dtr/joints/command of " + std::string(kSource) + " in the recording: nothing to step on");
  }
  if (joints_matched_ + joints_unmatched_ > 0) {
    add("joint state of " + std::to_string(joints_matched_) + " couple-state step(s) identified by x_dot (" +
        std::to_string(joints_reordered_) + " not the latest recorded before the command), " +
        std::to_string(joints_unmatched_) + " without a match");
  }
  for (const auto& [g, sh] : gains_shift_) {
    add(std::string(g >= kStopKey ? "dtr/safety/stop" : "dtr/coach/gains") + " sample #" +
        std::to_string((g >= kStopKey ? g - kStopKey : g) + 1) + " delivered " + std::to_string(sh < 0 ? -sh : sh) +
        " step(s) " + (sh < 0 ? "before" : "after") + " the first command the recorder received after it "
        "(found by trying: the controller does not publish which step took it)");
  }
  if (shutdown_log_ != 0) {
    add("the controller announced its shutdown at log time " + std::to_string(shutdown_log_) + " ns: " +
        std::to_string(shutdown_outputs_) + " output(s) of its clock-driven stop ramp after it not compared");
  }
  if (rejected_inputs_ > 0) add(std::to_string(rejected_inputs_) + " recorded input(s) failed validation");
  if (undecodable_ > 0) add(std::to_string(undecodable_) + " input(s) did not decode");
  return s;
}

}  // namespace dtr::replay
