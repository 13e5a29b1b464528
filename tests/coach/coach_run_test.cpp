// `dtr-coach run` over DDS (loopback profile, a private domain): the latched gains arrive at
// once, a performed figure is scored, published and stored, a bad event is rejected with a
// reason, SIGTERM stops it cleanly (exit 0), and the practice is in the database.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "dtr/coach/coach_store.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr::coach {
namespace {

using namespace std::chrono_literals;

int test_domain() { return dtr::testing::test_domain(); }

template <typename T>
bool take_within(Reader<T>& r, T& out, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (r.take(out)) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// The first sample that satisfies `pred` (the node may repeat its latched samples for a new
// reader, so earlier ones are skipped).
template <typename T, typename Pred>
bool take_until(Reader<T>& r, T& out, Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (r.take(out) && pred(out)) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CoachRun, ScoresAFigureOverDds) {
  char tmpl[] = "/tmp/dtr-coach-run-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl, db = dir + "/coach.sqlite", err = dir + "/stderr";
  const std::string qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  const std::string domain = std::to_string(test_domain());

  const std::string exe = std::string(DTR_BIN_DIR) + "/dtr-coach";
  std::vector<std::string> args = {exe, "run", "--student", "eva", "--db", db,
                                   "--domain", domain, "--qos", qos};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Whatever fails below, the node does not outlive the test.
  struct Reaper {
    pid_t& pid;
    ~Reaper() {
      if (pid > 0) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
    }
  } reaper{pid};

  DdsOptions o;
  o.domain = test_domain();
  o.qos_file = qos;
  o.name = "coach-run-test";
  Participant p(o);
  auto events = p.make_writer<msg::FigureEvent>(topics::kFigureEvent);
  auto couple = p.make_writer<msg::CoupleState>(topics::kCoupleState);
  auto gains_r = p.make_reader<msg::AdmittanceGains>(topics::kGains);
  auto feedback_r = p.make_reader<msg::CoachFeedback>(topics::kFeedback);

  // Latched at start: this student's gains (no history: G = 0.5, Kd_x = 123.75).
  msg::AdmittanceGains g;
  ASSERT_TRUE(take_within(gains_r, g, 20000ms))
      << "gains matched " << gains_r.matched() << ", feedback matched " << feedback_r.matched()
      << ", events matched " << events.matched() << "\n" << read_file(err);
  EXPECT_EQ(g.student_id(), "eva");
  EXPECT_DOUBLE_EQ(g.kd()[0], 123.75);
  ASSERT_TRUE(events.wait_for_readers(1, 10000ms));
  ASSERT_TRUE(couple.wait_for_readers(1, 10000ms));
  msg::CoachFeedback fb;
  ASSERT_TRUE(take_within(feedback_r, fb, 5000ms));  // the initial one
  EXPECT_EQ(fb.online_zone(), msg::ZONE_NONE);

  // A bad event (figure 9) bypassing our writer's validation: rejected, never scored.
  msg::FigureEvent bad;
  bad.kind(msg::FIGURE_START);
  bad.figure(9);
  bad.header().seq(1);
  ASSERT_TRUE(events.raw()->write(&bad));

  std::int64_t t = 1'000'000'000;
  msg::FigureEvent e;
  e.kind(msg::FIGURE_START);
  e.figure(msg::FIG_CCLB);
  e.header().stamp_ns(t);
  ASSERT_EQ(events.write(e), nullptr);
  std::this_thread::sleep_for(200ms);
  msg::CoupleState s;
  std::array<double, 7> xd{}, x{};
  xd[1] = 0.3;
  x[1] = 0.3 - 0.12;  // y error 0.12 m/s = 12 cm/s -> E = 4 cm/s: green at n = 0
  s.xd_dot(xd);
  s.x_dot(x);
  s.figure(msg::FIG_CCLB);
  for (int k = 0; k < 50; ++k) {
    s.header().stamp_ns(t + k * 1'000'000);
    ASSERT_EQ(couple.write(s), nullptr);
    std::this_thread::sleep_for(2ms);
  }
  // A NaN sample in the middle (bypassing validation): rejected, not averaged (E stays 4).
  msg::CoupleState nan_state = s;
  auto xn = nan_state.x_dot();
  xn[0] = std::nan("");
  nan_state.x_dot(xn);
  nan_state.header().seq(1000);
  ASSERT_TRUE(couple.raw()->write(&nan_state));
  std::this_thread::sleep_for(300ms);
  e.kind(msg::FIGURE_END);
  e.header().stamp_ns(t + 60'000'000);
  ASSERT_EQ(events.write(e), nullptr);

  ASSERT_TRUE(take_until(feedback_r, fb,
                         [](const msg::CoachFeedback& f) { return f.figure() != msg::FIG_NONE; },
                         5000ms))
      << read_file(err);
  EXPECT_EQ(fb.figure(), msg::FIG_CCLB);
  EXPECT_NEAR(fb.error(), 4.0, 1e-9);
  EXPECT_EQ(fb.online_zone(), msg::ZONE_GREEN);
  EXPECT_EQ(fb.cps(), 0.0);  // green: Z = 0
  ASSERT_TRUE(take_until(gains_r, g,
                         [](const msg::AdmittanceGains& a) { return a.header().stamp_ns() ==
                                                                    1'060'000'000; },
                         5000ms));
  EXPECT_DOUBLE_EQ(g.kd()[0], 123.75);  // G* = 0 again -> the same gains

  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  pid = -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_file(err);
  const std::string log = read_file(err);
  EXPECT_NE(log.find("input rejected (not scored): figure out of range"), std::string::npos)
      << log;
  EXPECT_NE(log.find("couple state rejected (not scored, 1 so far): x_dot not finite"),
            std::string::npos)
      << log;

  CoachStore store(db);
  EXPECT_EQ(store.practice_count(), 1);
  EXPECT_TRUE(store.verify().empty());
  const auto eva = store.find_student("eva");
  ASSERT_TRUE(eva.has_value());
  EXPECT_EQ(eva->state.figures[figure_index(Figure::cclb)].practices, 1u);
}

}  // namespace
}  // namespace dtr::coach
