#pragma once
// The coach as the regression mode runs it: dtr::coach::CoachNode (the node logic of
// `dtr-coach run` without DDS) scoring a fresh student in a temporary database. Input:
// dtr/coach/inputs, the couple states and figure events in the order the live node handled
// them (after its stamp ordering, hold timeouts and journal recovery), so each figure is
// scored from exactly the couple states the live coach used, whatever it lost or got late.
// Outputs: dtr/coach/gains then dtr/coach/feedback per scored figure, dtr/coach/feedback at
// the lesson end. The start-up outputs of the node (gains and a "no figure yet" feedback,
// latched) are not reproduced. A recording that lost an input sample (a seq gap) cannot be
// replayed past it (problem()).
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <dtr/msg/dtr.h>

#include "dtr/coach/coach_config.hpp"
#include "dtr/replay/regression_core.hpp"

namespace dtr::coach {
class CoachStore;
class CoachNode;
}  // namespace dtr::coach

namespace dtr::replay {

class CoachRegressionCore : public RegressionCore {
 public:
  // Throws (set-up) when the temporary database cannot be created.
  CoachRegressionCore(const coach::CoachConfig& cfg, const std::string& student);
  ~CoachRegressionCore() override;

  const char* name() const noexcept override { return "coach"; }
  const std::vector<std::string>& input_topics() const noexcept override { return inputs_; }
  const std::vector<std::string>& output_topics() const noexcept override { return outputs_; }
  void feed(const std::string& topic, std::uint64_t log_time_ns, const std::uint8_t* data,
            std::size_t size, std::vector<CoreOutput>& out) override;
  bool startup_output(const std::string& topic, const tools::Value& recorded) const override;
  bool ran() const noexcept override { return inputs_fed_ > 0; }
  // Gains and feedback answer a figure end and carry its stamp: matched by it, so an answer
  // the recorder did not get (a latched keep-last-1 topic: a reader that fell behind gets the
  // newest only) is skipped, not a difference.
  bool keyed_outputs(const std::string& topic) const noexcept override {
    (void)topic;
    return true;
  }
  bool key_by_stamp(const std::string& topic) const noexcept override {
    (void)topic;
    return true;
  }
  const std::string& problem() const noexcept override { return problem_; }
  std::string notes() const override;

 private:
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;
  std::string dir_;
  std::unique_ptr<coach::CoachStore> store_;
  std::unique_ptr<coach::CoachNode> node_;
  msg::CoachStepInput input_;
  std::set<std::int64_t> end_stamps_;  // stamps of the figure ends fed (gains answer them)
  std::uint64_t inputs_fed_ = 0;
  std::uint64_t first_seq_ = 0;
  std::uint64_t last_seq_ = 0;
  std::string problem_;
  msg::AdmittanceGains gains_;
  msg::CoachFeedback feedback_;
  std::uint64_t undecodable_ = 0;
  std::string last_rejection_;
  std::uint64_t rejections_ = 0;
  void handle_event(const msg::FigureEvent& e, std::vector<CoreOutput>& out);
};

}  // namespace dtr::replay
