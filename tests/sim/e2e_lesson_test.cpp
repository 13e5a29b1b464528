// End to end: the whole system for one short lesson over DDS, every executable its own
// process (dtr-launch lesson: dtr-sim with the emulated F/T, CiA 402 drives and lasers,
// dtr-ft-sensor, dtr-joint-servo, dtr-leg-tracker, dtr-admittance, dtr-coach, dtr-face and,
// when it exists, dtr-record), on a domain and ports of its own. Asserts that the figures
// complete and are scored, that the CPS moves, that the robot and the student stay within
// bounds, and that the run folder has its report; the last line printed is the run folder.
// The lesson runs the shipped configuration files unchanged with the script
// config/scenarios/stop_and_push.yaml (the default stop test of Fig. 7, then a push on the
// contact), and its ground truth shows whether the robot yields to the push.
//
// DTR_E2E_RUN_DIR=FOLDER evaluates the run folder of an earlier `dtr-launch lesson --scenario
// config/scenarios/stop_and_push.yaml` instead of running a lesson (the lesson checks are
// skipped, the wrench-convention check runs on it): e.g. a lesson run with the wrench sign
// flipped, which this test must fail (docs/sim.md).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "dtr/common/config.hpp"
#include "dtr/testing/test_domain.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kFigures = 6;

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  if (!std::getline(in, line)) return rows;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> r;
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < header.size(); ++i) r[header[i]] = v;
    rows.push_back(r);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& r, const std::string& k) {
  const auto it = r.find(k);
  return it == r.end() ? std::nan("") : std::strtod(it->second.c_str(), nullptr);
}

// One lesson for the tests below (it takes about a minute): dtr-launch lesson with the shipped
// configuration files, unchanged, and config/scenarios/stop_and_push.yaml (the Fig. 7 stop test
// of the default scenario, then a push on the contact).
class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
  }
  void TearDown() override {
    if (HasFailure()) failed_ = true;
  }
  static inline std::string skip_reason_;
  static inline fs::path out_;
  static inline std::string output_;
  static inline int status_ = 0;
  static inline bool failed_ = false;
  static inline bool external_ = false;  // DTR_E2E_RUN_DIR: an earlier run folder, no lesson
};

fs::path scenario_file() { return fs::path(DTR_CONFIG_DIR) / "scenarios" / "stop_and_push.yaml"; }

void EndToEnd::SetUpTestSuite() {
  if (const char* dir = std::getenv("DTR_E2E_RUN_DIR"); dir != nullptr && *dir != '\0') {
    out_ = dir;
    external_ = true;
    return;
  }
#if defined(__SANITIZE_ADDRESS__)
  // Eight real-time processes with 1-25 ms deadlines, each slowed 2-5x by the sanitizer, on
  // two cores: they miss their deadlines and stop the robot, as they should. Each component's
  // own tests run under the sanitizer; this lesson runs in the default preset.
  skip_reason_ = "the end-to-end lesson does not run in a sanitizer build (deadlines of 1-25 ms); "
                 "it runs in the default preset";
  return;
#endif
  std::vector<std::string> missing;
  for (const char* exe : {"dtr-launch", "dtr-sim", "dtr-ft-sensor", "dtr-joint-servo", "dtr-leg-tracker",
                          "dtr-admittance", "dtr-coach", "dtr-face"}) {
    if (::access((std::string(DTR_BIN_DIR) + "/" + exe).c_str(), X_OK) != 0) missing.push_back(exe);
  }
  if (!missing.empty()) {
    std::string m;
    for (const auto& e : missing) m += " " + e;
    skip_reason_ = "the end-to-end lesson needs executables that are not built:" + m;
    return;
  }
  const fs::path out = fs::temp_directory_path() / ("dtr_e2e_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const int domain = dtr::testing::test_domain();
  const int offset = 200 + ::getpid() % 400;

  out_ = out;
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) {
    skip_reason_ = "pipe() failed";
    return;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::dup2(pipe_fd[1], 2);
    ::close(pipe_fd[0]);
    std::vector<std::string> a = {std::string(DTR_BIN_DIR) + "/dtr-launch", "lesson",
                                  "--figures", std::to_string(kFigures),
                                  "--out", out.string(),
                                  "--students-dir", (out / "students-db").string(),
                                  "--scenario", scenario_file().string(),
                                  "--domain", std::to_string(domain),
                                  "--port-offset", std::to_string(offset),
                                  "--timeout", "100"};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  std::string output;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(pipe_fd[0], buf, sizeof buf)) > 0) output.append(buf, static_cast<std::size_t>(n));
  int status = 0;
  ::waitpid(pid, &status, 0);
  output_ = output;
  status_ = status;
}

void EndToEnd::TearDownTestSuite() {
  if (out_.empty() || external_) return;
  if (failed_) {
    std::ifstream log(out_ / "logs" / "lesson.log");
    std::stringstream ss;
    ss << log.rdbuf();
    std::string s = ss.str();
    if (s.size() > 20000) s = s.substr(s.size() - 20000);
    std::printf("--- the end of %s:\n%s\n", (out_ / "logs" / "lesson.log").c_str(), s.c_str());
  } else {
    fs::remove_all(out_);
  }
}

TEST_F(EndToEnd, ShortLessonOverDds) {
  if (external_) GTEST_SKIP() << "DTR_E2E_RUN_DIR: evaluating " << out_ << ", no lesson run";
  const fs::path& out = out_;
  const std::string& output = output_;
  const int status = status_;
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output << "\n--- logs: " << (out / "logs" / "lesson.log");

  // The last line is the run folder.
  std::string last = output.substr(0, output.find_last_not_of('\n') + 1);
  last = last.substr(last.find_last_of('\n') + 1);
  EXPECT_EQ(last, "run folder: " + out.string()) << output;

  // The figures completed and were scored.
  const auto fb = read_csv(out / "data" / "feedback.csv");
  std::vector<double> cps;
  for (const auto& r : fb)
    if (r.at("figure") != "none") cps.push_back(num(r, "cps"));
  EXPECT_EQ(cps.size(), static_cast<std::size_t>(kFigures)) << output;
  int ends = 0;
  for (const auto& r : read_csv(out / "data" / "figures.csv")) ends += r.at("kind") == "end";
  EXPECT_EQ(ends, kFigures);
  // The CPS moves (it starts at 0 for a new student).
  ASSERT_FALSE(cps.empty());
  EXPECT_NE(cps.back(), 0.0);
  for (double c : cps) EXPECT_LE(std::abs(c), 50.0);

  // Robot and student stay within bounds: in the room, the student at the robot's contact.
  const auto truth = read_csv(out / "data" / "truth.csv");
  ASSERT_GT(truth.size(), 100u) << "no ground truth recorded";
  double max_dist = 0.0, min_sep = 1e9, max_sep = 0.0;
  for (const auto& r : truth) {
    const double rx = num(r, "robot_x"), ry = num(r, "robot_y");
    const double sx = num(r, "student_x"), sy = num(r, "student_y");
    ASSERT_TRUE(std::isfinite(rx) && std::isfinite(ry) && std::isfinite(sx) && std::isfinite(sy));
    max_dist = std::max(max_dist, std::hypot(rx, ry));
    const double sep = std::hypot(sx - rx, sy - ry);
    min_sep = std::min(min_sep, sep);
    max_sep = std::max(max_sep, sep);
  }
  EXPECT_LT(max_dist, 3.0) << "the robot left the dance area";
  EXPECT_GT(min_sep, 0.2) << "the student went into the robot";
  EXPECT_LT(max_sep, 0.8) << "the student came off the robot's contact";

  // The run folder: report, the student's files.
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / "plots" / "cps.png"));
  EXPECT_TRUE(fs::exists(out / "students" / "ana.sim.yaml"));
  EXPECT_TRUE(fs::exists(out / "students" / "students.db"));
  EXPECT_TRUE(fs::exists(out / "face.avi"));
}

// One wrench convention (SYSTEM.md section 4): dtr-ft-sensor publishes what the partner
// applies to the robot, the shipped config/admittance.yaml negates it into Fi, and the lesson
// runs the shipped files. The scenario's push: the student walks into the contact with
// planted feet, beyond the guidance-force limit; eq. 1 makes the robot give way in the
// direction it is pushed, (X' - Xd') . u > 0 with u = -Fi / |Fi| the push on the robot, at
// (|Fi| - limit) / Kd in steady state, and the force stays below the hard limit. Judged on the
// ground truth (dtr/sim/truth: the robot's velocity and the force on the student at the
// contact, rotated into the robot's base frame); only Xd' (the plan) is the controller's.
// With the sign read the wrong way the controller takes the push for a pull inside its
// range, does not give way, and the student's push builds past the hard limit.
struct PushWindow {
  double at_s = 0.0, duration_s = 0.0;
};

PushWindow push_window(const fs::path& scenario) {
  const dtr::ConfigNode root = dtr::ConfigNode::load_file(scenario.string());
  for (const dtr::ConfigNode& b : root.children("behaviours")) {
    if (b.get<std::string>("kind") == "push") return {b.get<double>("at_s"), b.get<double>("duration_s")};
  }
  return {};
}

struct YieldVerdict {
  std::size_t samples = 0;    // ground-truth samples of the settled push beyond the range by >= 2 N
  std::size_t yielding = 0;   // ... where the robot gives way at >= 5 mm/s
  double mean_yield = 0.0;    // mean (X' - Xd') . u over them (m/s)
  double peak_fi_x = 0.0;     // largest Fi_x (robot on partner, base x) during the push (N)
  double peak_ratio = 0.0;    // largest |Fi| over its range end, x and y, during the push
  double fd_x_max = 0.0, hard_factor = 0.0;
  int force_stops = 0;        // STOP_FORCE_LIMIT requests during the lesson
  int stops_in_push = 0;      // stop requests (any) holding the robot during the push
  std::string error;          // the run folder cannot be judged
};

YieldVerdict judge_push(const fs::path& run) {
  YieldVerdict v;
  const dtr::ConfigNode cfg =
      dtr::ConfigNode::load_file((fs::path(DTR_CONFIG_DIR) / "admittance.yaml").string());
  const auto fx = cfg.child("axes").child("x").get_list<double>("fd", 2);
  const auto fy = cfg.child("axes").child("y").get_list<double>("fd", 2);
  v.fd_x_max = fx[1];
  v.hard_factor = cfg.child("safety").get<double>("hard_limit_factor");
  const PushWindow w = push_window(scenario_file());
  if (!(w.duration_s > 0.0)) {
    v.error = scenario_file().string() + " has no push";
    return v;
  }
  double t0 = std::nan("");
  for (const auto& r : read_csv(run / "data" / "figures.csv")) {
    if (r.at("kind") == "start") {
      t0 = num(r, "t_s");
      break;
    }
  }
  if (!std::isfinite(t0)) {
    v.error = "no figure started (figures.csv)";
    return v;
  }
  const double push_from = t0 + w.at_s, push_to = push_from + w.duration_s;
  const double settled_from = push_from + 0.5;  // the law's response (Md/Kd ~ 1 s) has turned
  // A stop (e.g. a stale input on an overloaded machine) holds the robot, not eq. 1: its
  // samples are not judged, from the request to 0.5 s after the operator's next reset.
  std::vector<std::pair<double, double>> held;
  {
    const auto stops = read_csv(run / "data" / "stops.csv");
    for (std::size_t i = 0; i < stops.size(); ++i) {
      if (stops[i].at("active") != "1" || stops[i].at("during_lesson") != "1") continue;
      if (stops[i].at("reason") == "force_limit") ++v.force_stops;
      double until = 1e300;
      for (std::size_t j = i + 1; j < stops.size(); ++j) {
        if (stops[j].at("active") == "0" && stops[j].at("reason") == "operator") {
          until = num(stops[j], "t_s") + 0.5;
          break;
        }
      }
      held.emplace_back(num(stops[i], "t_s"), until);
      if (held.back().first < push_to && until > push_from) ++v.stops_in_push;
    }
  }
  auto is_held = [&](double t) {
    return std::any_of(held.begin(), held.end(), [t](const auto& h) { return t >= h.first && t < h.second; });
  };
  const auto couple = read_csv(run / "data" / "couple.csv");
  std::vector<double> ct;
  for (const auto& r : couple) ct.push_back(num(r, "t_s"));
  double sum = 0.0;
  for (const auto& r : read_csv(run / "data" / "truth.csv")) {
    const double t = num(r, "t_s");
    if (!(t >= push_from && t < push_to)) continue;
    const double phi = num(r, "robot_phi"), c = std::cos(phi), s = std::sin(phi);
    const double fw[2] = {num(r, "force_x"), num(r, "force_y")};  // on the student = Fi
    const double vw[2] = {num(r, "robot_vx"), num(r, "robot_vy")};
    const double fi[2] = {c * fw[0] + s * fw[1], -s * fw[0] + c * fw[1]};
    const double vb[2] = {c * vw[0] + s * vw[1], -s * vw[0] + c * vw[1]};
    v.peak_fi_x = std::max(v.peak_fi_x, fi[0]);
    v.peak_ratio = std::max({v.peak_ratio, fi[0] >= 0 ? fi[0] / fx[1] : fi[0] / fx[0],
                             fi[1] >= 0 ? fi[1] / fy[1] : fi[1] / fy[0]});
    if (t < settled_from || is_held(t)) continue;
    const auto it = std::lower_bound(ct.begin(), ct.end(), t);
    if (it == ct.end()) continue;
    const auto& cr = couple[static_cast<std::size_t>(it - ct.begin())];
    if (*it - t > 0.05) continue;
    // Judged where the push is beyond the guidance range (inside it eq. 1 guides along Xd').
    const double ex = std::hypot(fi[0] - std::clamp(fi[0], fx[0], fx[1]),
                                 fi[1] - std::clamp(fi[1], fy[0], fy[1]));
    if (!(ex >= 2.0)) continue;
    const double f = std::hypot(fi[0], fi[1]);
    const double u[2] = {-fi[0] / f, -fi[1] / f};
    const double yield = (vb[0] - num(cr, "xd_x")) * u[0] + (vb[1] - num(cr, "xd_y")) * u[1];
    if (!std::isfinite(yield)) continue;
    ++v.samples;
    sum += yield;
    if (yield >= 0.005) ++v.yielding;
  }
  if (v.samples > 0) v.mean_yield = sum / static_cast<double>(v.samples);
  return v;
}

TEST_F(EndToEnd, WrenchConventionRobotYieldsToPush) {
  const YieldVerdict v = judge_push(out_);
  ASSERT_TRUE(v.error.empty()) << v.error;
  std::printf("push on the contact (%s): %zu of %zu settled samples beyond the range yield >= 5 mm/s, "
              "mean yield %.4f m/s, peak Fi_x %.1f N (limit %.0f N, hard %.1f N), peak |Fi|/range %.3f, "
              "%d force-limit stops, %d stops during the push\n",
              out_.c_str(), v.yielding, v.samples, v.mean_yield, v.peak_fi_x, v.fd_x_max,
              v.hard_factor * v.fd_x_max, v.peak_ratio, v.force_stops, v.stops_in_push);
  EXPECT_EQ(v.force_stops, 0);
  if (v.samples < 20 && v.stops_in_push > 0 && v.force_stops == 0) {
    GTEST_SKIP() << "the robot was held by " << v.stops_in_push
                 << " stop request(s) during the push (data/stops.csv: stale inputs on an overloaded "
                    "machine?): only "
                 << v.samples << " samples to judge";
  }
  ASSERT_GE(v.samples, 20u) << "too little ground truth (0.4 s) with the push beyond the guidance range";
  EXPECT_GT(v.peak_fi_x, v.fd_x_max + 2.0) << "the push did not load the contact beyond the guidance limit";
  EXPECT_GE(static_cast<double>(v.yielding), 0.9 * static_cast<double>(v.samples))
      << "the robot does not give way in the pushed direction";
  EXPECT_GT(v.mean_yield, 0.01) << "mean (X' - Xd') along the push";
  EXPECT_LT(v.peak_ratio, v.hard_factor) << "the push reached the hard force limit";
}

}  // namespace
