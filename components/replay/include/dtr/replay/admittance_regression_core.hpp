#pragma once
// The admittance controller as the regression mode runs it: dtr::admittance::AdmittanceCore
// stepped the way the DDS shell of dtr-admittance (components/admittance/src/
// admittance_node.cpp) steps it, on the schedule the recording gives.
//
// What the recording says about each live step, and how it is used:
//  - every step writes one dtr/joints/command whose header.seq is the step number and whose
//    header.stamp_ns is the step time t: the recorded commands are the schedule (one core
//    step per recorded command, at its t), and a gap in their seq is a lost step;
//  - a step triggered by a wrench has t = that wrench's header.stamp_ns (the node drains its
//    reader and steps on the newest): the wrench input is the recorded wrench with that stamp,
//    looked up in a window of `lookahead_s` of log time after the command (the recorder may
//    receive the wrench after the command); a t that is no wrench stamp is a clock step (no
//    wrench for two periods) and keeps the previous wrench;
//  - dtr/couple/state is written on every step number that is a multiple of
//    output.couple_state_decimation, with seq = step / decimation;
//  - the joint state of a step that writes a couple state is the one whose velocities give
//    the recorded x_dot exactly (MotionKinematics::from_drives), among the joint states
//    received around the command; the recorded couple state of that step is awaited
//    (lookahead) before the step runs;
//  - the other inputs (the joint state of the other steps, legs, gains, stop requests) are
//    taken as received before the step in the recorder's receive order (the latest joint
//    state, legs and gains recorded before the command; the stop requests recorded before
//    it). That is the approximation: the node publishes nothing that says which sample of
//    those topics a step used (docs/tools.md, "Regression of the admittance controller").
// Outputs: dtr/joints/command, dtr/couple/state, dtr/lesson/figure and the controller's own
// dtr/safety/stop requests (recorded samples of other sources on those topics are ignored).
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <dtr/msg/dtr.h>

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
  static constexpr const char* kSource = "admittance";

  // shift: a latched input (dtr/coach/gains sample g, 0-based in recording order: key g;
  // dtr/safety/stop sample s: key kStopKey + s) -> steps to move its delivery from the
  // receive-order step (-1: one step earlier, +1: later).
  static constexpr std::uint64_t kStopKey = 1ull << 32;
  explicit AdmittanceRegressionCore(const AdmittanceSetup& setup, double lookahead_s = 0.05,
                                    std::map<std::uint64_t, int> shift = {});
  ~AdmittanceRegressionCore() override;

  const char* name() const noexcept override { return "admittance"; }
  const std::vector<std::string>& input_topics() const noexcept override { return inputs_; }
  const std::vector<std::string>& output_topics() const noexcept override { return outputs_; }
  void feed(const std::string& topic, std::uint64_t log_time_ns, const std::uint8_t* data,
            std::size_t size, std::vector<CoreOutput>& out) override;
  void finish(std::vector<CoreOutput>& out) override;
  bool own_output(const std::string& topic, const std::uint8_t* data, std::size_t size) const override;
  bool startup_output(const std::string& topic, const tools::Value& recorded) const override;
  bool ran() const noexcept override { return steps_ > 0; }
  const std::string& problem() const noexcept override { return problem_; }
  std::string notes() const override;

  // After a difference: the key (as for `shift`) of a gains or stop sample recorded but not
  // delivered yet, else of the one delivered last if within `window` steps before the step
  // the core had reached (its delivery step may be the cause). -1 if none.
  long long shift_suspect(std::uint64_t window = 100) const noexcept;
  std::uint64_t steps() const noexcept { return steps_; }
  std::uint64_t clock_steps() const noexcept { return clock_steps_; }

 private:
  struct Scheduled {
    std::uint64_t order;     // position of the command in the recording
    std::uint64_t log_time;
    std::int64_t t;
    std::uint64_t seq;
  };
  // Recorded inputs as plain data (constructing a generated dtr::msg type registers the
  // type objects again: microseconds per sample; one decoded sample of each type is reused).
  template <typename T>
  struct Pending {
    std::uint64_t order = 0;
    T sample{};
    bool valid = false;
  };
  struct WrenchData {
    std::int64_t stamp_ns = 0;
    std::array<double, 3> force{};
    std::array<double, 3> torque{};
    bool fault = false;
    std::uint32_t status = 0;
    std::array<char, 32> frame{};
  };
  struct JointData {
    std::int64_t stamp_ns = 0;
    admittance::Axes position{};
    admittance::Axes velocity{};
    std::array<std::uint8_t, admittance::kAxes> drive_state{};
  };
  struct LegsData {
    std::array<double, 2> position{};
    std::array<double, 2> velocity{};
    double confidence = 0.0;
  };
  struct StopData {
    std::uint64_t index = 0;   // key (see shift)
    int shift = 0;
    admittance::StopInput in;
  };
  struct GainsData {
    std::uint64_t index = 0;   // key (see shift)
    int shift = 0;
    admittance::Axes kd{};
    admittance::Axes kf{};
  };
  void run_ready(std::uint64_t now_log, bool all, std::vector<CoreOutput>& out);
  void run_step(const Scheduled& s, bool wrench_step, std::vector<CoreOutput>& out, bool recorded_command = true);
  void read_inputs(const Scheduled& s, bool couple_step);
  void read_inputs_others(std::uint64_t before_order);  // wrench rejections, gains, legs, stops
  // The joint state a couple-state step used (by its recorded x_dot); takes up to it.
  void choose_joints(const Scheduled& s);
  void use_joints(const JointData& m);
  void take_joints(std::size_t upto);
  long latest_joints(std::size_t end) const;
  static constexpr std::size_t kJointHistory = 8;
  void use_wrench(const WrenchData& w);
  void publish(std::int64_t t, std::uint64_t step_seq, std::vector<CoreOutput>& out, bool command);

  AdmittanceSetup setup_;
  std::unique_ptr<admittance::AdmittanceCore> core_;
  std::vector<std::string> inputs_;
  std::vector<std::string> outputs_;
  std::uint64_t lookahead_ns_;
  std::map<std::uint64_t, int> gains_shift_;
  std::uint64_t gains_count_ = 0;
  std::uint64_t stop_count_ = 0;
  long long last_gains_index_ = -1;
  std::uint64_t last_gains_seq_ = 0;
  std::array<std::uint64_t, 2> prev_orders_{};  // command orders of the two previous steps
  unsigned decimation_;

  std::uint64_t order_ = 0;
  std::deque<Scheduled> schedule_;
  std::map<std::int64_t, WrenchData> wrenches_;    // valid recorded wrenches by stamp
  std::deque<std::uint64_t> wrench_rejected_;      // orders of invalid recorded wrenches
  std::deque<Pending<JointData>> joints_;
  std::size_t joint_next_ = 0;  // first joint state not taken yet
  std::deque<Pending<LegsData>> legs_;
  std::deque<Pending<GainsData>> gains_;
  std::deque<Pending<StopData>> stops_;
  std::map<std::uint64_t, admittance::Axes> couple_x_dot_;  // recorded x_dot by couple-state seq

  admittance::CoreInputs in_{};
  admittance::CoreOutputs out_{};
  std::array<char, 32> frame_name_{};
  std::size_t frame_id_ = admittance::kNoFrame;

  bool have_first_ = false;
  std::int64_t first_t_ = 0;
  std::uint64_t first_seq_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t clock_steps_ = 0;
  std::uint64_t lost_steps_ = 0;
  std::uint64_t joints_matched_ = 0;    // couple-state steps whose joint state x_dot identified
  std::uint64_t joints_reordered_ = 0;  // ... and it was not the latest recorded before the command
  std::uint64_t joints_unmatched_ = 0;  // ... no candidate gave the recorded x_dot
  std::uint64_t event_seq_ = 0;
  std::uint64_t stop_seq_ = 0;
  std::uint64_t undecodable_ = 0;
  std::uint64_t rejected_inputs_ = 0;
  std::string problem_;
  bool finishing_ = false;
  std::uint64_t shutdown_log_ = 0;              // log time of the controller's shutdown (0: none)
  mutable std::uint64_t shutdown_outputs_ = 0;  // its recorded outputs after it, not compared
  msg::Health health_msg_;
  bool couple_recorded_ = false;  // the recording has the couple state of the step being run

  msg::Wrench wrench_msg_;
  msg::JointState joint_msg_;
  msg::LegTracks legs_msg_;
  msg::AdmittanceGains gains_msg_;
  msg::StopRequest stop_in_msg_;
  msg::JointCommand cmd_msg_;
  msg::CoupleState couple_msg_;
  msg::FigureEvent figure_msg_;
  msg::StopRequest stop_msg_;
};

}  // namespace dtr::replay
