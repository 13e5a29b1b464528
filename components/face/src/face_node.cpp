#include "face_node.hpp"

#include <chrono>
#include <thread>

#include <csignal>
#include <utility>

#include <spdlog/spdlog.h>

#include "dtr/common/identity.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/topics.hpp"

namespace dtr::face {
namespace {

volatile std::sig_atomic_t g_snapshot_requested = 0;
extern "C" void on_sigusr1(int) { g_snapshot_requested = 1; }

void install_snapshot_signal() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_sigusr1;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &sa, nullptr);
}

// Takes every sample of a reader in order, valid or not: the state machine checks each one
// and gives the reason for a rejection (dtr::Reader::take would drop it silently).
template <typename T, typename F>
void drain(Reader<T>& reader, T& sample, F&& apply) noexcept {
  if (reader.raw() == nullptr) return;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader.raw()->take_next_sample(&sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) apply(sample);
  }
}

}  // namespace

FaceNode::FaceNode(CommonOptions common, LiveOptions live)
    : common_(std::move(common)), live_(std::move(live)) {}

FaceNode::~FaceNode() = default;

// The health counters on dtr/health (names relied on by tools, the fault matrix and docs).
// mode: 0 waiting, 1 live, 2 stale, 3 results.
#define DTR_FACE_COUNTER(name, expr) \
  HealthCounter<FaceNode> { name, [](const FaceNode& n) noexcept { return static_cast<double>(expr); } }
const HealthCounter<FaceNode> FaceNode::kHealthCounters[] = {
    DTR_FACE_COUNTER("frames_rendered", n.frames_rendered_),
    DTR_FACE_COUNTER("frames_shown", n.outputs_->shown()),
    DTR_FACE_COUNTER("video_frames", n.outputs_->video_frames()),
    DTR_FACE_COUNTER("video_dropped", n.outputs_->video_dropped()),
    DTR_FACE_COUNTER("snapshots", n.outputs_->snapshots()),
    DTR_FACE_COUNTER("feedback_accepted", n.machine_->counters().feedback_accepted),
    DTR_FACE_COUNTER("feedback_rejected", n.machine_->counters().feedback_rejected),
    DTR_FACE_COUNTER("figures_accepted", n.machine_->counters().figure_accepted),
    DTR_FACE_COUNTER("figures_rejected", n.machine_->counters().figure_rejected),
    DTR_FACE_COUNTER("colour_mismatch", n.machine_->counters().colour_mismatch),
    DTR_FACE_COUNTER("mode", n.machine_->state().mode),
    DTR_FACE_COUNTER("latency_ms", n.latency_last_ms_),
    DTR_FACE_COUNTER("latency_mean_ms",
                     n.latency_count_ ? n.latency_sum_ms_ / static_cast<double>(n.latency_count_) : 0.0),
    DTR_FACE_COUNTER("latency_max_ms", n.latency_max_ms_),
    DTR_FACE_COUNTER("render_ms_mean",
                     n.frames_rendered_ ? n.render_ms_sum_ / static_cast<double>(n.frames_rendered_) : 0.0),
};
#undef DTR_FACE_COUNTER

void FaceNode::configure() {
  cfg_ = FaceConfig::load_file(common_.config);
  participant_ = std::make_unique<Participant>(common_.dds(identity::kFace));
  feedback_ = participant_->make_reader<msg::CoachFeedback>(topics::kFeedback);
  figures_ = participant_->make_reader<msg::FigureEvent>(topics::kFigureEvent);
  health_ = std::make_unique<HealthReporter>(*participant_, identity::kFace, cfg_->screen.fps);
  health_counters_ = HealthCounters<FaceNode>(kHealthCounters);
  health_counters_.register_on(*health_);
  machine_ = std::make_unique<FaceStateMachine>(*cfg_);
  renderer_ = std::make_unique<FaceRenderer>(*cfg_);
  health_->set_state(msg::LC_INACTIVE);
}

void FaceNode::activate() {
  outputs_ = std::make_unique<FrameOutputs>(*cfg_, live_.outputs);
  install_snapshot_signal();
  if (outputs_->windowed()) {
    spdlog::info("dtr-face: window '{}' {}x{}{}", cfg_->screen.window_title, cfg_->screen.width,
                 cfg_->screen.height, cfg_->screen.fullscreen ? " full screen" : "");
  } else {
    spdlog::info("dtr-face: headless ({}){}{}", outputs_->headless_reason(),
                 live_.outputs.video.empty() ? "" : ", video to ", live_.outputs.video);
  }
  if (!live_.outputs.snapshot.empty()) {
    spdlog::info("dtr-face: snapshot '{}' on SIGUSR1{}", live_.outputs.snapshot,
                 live_.outputs.snapshot_every_s > 0
                     ? fmt::format(" and every {} s", live_.outputs.snapshot_every_s)
                     : std::string());
  }
  health_->set_state(msg::LC_ACTIVE);
}

void FaceNode::poll_inputs(std::int64_t now_ns) noexcept {
  drain(feedback_, feedback_sample_, [&](const msg::CoachFeedback& m) {
    if (const char* why = machine_->on_feedback(m, now_ns)) {
      spdlog::warn("dtr-face: rejected {} sample seq {} from '{}': {}", topics::kFeedback.name,
                   m.header().seq(), m.header().source().to_string(), why);
      health_->set_last_error(why);
      return;
    }
    // Latency counts live samples only: the transient-local history replayed after a
    // (re)start can be minutes old.
    const std::int64_t age_ns = wall_time_ns() - m.header().stamp_ns();
    if (m.header().stamp_ns() > 0 && age_ns >= 0 && age_ns < 1'000'000'000) {
      latency_pending_ = true;
      latency_stamp_ns_ = m.header().stamp_ns();
    }
  });
  drain(figures_, figure_sample_, [&](const msg::FigureEvent& m) {
    if (const char* why = machine_->on_figure(m, now_ns)) {
      spdlog::warn("dtr-face: rejected {} sample seq {} from '{}': {}", topics::kFigureEvent.name,
                   m.header().seq(), m.header().source().to_string(), why);
      health_->set_last_error(why);
    }
  });
  machine_->set_coach_connected(feedback_.matched() > 0, now_ns);
}

int FaceNode::run() {
  PeriodicLoop loop(1.0 / cfg_->screen.fps);
  loop_ = &loop;
  const std::int64_t start_ns = monotonic_ns();
  std::uint64_t drawn_version = 0;
  bool drawn = false, was_animating = false;
  int status = 0;
  while (!StopSignal::requested()) {
    const std::int64_t now = monotonic_ns();
    poll_inputs(now);
    const FaceState& s = machine_->step(now);
    if (s.mode != logged_mode_) {
      spdlog::info("dtr-face: {} -> {}", face_mode_name(logged_mode_), face_mode_name(s.mode));
      logged_mode_ = s.mode;
    }

    // Render only when the picture changes: a new state, an animation in progress, or the
    // first frame after one ended.
    const bool animating = renderer_->animating(s, now);
    const bool changed = !drawn || s.version != drawn_version || animating || was_animating;
    was_animating = animating;
    if (changed) {
      const std::int64_t r0 = monotonic_ns();
      renderer_->render(s, now);
      render_ms_sum_ += static_cast<double>(monotonic_ns() - r0) * 1e-6;
      ++frames_rendered_;
      drawn = true;
      drawn_version = s.version;
    }
    const cv::Mat& frame = renderer_->frame();
    if (!outputs_->show(frame, changed)) {
      spdlog::error("dtr-face: {}", outputs_->last_error());
      status = 1;
      break;
    }
    if (changed && latency_pending_) {
      latency_pending_ = false;
      latency_last_ms_ = static_cast<double>(wall_time_ns() - latency_stamp_ns_) * 1e-6;
      if (latency_last_ms_ > latency_max_ms_) latency_max_ms_ = latency_last_ms_;
      latency_sum_ms_ += latency_last_ms_;
      ++latency_count_;
      spdlog::debug("dtr-face: feedback shown {:.2f} ms after its stamp", latency_last_ms_);
    }
    outputs_->maybe_write_video(frame, now);
    const bool asked = g_snapshot_requested != 0;
    if (asked || outputs_->snapshot_due(now)) {
      g_snapshot_requested = 0;
      if (!outputs_->write_snapshot(frame)) {
        // A periodic snapshot that finds the previous one still being encoded is skipped.
        if (asked) {
          spdlog::warn("dtr-face: {}", outputs_->last_error());
        } else {
          spdlog::debug("dtr-face: {}", outputs_->last_error());
        }
      }
    }
    if (const char* e = outputs_->take_writer_error()) spdlog::warn("dtr-face: {}", e);
    update_health(now);
    if (live_.duration_s > 0 &&
        static_cast<double>(now - start_ns) * 1e-9 >= live_.duration_s) {
      break;
    }
    loop.wait_next();
  }
  loop_ = nullptr;
  if (!live_.outputs.snapshot.empty()) {
    // The last frame (at the end of a lesson: the session's result) is the snapshot left
    // behind; a periodic one still being encoded is waited for, briefly.
    for (int tries = 0; tries < 50 && !outputs_->write_snapshot(renderer_->frame()); ++tries) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  const LoopStatistics st = loop.statistics();
  spdlog::info("dtr-face: stopped after {} cycles, {} frames rendered, {} overruns",
               st.cycles, frames_rendered_, st.overruns);
  return status;
}

void FaceNode::update_health(std::int64_t now_ns) noexcept {
  (void)now_ns;
  if (loop_ != nullptr) {
    if (const double hz = loop_->meter().mean_hz(); hz > 0) health_->set_loop_rate(hz);
    health_->set_deadline_misses(loop_->statistics().overruns);
  }
  health_counters_.publish(*health_, *this);
  health_->maybe_publish(wall_time_ns());
}

void FaceNode::deactivate() noexcept {
  if (outputs_) outputs_->close();
  if (health_) {
    health_->set_state(msg::LC_FINALIZED);
    health_->maybe_publish(wall_time_ns(), true);
  }
}

}  // namespace dtr::face
