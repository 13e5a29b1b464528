#pragma once
// The coach as the regression mode runs it: dtr::coach::CoachNode (the node logic of
// `dtr-coach run` without DDS) scoring a fresh student in a temporary database. Inputs:
// dtr/couple/state and dtr/lesson/figure; outputs: dtr/coach/gains then dtr/coach/feedback
// per scored figure, dtr/coach/feedback at the lesson end. The start-up outputs of the
// node (gains and a "no figure yet" feedback, latched) are not reproduced. The inputs go
// through coach::CoachInputOrder as in `dtr-coach run`, so each figure is scored from the
// couple states stamped within it; the live coach's health (couple_states_missed,
// events_late) says whether it saw inputs the recording cannot reproduce.
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <dtr/msg/dtr.h>

#include "dtr/coach/coach_config.hpp"
#include "dtr/coach/coach_input_order.hpp"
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
  void finish(std::vector<CoreOutput>& out) override;
  std::string notes() const override;

 private:
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;
  std::string dir_;
  std::unique_ptr<coach::CoachStore> store_;
  std::unique_ptr<coach::CoachNode> node_;
  coach::CoachInputOrder order_;
  msg::CoupleState couple_;
  msg::FigureEvent event_;
  msg::FigureEvent event_in_;
  msg::Health health_;
  std::uint64_t missed_recorded_ = 0;  // the live coach's couple_states_missed, latest
  std::uint64_t late_recorded_ = 0;    // ... events_late
  std::set<std::int64_t> end_stamps_;  // stamps of the figure ends fed (gains answer them)
  msg::CoupleState couple_in_;
  msg::AdmittanceGains gains_;
  msg::CoachFeedback feedback_;
  std::uint64_t undecodable_ = 0;
  std::string last_rejection_;
  std::uint64_t rejections_ = 0;
  void handle_event(std::vector<CoreOutput>& out);
  bool handle_next(bool flush, std::vector<CoreOutput>& out);
};

}  // namespace dtr::replay
