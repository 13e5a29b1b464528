#pragma once
// dtr-face run: the live node. Subscribes dtr/coach/feedback and dtr/lesson/figure (both
// reliable, transient local), feeds the FaceStateMachine at the node's monotonic time,
// renders at the configured rate (only when the picture changes) and sends the frame to the
// window / video / snapshot outputs. Publishes dtr/health.
#include <memory>
#include <optional>
#include <string>

#include "dtr/common/cli.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/face/face_config.hpp"
#include "dtr/face/face_renderer.hpp"
#include "dtr/face/face_state_machine.hpp"
#include "frame_outputs.hpp"

namespace dtr::face {

struct LiveOptions {
  OutputOptions outputs;
  double duration_s = 0.0;  // > 0: stop by itself after this long (tests, benchmarks)
};

class FaceNode : public Component {
 public:
  FaceNode(CommonOptions common, LiveOptions live);
  ~FaceNode() override;
  const char* name() const noexcept override { return "face"; }
  void configure() override;
  void activate() override;
  int run() override;
  void deactivate() noexcept override;

 private:
  void poll_inputs(std::int64_t now_ns) noexcept;
  void update_health(std::int64_t now_ns) noexcept;

  CommonOptions common_;
  LiveOptions live_;
  std::optional<FaceConfig> cfg_;
  std::unique_ptr<Participant> participant_;
  Reader<msg::CoachFeedback> feedback_;
  Reader<msg::FigureEvent> figures_;
  std::unique_ptr<HealthReporter> health_;
  std::unique_ptr<FaceStateMachine> machine_;
  std::unique_ptr<FaceRenderer> renderer_;
  std::unique_ptr<FrameOutputs> outputs_;
  msg::CoachFeedback feedback_sample_;
  msg::FigureEvent figure_sample_;

  // Feedback-to-frame latency (wall clock: the sample's stamp to the end of the frame that
  // first shows it).
  bool latency_pending_ = false;
  std::int64_t latency_stamp_ns_ = 0;
  double latency_last_ms_ = 0.0;
  double latency_max_ms_ = 0.0;
  double latency_sum_ms_ = 0.0;
  std::uint64_t latency_count_ = 0;
  double render_ms_sum_ = 0.0;
  std::uint64_t frames_rendered_ = 0;
  FaceMode logged_mode_ = FaceMode::waiting;
  PeriodicLoop* loop_ = nullptr;

  static const HealthCounter<FaceNode> kHealthCounters[15];
  HealthCounters<FaceNode> health_counters_;
};

}  // namespace dtr::face
