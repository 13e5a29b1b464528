#include "dtr/common/identity.hpp"
#include "dtr/replay/coach_regression_core.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "dtr/coach/coach_node.hpp"
#include "dtr/coach/coach_store.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/sample_header.hpp"

namespace dtr::replay {

CoachRegressionCore::CoachRegressionCore(const coach::CoachConfig& cfg, const std::string& student)
    : inputs_{topics::kCoachInputs.name},
      outputs_{topics::kGains.name, topics::kFeedback.name} {
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/dtr-replay-coach-XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error(tmpl + ": cannot create a temporary folder");
  dir_ = tmpl;
  store_ = std::make_unique<coach::CoachStore>(dir_ + "/coach.sqlite");
  node_ = std::make_unique<coach::CoachNode>(cfg, *store_, student, 0);
}

CoachRegressionCore::~CoachRegressionCore() {
  node_.reset();
  store_.reset();
  for (const char* f : {"/coach.sqlite", "/coach.sqlite-wal", "/coach.sqlite-shm", "/coach.sqlite-journal"}) {
    ::unlink((dir_ + f).c_str());
  }
  ::rmdir(dir_.c_str());
}

void CoachRegressionCore::feed(const std::string& topic, std::uint64_t, const std::uint8_t* data, std::size_t size,
                               std::vector<CoreOutput>& out) {
  if (!problem_.empty() || topic != topics::kCoachInputs.name) return;
  tools::SampleHeaderView h;
  if (!tools::read_sample_header(data, size, h) || h.source != identity::kCoach) return;
  if (!tools::deserialize_payload(data, size, input_)) {
    ++undecodable_;
    return;
  }
  const std::uint64_t seq = input_.header().seq();
  if (inputs_fed_ > 0 && seq != last_seq_ + 1) {
    problem_ = seq <= last_seq_
                   ? "dtr/coach/inputs: seq " + std::to_string(seq) + " after " + std::to_string(last_seq_) +
                         " (the coach restarted during the recording; replay the two runs separately)"
                   : "the recording lost the coach's input(s) " + std::to_string(last_seq_ + 1) + ".." +
                         std::to_string(seq - 1) + " (dtr/coach/inputs): the core cannot go on past input " +
                         std::to_string(last_seq_);
    return;
  }
  if (inputs_fed_ == 0) first_seq_ = seq;
  ++inputs_fed_;
  last_seq_ = seq;
  if (input_.kind() == msg::COACH_INPUT_COUPLE) {
    if (const char* why = node_->on_couple_state(input_.couple_state())) {
      ++rejections_;
      last_rejection_ = why;
    }
    return;
  }
  const msg::FigureEvent& e = input_.figure_event();
  if (e.kind() == msg::FIGURE_END) end_stamps_.insert(e.header().stamp_ns());
  handle_event(e, out);
}

void CoachRegressionCore::handle_event(const msg::FigureEvent& e, std::vector<CoreOutput>& out) {
  auto emit = [&](const char* t, const auto& sample) {
    CoreOutput o;
    o.topic = t;
    if (tools::serialize_payload(sample, o.payload)) out.push_back(std::move(o));
  };
  const coach::NodeEventResult r = node_->on_figure_event(e, gains_, feedback_);
  if (r.rejected) {
    ++rejections_;
    last_rejection_ = r.rejected;
  }
  // The node's writers stamp the participant name as source (dtr::Writer).
  gains_.header().source(identity::kCoach);
  feedback_.header().source(identity::kCoach);
  if (r.scored) {
    emit(topics::kGains.name, gains_);  // the node writes gains first, then feedback
    emit(topics::kFeedback.name, feedback_);
  }
  if (r.session_end) emit(topics::kFeedback.name, feedback_);
}

bool CoachRegressionCore::startup_output(const std::string& topic, const tools::Value& recorded) const {
  // Gains answer a figure end and carry its stamp; others are the latched start-up gains
  // (asked while the core has produced no gains yet, which with the input order's 100 ms
  // hold is also true of the first answer, so the stamp decides).
  if (topic == topics::kGains.name) {
    const tools::Value* stamp = recorded.find("header.stamp_ns");
    return stamp == nullptr || end_stamps_.count(stamp->as_int()) == 0;
  }
  if (topic == topics::kFeedback.name) {
    const tools::Value* figure = recorded.find("figure");
    const tools::Value* end = recorded.find("session_end");
    return figure && figure->as_uint() == msg::FIG_NONE && end && !end->as_bool();
  }
  return false;
}

std::string CoachRegressionCore::notes() const {
  std::string s;
  auto add = [&](const std::string& x) { s += (s.empty() ? "" : "; ") + x; };
  if (inputs_fed_ > 0) {
    add(std::to_string(inputs_fed_) + " input(s) in the live coach's order (dtr/coach/inputs)");
    if (first_seq_ > 1) add("the recording starts at the coach's input " + std::to_string(first_seq_));
  } else {
    add("no dtr/coach/inputs of the coach in the recording: nothing to score");
  }
  if (rejections_ > 0) add(std::to_string(rejections_) + " input(s) rejected by the coach (last: " + last_rejection_ + ")");
  if (undecodable_ > 0) add(std::to_string(undecodable_) + " input(s) did not decode");
  return s;
}

}  // namespace dtr::replay
