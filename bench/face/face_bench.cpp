// face_bench: what the face display costs at the screen's resolution (800 x 480).
//   1. the core: FaceStateMachine + FaceRenderer, every frame animating (the worst case);
//   2. the display path in this process: cv::imshow + cv::pollKey on Xvfb;
//   3. the dtr-face node as a process during a simulated lesson (feedback per figure, a
//      beat every 2/3 s), headless, headless with --video, and with a window on Xvfb (also
//      idle: one score, then only blinks):
//      CPU of one core, frames rendered, loop rate, and the latency from a feedback
//      sample's stamp to the end of the frame that shows it (the node's own measurement,
//      read from dtr/health).
// Usage: face_bench [--seconds S] [--frames N] [--core-only]
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/highgui.hpp>

#include "dtr/common/dds.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/face/face_renderer.hpp"
#include "dtr/face/face_state_machine.hpp"
#include "face_test_support.hpp"
#ifdef DTR_FACE_BENCH_X11
#include "x11_capture.hpp"
#endif

using namespace dtr::face;
using namespace dtr::face::testing;
using namespace std::chrono_literals;
namespace msg = dtr::msg;

namespace {

constexpr std::int64_t kS = 1'000'000'000;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

struct Stats {
  double mean = 0, p50 = 0, p99 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, v.size() * 99 / 100)];
  s.max = v.back();
  return s;
}

msg::CoachFeedback feedback(double cps, msg::Zone zone) {
  msg::CoachFeedback m;
  m.header().stamp_ns(dtr::wall_time_ns());
  m.figure(msg::FIG_FORWARD);
  m.error(3.0);
  m.online_zone(zone);
  m.cps(cps);
  m.accuracy(0.6);
  return m;
}

msg::FigureEvent beat_event(int k) {
  msg::FigureEvent m;
  m.header().stamp_ns(dtr::wall_time_ns());
  m.kind(msg::FIGURE_BEAT);
  m.figure(static_cast<msg::Figure>(1 + (k / 6) % 6));
  m.beat(static_cast<unsigned short>(1 + k % 3));
  m.duration_s(4.0);
  return m;
}

// 1. The core, worst case: a colour transition, a bar slide and a beat pulse in progress at
// every frame.
void bench_core(int frames) {
  const FaceConfig cfg = FaceConfig::defaults();
  FaceStateMachine sm(cfg);
  FaceRenderer r(cfg);
  std::vector<double> cpu_ms, wall_ms;
  cpu_ms.reserve(static_cast<std::size_t>(frames));
  wall_ms.reserve(static_cast<std::size_t>(frames));
  const std::int64_t dt = kS / 60;
  const double cps[] = {40, 20, 0, -20, -40};
  const msg::Zone zones[] = {msg::ZONE_BLUE, msg::ZONE_GREEN, msg::ZONE_YELLOW, msg::ZONE_ORANGE,
                             msg::ZONE_GREY};
  for (int i = 0; i < frames; ++i) {
    const std::int64_t t = i * dt;
    if (i % 30 == 0) (void)sm.on_feedback(feedback(cps[(i / 30) % 5], zones[(i / 30 + 2) % 5]), t);
    if (i % 20 == 0) (void)sm.on_figure(beat_event(i / 20), t);
    const double c0 = thread_cpu_s();
    const auto w0 = std::chrono::steady_clock::now();
    const cv::Mat& f = r.render(sm.step(t), t);
    const auto w1 = std::chrono::steady_clock::now();
    cpu_ms.push_back((thread_cpu_s() - c0) * 1e3);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(w1 - w0).count());
    if (f.empty()) std::abort();
  }
  const Stats c = stats(cpu_ms), w = stats(wall_ms);
  std::printf("1. core render, 800x480, every frame animating (%d frames)\n", frames);
  std::printf("   wall per frame: mean %.3f ms, p50 %.3f, p99 %.3f, max %.3f ms -> %.0f frames/s max\n",
              w.mean, w.p50, w.p99, w.max, 1e3 / w.mean);
  std::printf("   CPU per frame:  mean %.3f ms -> %.1f %% of one core at 60 frames/s\n", c.mean,
              c.mean * 60.0 / 10.0);
}

std::string start_xvfb(Child& xvfb, const std::string& dir) {
#ifdef DTR_FACE_BENCH_X11
  if (!file_exists("/usr/bin/Xvfb")) return "";
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int n = 200 + static_cast<int>((::getpid() + attempt * 41) % 700);
    if (file_exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
    const std::string display = ":" + std::to_string(n);
    xvfb = Child({"/usr/bin/Xvfb", display, "-screen", "0", "800x480x24", "-nolisten", "tcp"},
                 dir + "/xvfb.log");
    for (int i = 0; i < 200 && xvfb.running(); ++i) {
      if (x_display_answers(display)) return display;
      std::this_thread::sleep_for(50ms);
    }
    xvfb.kill_and_wait();
  }
#else
  (void)xvfb;
  (void)dir;
#endif
  return "";
}

// 2. The display path, as dtr-face does it: imshow + pollKey of a new frame every time (the
// worst case).
void bench_display(const std::string& display, int frames) {
  if (display.empty()) {
    std::printf("2. display path: skipped (Xvfb did not start)\n");
    return;
  }
  ::setenv("DISPLAY", display.c_str(), 1);
  const FaceConfig cfg = FaceConfig::defaults();
  FaceStateMachine sm(cfg);
  FaceRenderer r(cfg);
  cv::namedWindow("bench", cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
  cv::resizeWindow("bench", 800, 480);
  cv::setWindowProperty("bench", cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
  std::vector<double> cpu_ms;
  const std::int64_t dt = kS / 60;
  for (int i = 0; i < frames; ++i) {
    const std::int64_t t = i * dt;
    if (i % 30 == 0) (void)sm.on_feedback(feedback(i % 60 ? 40 : -40, msg::ZONE_GREEN), t);
    const cv::Mat& f = r.render(sm.step(t), t);
    const double c0 = thread_cpu_s();
    cv::imshow("bench", f);
    cv::pollKey();
    if (i >= 30) cpu_ms.push_back((thread_cpu_s() - c0) * 1e3);  // after the window settled
  }
  cv::destroyAllWindows();
  cv::waitKey(1);
  ::unsetenv("DISPLAY");
  const Stats c = stats(cpu_ms);
  std::printf("2. display path on Xvfb, imshow + pollKey per frame (%d frames)\n", frames);
  std::printf("   CPU per frame: mean %.3f ms, p99 %.3f ms -> %.1f %% of one core at 60 frames/s\n",
              c.mean, c.p99, c.mean * 60.0 / 10.0);
}

double process_cpu_s(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), {});
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream in(s.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) stime = std::atof(field.c_str());
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double counter(const msg::Health& h, const char* name) {
  for (const auto& c : h.counters()) {
    if (c.name().to_string() == name) return c.value();
  }
  return std::nan("");
}

// 3. The node during a simulated lesson.
void bench_node(const char* label, int domain, double seconds, std::vector<std::string> extra,
                const std::vector<std::string>& env, const std::string& dir, bool lesson = true) {
  dtr::DdsOptions o;
  o.domain = domain;
  o.qos_file = qos_file();
  o.name = "face_bench";
  dtr::Participant p(o);
  auto fb = p.make_writer<msg::CoachFeedback>(dtr::topics::kFeedback);
  auto fig = p.make_writer<msg::FigureEvent>(dtr::topics::kFigureEvent);
  auto health = p.make_reader<msg::Health>(dtr::topics::kHealth);

  const char* level = std::getenv("FACE_BENCH_NODE_LOG");  // e.g. debug
  std::vector<std::string> argv{binary(), "run", "--domain", std::to_string(domain), "--qos",
                                qos_file(), "--log-level", level ? level : "warn"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Child node(argv, dir + "/node.log", env);
  if (!fb.wait_for_readers(1, 30s)) {
    std::printf("3. %s: the node did not come up: %s\n", label, read_file(dir + "/node.log").c_str());
    return;
  }
  std::this_thread::sleep_for(1s);  // start-up (libraries, discovery) is not measured

  const double cpu0 = process_cpu_s(node.pid());
  const auto t0 = std::chrono::steady_clock::now();
  const double cps[] = {40, 20, 0, -20, -40, -20, 0, 20};
  const msg::Zone zones[] = {msg::ZONE_BLUE, msg::ZONE_GREEN, msg::ZONE_YELLOW, msg::ZONE_ORANGE,
                             msg::ZONE_GREY};
  int beats = 0, samples = 0;
  auto next_beat = t0, next_fb = t0;
  if (!lesson) {  // one score, then nothing changes but the blinks
    auto m = feedback(25, msg::ZONE_GREEN);
    (void)fb.write(m);
    ++samples;
  }
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds)) {
    const auto now = std::chrono::steady_clock::now();
    if (!lesson) {
      std::this_thread::sleep_for(10ms);
      continue;
    }
    if (now >= next_beat) {  // 3/4 at 90 beats per minute
      auto e = beat_event(beats++);
      (void)fig.write(e);
      next_beat += std::chrono::milliseconds(667);
    }
    if (now >= next_fb) {  // feedback twice a figure, for more latency samples
      auto m = feedback(cps[samples % 8], zones[samples % 5]);
      ++samples;
      (void)fb.write(m);
      next_fb += std::chrono::milliseconds(1000);
    }
    std::this_thread::sleep_for(2ms);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = process_cpu_s(node.pid()) - cpu0;
  std::this_thread::sleep_for(700ms);  // one more health report
  msg::Health h, got;
  bool have = false;
  while (health.take(got)) {
    if (got.component_name().to_string() == "face") {
      h = got;
      have = true;
    }
  }
  node.stop();
  if (level != nullptr) std::printf("%s", read_file(dir + "/node.log").c_str());
  std::printf("3. node, %s, %.0f s %s (%d feedback samples, %d beats)\n", label, elapsed,
              lesson ? "of lesson" : "idle", samples, beats);
  std::printf("   CPU %.1f %% of one core", 100.0 * cpu / elapsed);
  if (have) {
    std::printf(", loop %.1f Hz, %.0f frames rendered (%.1f /s), render %.3f ms mean\n",
                h.loop_rate_hz(), counter(h, "frames_rendered"),
                counter(h, "frames_rendered") / (elapsed + 1.7), counter(h, "render_ms_mean"));
    std::printf("   feedback -> frame shown: mean %.2f ms, max %.2f ms (%.0f accepted)\n",
                counter(h, "latency_mean_ms"), counter(h, "latency_max_ms"),
                counter(h, "feedback_accepted"));
    if (counter(h, "video_frames") > 0) {
      std::printf("   video frames written: %.0f\n", counter(h, "video_frames"));
    }
  } else {
    std::printf(" (no health sample)\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  int frames = 1200;
  bool core_only = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--core-only") == 0) core_only = true;
    else {
      std::fprintf(stderr, "usage: face_bench [--seconds S] [--frames N] [--core-only]\n");
      return 2;
    }
  }
  std::printf("face_bench: %d frames, %.0f s per node run, %ld cores\n", frames, seconds,
              ::sysconf(_SC_NPROCESSORS_ONLN));
  const std::string dir = make_temp_dir("bench");
  bench_core(frames);
  if (core_only) return 0;
  Child xvfb;
  const std::string display = start_xvfb(xvfb, dir);
  bench_display(display, std::min(frames, 600));
  const int domain = 200 + static_cast<int>(::getpid() % 30);
  bench_node("headless", domain, seconds, {"--headless"}, {"-DISPLAY"}, dir);
  bench_node("headless + MJPG video", domain, seconds,
             {"--headless", "--video", dir + "/face.avi"}, {"-DISPLAY"}, dir);
  if (!display.empty()) {
    bench_node("full-screen window on Xvfb", domain, seconds, {}, {"DISPLAY=" + display}, dir);
    bench_node("full-screen window on Xvfb", domain, seconds, {}, {"DISPLAY=" + display}, dir,
               false);
  } else {
    std::printf("3. node with a window: skipped (no Xvfb)\n");
  }
  xvfb.stop();
  return 0;
}
