// A real window under Xvfb: dtr-face opens its full-screen OpenCV window on a virtual X
// server, the test reads the screen back with Xlib (XGetImage of the root window) and
// compares it with the headless frame of the same inputs (`dtr-face render`) and with the
// node's own snapshot. Skipped, with the reason printed, when Xvfb cannot start.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dtr/face/face_renderer.hpp"
#include "face_live_dds.hpp"
#include "x11_capture.hpp"

using namespace dtr::face;
using namespace dtr::face::testing;
using namespace std::chrono_literals;
namespace msg = dtr::msg;

namespace {

struct Compare {
  double mean_abs = 0;      // per channel, 0..255
  double differing = 0;     // fraction of pixels differing by > 32 in a channel
};

Compare compare(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  Compare c;
  const cv::Scalar m = cv::mean(diff);
  c.mean_abs = (m[0] + m[1] + m[2]) / 3.0;
  cv::Mat maxc;
  cv::Mat ch[3];
  cv::split(diff, ch);
  cv::max(ch[0], ch[1], maxc);
  cv::max(maxc, ch[2], maxc);
  c.differing = static_cast<double>(cv::countNonZero(maxc > 32)) / static_cast<double>(maxc.total());
  return c;
}

// Starts Xvfb on a free display number; empty on failure (`why` says what happened).
std::string start_xvfb(Child& xvfb, const std::string& log, std::string& why) {
  const std::string server = "/usr/bin/Xvfb";
  if (!file_exists(server)) {
    why = server + " not found (Debian package xvfb)";
    return "";
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int n = 200 + static_cast<int>((::getpid() + attempt * 37) % 700);
    if (file_exists("/tmp/.X" + std::to_string(n) + "-lock") ||
        file_exists("/tmp/.X11-unix/X" + std::to_string(n))) {
      continue;
    }
    const std::string display = ":" + std::to_string(n);
    xvfb = Child({server, display, "-screen", "0", "800x480x24", "-nolisten", "tcp", "-noreset"},
                 log);
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < until && xvfb.running()) {
      if (x_display_answers(display)) return display;
      std::this_thread::sleep_for(50ms);
    }
    xvfb.kill_and_wait();
  }
  why = "Xvfb did not start: " + read_file(log);
  return "";
}

}  // namespace

TEST(FaceWindow, FullScreenWindowShowsTheHeadlessFrame) {
  const std::string dir = make_temp_dir("window");
  Child xvfb;
  std::string why;
  const std::string display = start_xvfb(xvfb, dir + "/xvfb.log", why);
  if (display.empty()) GTEST_SKIP() << "no virtual X server: " << why;
  std::printf("Xvfb on %s\n", display.c_str());

  const FaceConfig cfg = FaceConfig::load_file(test_config());
  const FaceRenderer layout_of(cfg);
  const auto& l = layout_of.layout();
  const int domain = test_domain(150);

  Coach coach(domain);
  ASSERT_EQ(coach.send(40, msg::ZONE_GREEN), nullptr);

  const std::string snapshot = dir + "/snapshot.png", log = dir + "/face.log";
  Child node({binary(), "run", "--config", test_config(), "--domain", std::to_string(domain), "--qos",
              qos_file(), "--snapshot", snapshot, "--snapshot-every", "0.2"},
             log,
             {"DISPLAY=" + display,
              // Sanitizer builds: Qt and D-Bus keep allocations until exit (not ours).
              "LSAN_OPTIONS=print_suppressions=0:suppressions=" + std::string(DTR_SOURCE_DIR) +
                  "/tests/face/data/lsan.supp"});
  // The headless frame of the same inputs, rendered first: the node's first snapshots can
  // precede the coach's sample, so the wait is for the frame of these inputs.
  const std::string expected_png = dir + "/expected.png";
  std::string out;
  ASSERT_EQ(run_program({binary(), "render", "--config", test_config(), "--cps", "40", "--zone",
                         "green", "--out", expected_png},
                        out, {"-DISPLAY"}),
            0)
      << out;
  const cv::Mat expected = cv::imread(expected_png, cv::IMREAD_COLOR);
  const cv::Mat snap = wait_for_frame(snapshot, [&](const cv::Mat& f) {
    return f.size() == expected.size() && cv::norm(f, expected, cv::NORM_INF) == 0.0;
  }, 20s);
  ASSERT_FALSE(snap.empty()) << read_file(log);
  ASSERT_EQ(rgb_at(snap, l.left_eye), cfg.colours.of(Band::blue)) << read_file(log);
  EXPECT_NE(read_file(log).find("window"), std::string::npos) << read_file(log);

  // The screen, once the window has drawn the frame.
  cv::Mat screen;
  const auto until = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < until) {
    screen = capture_screen(display, 800, 480);
    if (!screen.empty() && screen.size() == expected.size() && compare(screen, expected).differing < 0.01) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_FALSE(screen.empty()) << "XGetImage failed";
  cv::imwrite(dir + "/screen.png", screen);

  ASSERT_EQ(expected.size(), screen.size());

  // The node's snapshot is exactly the headless render of the same inputs.
  EXPECT_EQ(cv::norm(snap, expected, cv::NORM_INF), 0.0);

  const Compare c = compare(screen, expected);
  std::printf("screen vs headless frame: mean |diff| %.3f, %.3f %% of pixels differ by > 32\n",
              c.mean_abs, 100.0 * c.differing);
  EXPECT_LT(c.mean_abs, 2.0) << "screen: " << dir << "/screen.png";
  EXPECT_LT(c.differing, 0.01) << "screen: " << dir << "/screen.png";
  EXPECT_LE(distance(rgb_at(screen, l.left_eye), cfg.colours.of(Band::blue)), 8);
  const cv::Rect cell = l.bar_cells[1];
  EXPECT_LE(distance(rgb_at(screen, {cell.x + cell.width / 2, cell.y + cell.height / 2}),
                     cfg.colours.of(Band::green)),
            8);

  EXPECT_EQ(node.stop(), 0) << read_file(log);
  xvfb.stop();
}
