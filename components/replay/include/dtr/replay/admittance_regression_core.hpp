#pragma once
// The admittance controller as the regression mode runs it: dtr::admittance::AdmittanceCore
// stepped on exactly the inputs each live step used. dtr-admittance publishes them on
// dtr/admittance/inputs (msg::AdmittanceStepInputs, one sample per step: header.seq = the
// step number, header.stamp_ns = the step time; admittance/input_messages.hpp), so whatever
// reached the live controller late, early or never, the replay steps the core on the same
// values: exact for every recording that has every step's inputs sample.
//
// Outputs, as the node writes them after each step: dtr/joints/command (seq = step number),
// dtr/lesson/figure (seq = event number), the controller's own dtr/safety/stop requests (seq
// after its start-up CLEAR_OWN) and dtr/couple/state on every step number that is a multiple
// of output.couple_state_decimation (seq = step / decimation). They are matched to the
// recorded ones by that seq (RegressionCore::keyed_outputs): a best-effort output the
// recorder lost is skipped and counted, recorded outputs before the first replayed step or
// after the last one (the controller's final stop commands at exit, written outside a step)
// are noted, not compared. A recording that lost a step's inputs sample cannot be replayed
// past it (problem()).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <dtr/msg/dtr.h>

#include "dtr/common/identity.hpp"
#include "dtr/admittance/admittance_config.hpp"
#include "dtr/admittance/core_io.hpp"
#include "dtr/admittance/lesson_plan.hpp"
#include "dtr/figure_db/figure_database.hpp"
#include "dtr/replay/regression_core.hpp"

namespace dtr {
class RobotModel;
}
namespace dtr::admittance {
class AdmittanceCore;
}

namespace dtr::replay {

// What the core needs, loaded like dtr-admittance loads it (throws naming the file).
struct AdmittanceSetup {
  admittance::AdmittanceConfig config;
  admittance::LessonPlan lesson;
  std::shared_ptr<RobotModel> model;
  figure_db::FigureDatabase figures;
  std::string config_path;
  std::string lesson_path;
  // lesson_path "" = the configuration's lesson.
  static AdmittanceSetup load(const std::string& config_path, const std::string& lesson_path);
};

class AdmittanceRegressionCore : public RegressionCore {
 public:
  // The name the node's writers stamp in header.source (its participant name).
  static constexpr const char* kSource = identity::kAdmittance;

  explicit AdmittanceRegressionCore(const AdmittanceSetup& setup);
  ~AdmittanceRegressionCore() override;

  const char* name() const noexcept override { return "admittance"; }
  const std::vector<std::string>& input_topics() const noexcept override { return inputs_; }
  const std::vector<std::string>& output_topics() const noexcept override { return outputs_; }
  void feed(const std::string& topic, std::uint64_t log_time_ns, const std::uint8_t* data,
            std::size_t size, std::vector<CoreOutput>& out) override;
  bool own_output(const std::string& topic, const std::uint8_t* data, std::size_t size) const override;
  bool keyed_outputs(const std::string& topic) const noexcept override {
    (void)topic;
    return true;
  }
  bool ran() const noexcept override { return steps_ > 0; }
  const std::string& problem() const noexcept override { return problem_; }
  std::string notes() const override;

  std::uint64_t steps() const noexcept { return steps_; }

 private:
  void publish(std::int64_t t, std::uint64_t step_seq, std::vector<CoreOutput>& out);

  AdmittanceSetup setup_;
  std::unique_ptr<admittance::AdmittanceCore> core_;
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;
  unsigned decimation_;

  admittance::CoreInputs in_{};
  admittance::CoreOutputs out_{};
  msg::AdmittanceStepInputs inputs_msg_;
  std::uint64_t first_seq_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t event_seq_ = 0;
  std::uint64_t stop_seq_ = 1;  // the node's first stop request is its start-up CLEAR_OWN
  std::uint64_t undecodable_ = 0;
  std::uint64_t others_ = 0;    // inputs samples of another source
  std::string problem_;

  msg::JointCommand cmd_msg_;
  msg::CoupleState couple_msg_;
  msg::FigureEvent figure_msg_;
  msg::StopRequest stop_msg_;
};

}  // namespace dtr::replay
