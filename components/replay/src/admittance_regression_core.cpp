#include "dtr/replay/admittance_regression_core.hpp"

#include <cstdio>

#include "dtr/admittance/admittance_core.hpp"
#include "dtr/admittance/input_messages.hpp"
#include "dtr/admittance/output_messages.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/sample_header.hpp"

namespace dtr::replay {

using namespace dtr::admittance;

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

AdmittanceRegressionCore::AdmittanceRegressionCore(const AdmittanceSetup& setup)
    : setup_(setup),
      inputs_{topics::kAdmittanceInputs.name},
      outputs_{topics::kJointCommand.name, topics::kCoupleState.name, topics::kFigureEvent.name,
               topics::kStop.name},
      decimation_(setup.config.output.couple_state_decimation) {
  if (decimation_ == 0) decimation_ = 1;
  core_ = std::make_unique<AdmittanceCore>(setup_.config, *setup_.model, setup_.figures, setup_.lesson, kSource);
}

AdmittanceRegressionCore::~AdmittanceRegressionCore() = default;

bool AdmittanceRegressionCore::own_output(const std::string& topic, const std::uint8_t* data, std::size_t size) const {
  tools::SampleHeaderView h;
  if (!tools::read_sample_header(data, size, h) || h.source != kSource) return false;
  // The node's first stop request is the CLEAR_OWN it writes when it starts, before any step.
  return !(topic == topics::kStop.name && h.seq == 1);
}

void AdmittanceRegressionCore::feed(const std::string& topic, std::uint64_t, const std::uint8_t* data,
                                    std::size_t size, std::vector<CoreOutput>& out) {
  if (!problem_.empty() || topic != topics::kAdmittanceInputs.name) return;
  tools::SampleHeaderView h;
  if (!tools::read_sample_header(data, size, h)) {
    ++undecodable_;
    return;
  }
  if (h.source != kSource) {
    ++others_;
    return;
  }
  if (!tools::deserialize_payload(data, size, inputs_msg_) || !core_inputs(inputs_msg_, in_)) {
    problem_ = "step " + std::to_string(h.seq) + ": its dtr/admittance/inputs sample does not decode";
    return;
  }
  const std::uint64_t seq = inputs_msg_.header().seq();
  if (steps_ > 0 && seq != last_seq_ + 1) {
    if (seq <= last_seq_) {
      problem_ = "dtr/admittance/inputs of " + std::string(kSource) + ": seq " + std::to_string(seq) + " after " +
                 std::to_string(last_seq_) + " (the controller restarted during the recording; replay the two runs "
                 "separately)";
    } else {
      problem_ = "the recording lost the inputs of step(s) " + std::to_string(last_seq_ + 1) + ".." +
                 std::to_string(seq - 1) + " (dtr/admittance/inputs): the core cannot go on past step " +
                 std::to_string(last_seq_) + " (the recorder fell more than the topic's history behind)";
    }
    return;
  }
  if (steps_ == 0) first_seq_ = seq;
  core_->step(in_, out_);
  ++steps_;
  last_seq_ = seq;
  publish(in_.t_ns, seq, out);
}

// The node's step(): what it writes after core_->step(), in its order, with the seq its
// writers give them.
void AdmittanceRegressionCore::publish(std::int64_t t, std::uint64_t step_seq, std::vector<CoreOutput>& out) {
  auto emit = [&](const char* topic, auto& sample) {
    sample.header().source(kSource);
    CoreOutput o;
    o.topic = topic;
    if (tools::serialize_payload(sample, o.payload)) out.push_back(std::move(o));
  };
  fill_joint_command(out_, t, cmd_msg_);
  cmd_msg_.header().seq(step_seq);
  emit(topics::kJointCommand.name, cmd_msg_);

  for (std::size_t i = 0; i < out_.events.size(); ++i) {
    fill_figure_event(out_.events[i], t, figure_msg_);
    figure_msg_.header().seq(++event_seq_);
    emit(topics::kFigureEvent.name, figure_msg_);
  }
  if (out_.publish_stop) {
    fill_stop_request(out_, t, stop_msg_);
    stop_msg_.header().seq(++stop_seq_);
    emit(topics::kStop.name, stop_msg_);
  }
  // The node counts its steps from its start: step number = the inputs' seq.
  if (step_seq % decimation_ == 0) {
    fill_couple_state(out_, t, couple_msg_);
    couple_msg_.header().seq(step_seq / decimation_);
    emit(topics::kCoupleState.name, couple_msg_);
  }
}

std::string AdmittanceRegressionCore::notes() const {
  std::string s;
  auto add = [&](const std::string& x) { s += (s.empty() ? "" : "; ") + x; };
  if (steps_ > 0) {
    add(std::to_string(steps_) + " step(s) from step " + std::to_string(first_seq_) +
        " on their recorded inputs (dtr/admittance/inputs)");
    if (first_seq_ > 1) {
      add("the recording starts at step " + std::to_string(first_seq_) +
          " of the controller (replayed from there: exact while the controller was still waiting for its inputs)");
    }
  } else {
    add("no dtr/admittance/inputs of " + std::string(kSource) + " in the recording: nothing to step on");
  }
  if (others_ > 0) add(std::to_string(others_) + " dtr/admittance/inputs sample(s) of another source ignored");
  if (undecodable_ > 0) add(std::to_string(undecodable_) + " input(s) did not decode");
  return s;
}

}  // namespace dtr::replay
