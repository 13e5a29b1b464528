// Issue 15 item 5, no practice lost: `dtr-coach run` is killed with SIGKILL at a random moment
// 0-500 ms after a figure ends, at least 20 times in one lesson, and restarted each time. A
// publisher plays the controller: couple states at 100 Hz without a pause (best effort,
// volatile, as dtr-admittance writes them) and figure events (reliable, transient local, keep
// last 32: a restarted coach gets the history again). At the end, from the database alone:
// every figure end sent is stored exactly once, as a practice or as a loss with its reason;
// every stored practice has the error, the sample count, n, CPS and gains the coach computes
// for the same figures uninterrupted (bit for bit); the tables are consistent. Once, the coach
// stays dead until the next figure has started: that figure must be recorded lost
// ("incomplete"), not scored from the states after the restart.
//
// Seed: DTR_COACH_KILL_SEED (default: random, printed); figures: DTR_COACH_KILL_FIGURES.
// Kill delays: uniform in 0-500 ms, every 5th figure in 0-20 ms.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "dtr/coach/coach.hpp"
#include "dtr/coach/coach_store.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr::coach {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t kStepNs = 10'000'000;  // 100 Hz, as dtr-admittance's couple state
constexpr int kIdleSteps = 30;                // between figures (the couple states go on)

struct PlannedFigure {
  msg::Figure figure = msg::FIG_FORWARD;
  std::vector<std::array<double, 7>> x_dot;  // one per couple state of the figure
  bool kill_after = false;
  bool next_while_down = false;  // the next figure starts while the coach is dead
  int kill_delay_ms = 0;
  std::int64_t start_ns = 0, end_ns = 0;     // set by the publisher
};

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::array<double, 7> xd_dot() {
  std::array<double, 7> xd{};
  xd[0] = 0.3;
  xd[1] = -0.2;
  xd[2] = 0.5;
  return xd;
}

class CoachProcess {
 public:
  CoachProcess(std::vector<std::string> args, std::string log) : args_(std::move(args)), log_(std::move(log)) {}
  ~CoachProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool start() {
    std::vector<char*> argv;
    for (auto& a : args_) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int rc = posix_spawn(&pid_, args_[0].c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0;
  }
  void sigkill() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  int terminate() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  bool alive() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  std::vector<std::string> args_;
  std::string log_;
  pid_t pid_ = -1;
};

// Rows of a figure end in the database (read-only, without the store: the coach is dead or
// running).
struct Rows {
  int practices = 0, losses = 0;
};
Rows rows_for(const std::string& db, std::int64_t stamp) {
  Rows r;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return r;
  }
  sqlite3_busy_timeout(h, 5000);
  for (int t = 0; t < 2; ++t) {
    sqlite3_stmt* s = nullptr;
    const char* sql = t == 0 ? "SELECT count(*) FROM practices WHERE stamp_ns = ?"
                             : "SELECT count(*) FROM figure_losses WHERE stamp_ns = ?";
    if (sqlite3_prepare_v2(h, sql, -1, &s, nullptr) == SQLITE_OK) {
      sqlite3_bind_int64(s, 1, stamp);
      if (sqlite3_step(s) == SQLITE_ROW) (t == 0 ? r.practices : r.losses) = sqlite3_column_int(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return r;
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

TEST(CoachKill, NoPracticeLostWhenKilledAfterFigureEnds) {
  const auto t_begin = Clock::now();
  std::uint64_t seed = std::random_device{}();
  if (const char* s = std::getenv("DTR_COACH_KILL_SEED"); s && *s) seed = std::strtoull(s, nullptr, 10);
  const int n_figures = std::max(22, env_int("DTR_COACH_KILL_FIGURES", 24));
  std::printf("coach_kill: seed %llu (DTR_COACH_KILL_SEED=%llu reproduces), %d figures\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed), n_figures);
  std::mt19937_64 rng(seed);

  // The lesson: random figures, lengths and errors; a kill after all but two of them.
  std::vector<PlannedFigure> plan(static_cast<std::size_t>(n_figures));
  std::uniform_int_distribution<int> fig(msg::FIG_FORWARD, msg::FIG_CCRB), len(30, 80), delay(0, 500);
  std::uniform_real_distribution<double> level(0.01, 0.3), noise(-0.02, 0.02);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    PlannedFigure& p = plan[i];
    p.figure = static_cast<msg::Figure>(fig(rng));
    const int n = len(rng);
    const double e = level(rng);
    for (int k = 0; k < n; ++k) {
      auto x = xd_dot();
      x[0] -= e + noise(rng);
      x[1] += 0.5 * e + noise(rng);
      x[2] -= noise(rng);
      p.x_dot.push_back(x);
    }
    p.kill_after = i != 3 && i + 1 != plan.size();
    p.next_while_down = i == 9;
    // Uniform in 0-500 ms; every 5th in 0-20 ms, where the figure end (or the last couple
    // states of the figure) may not have been taken yet.
    p.kill_delay_ms = i % 5 == 0 ? delay(rng) % 21 : delay(rng);
  }
  int kills_planned = 0;
  for (const auto& p : plan) kills_planned += p.kill_after;
  ASSERT_GE(kills_planned, 20);

  char tmpl[] = "/tmp/dtr-coach-kill-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl, db = dir + "/coach.sqlite", log = dir + "/coach.log";
  const std::string qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  const std::string config = std::string(DTR_CONFIG_DIR) + "/coach.yaml";
  const int domain = dtr::testing::test_domain();
  CoachProcess coach({std::string(DTR_BIN_DIR) + "/dtr-coach", "run", "--student", "kim", "--db", db,
                      "--domain", std::to_string(domain), "--qos", qos, "--config", config},
                     log);

  DdsOptions o;
  o.domain = domain;
  o.qos_file = qos;
  o.name = "dtr-admittance";  // the figure ends' source, as the controller's
  Participant participant(o);
  auto events = participant.make_writer<msg::FigureEvent>(topics::kFigureEvent);
  auto couple = participant.make_writer<msg::CoupleState>(topics::kCoupleState);

  auto total_matches = [&] {
    eprosima::fastdds::dds::PublicationMatchedStatus a, b;
    events.raw()->get_publication_matched_status(a);
    couple.raw()->get_publication_matched_status(b);
    return std::make_pair(a.total_count, b.total_count);
  };
  // Starts the coach and waits until both our writers matched its readers.
  auto start_coach = [&]() -> bool {
    const auto before = total_matches();
    if (!coach.start()) return false;
    const auto end = Clock::now() + 20s;
    while (Clock::now() < end) {
      const auto now = total_matches();
      if (now.first > before.first && now.second > before.second) {
        // The reader side matches as well; and a restarted coach loses a burst of couple
        // states (~0.3 s) shortly after its first ones (Fast DDS 2.9, shared memory): the
        // next figure starts after that, as an operator would resume the lesson.
        std::this_thread::sleep_for(800ms);
        return true;
      }
      std::this_thread::sleep_for(5ms);
    }
    return false;
  };

  // The controller: couple states every 10 ms, figure events at their steps (the event
  // written before the couple state of the same step, as dtr-admittance does).
  std::atomic<bool> stop{false};
  std::atomic<int> granted{0};  // the controller may start figures [0, granted)
  std::atomic<int> ends_written{0}, starts_written{0};
  std::mutex plan_mutex;
  std::thread controller([&] {
    const std::int64_t t0 = 1'700'000'000'000'000'000LL;
    std::int64_t step = 0;
    std::size_t next = 0;
    int in_figure = -1, k = 0, idle = 0;
    msg::CoupleState s;
    msg::FigureEvent e;
    auto wake = Clock::now();
    while (!stop) {
      const std::int64_t t = t0 + step * kStepNs;
      auto x = xd_dot();
      msg::Figure f = msg::FIG_NONE;
      if (in_figure < 0 && static_cast<int>(next) < granted.load() && idle >= kIdleSteps &&
          next < plan.size()) {
        in_figure = static_cast<int>(next++);
        k = 0;
        std::lock_guard<std::mutex> lock(plan_mutex);
        PlannedFigure& p = plan[static_cast<std::size_t>(in_figure)];
        p.start_ns = t;
        e = msg::FigureEvent{};
        e.kind(msg::FIGURE_START);
        e.figure(p.figure);
        e.figure_index(static_cast<std::uint32_t>(in_figure));
        e.header().stamp_ns(t);
        events.write(e);
        starts_written = in_figure + 1;
      }
      if (in_figure >= 0) {
        PlannedFigure& p = plan[static_cast<std::size_t>(in_figure)];
        if (k == static_cast<int>(p.x_dot.size())) {
          {
            std::lock_guard<std::mutex> lock(plan_mutex);
            p.end_ns = t;
          }
          e = msg::FigureEvent{};
          e.kind(msg::FIGURE_END);
          e.figure(p.figure);
          e.figure_index(static_cast<std::uint32_t>(in_figure));
          e.header().stamp_ns(t);
          events.write(e);
          ends_written = in_figure + 1;
          in_figure = -1;
          idle = 0;
        } else {
          x = p.x_dot[static_cast<std::size_t>(k++)];
          f = p.figure;
        }
      } else {
        ++idle;
      }
      s.header().stamp_ns(t);
      s.xd_dot(xd_dot());
      s.x_dot(x);
      s.figure(f);
      couple.write(s);
      ++step;
      wake += std::chrono::nanoseconds(kStepNs);
      std::this_thread::sleep_until(wake);
    }
  });
  struct Joiner {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Joiner() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } joiner{stop, controller};

  ASSERT_TRUE(start_coach()) << read_file(log);
  granted = 1;

  int kills = 0, stored_at_kill = 0, rescued = 0;
  int min_delay = 1000, max_delay = -1;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto deadline = Clock::now() + 30s;
    while (ends_written.load() <= static_cast<int>(i) && Clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_GT(ends_written.load(), static_cast<int>(i)) << "figure " << i << " never ended\n"
                                                        << read_file(log);
    if (!plan[i].kill_after) {
      granted = static_cast<int>(i) + 2;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(plan[i].kill_delay_ms));
    ASSERT_TRUE(coach.alive()) << read_file(log);
    coach.sigkill();
    ++kills;
    min_delay = std::min(min_delay, plan[i].kill_delay_ms);
    max_delay = std::max(max_delay, plan[i].kill_delay_ms);
    std::int64_t end_ns;
    {
      std::lock_guard<std::mutex> lock(plan_mutex);
      end_ns = plan[i].end_ns;
    }
    if (plan[i].next_while_down) {
      // The coach stays down until the next figure has started: that one cannot be scored.
      granted = static_cast<int>(i) + 2;
      const auto until = Clock::now() + 10s;
      while (starts_written.load() <= static_cast<int>(i + 1) && Clock::now() < until) {
        std::this_thread::sleep_for(1ms);
      }
      std::this_thread::sleep_for(100ms);
    }
    const Rows at_kill = rows_for(db, end_ns);
    const bool stored = at_kill.practices + at_kill.losses > 0;
    stored_at_kill += stored;
    ASSERT_TRUE(start_coach()) << "restart " << kills << "\n" << read_file(log);
    if (!stored) {
      // Killed before the figure was stored: the restarted coach must score it from its inbox.
      const auto end = Clock::now() + 5s;
      while (rows_for(db, end_ns).practices + rows_for(db, end_ns).losses == 0 && Clock::now() < end) {
        std::this_thread::sleep_for(20ms);
      }
      rescued += rows_for(db, end_ns).practices > 0;
    }
    granted = static_cast<int>(i) + 2;  // the next figure starts with the coach running
  }
  std::this_thread::sleep_for(1000ms);  // the last figure scored
  stop = true;
  controller.join();
  EXPECT_EQ(coach.terminate(), 0) << read_file(log);

  // The uninterrupted coach over the same figures, and a second one over the stored ones
  // only (equal to the first when nothing was lost).
  const CoachConfig cfg = CoachConfig::load_file(config);
  Coach all(cfg, cfg.mode);
  Coach kept(cfg, cfg.mode);
  all.begin_session();
  kept.begin_session();

  CoachStore store(db);
  ASSERT_EQ(store.integrity_check(), "ok");
  const auto problems = store.verify();
  EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems.front());
  const auto kim = store.find_student("kim");
  ASSERT_TRUE(kim.has_value());
  const auto practices = store.practices(kim->id);
  const auto losses = store.losses();
  std::map<std::int64_t, const PracticeResult*> by_stamp;
  for (const auto& p : practices) {
    EXPECT_EQ(by_stamp.count(p.result.stamp_ns), 0u) << "figure end stored twice: " << p.result.stamp_ns;
    by_stamp[p.result.stamp_ns] = &p.result;
  }
  std::map<std::int64_t, std::string> lost;
  for (const auto& l : losses) {
    EXPECT_EQ(lost.count(l.id.stamp_ns), 0u) << "figure end lost twice: " << l.id.stamp_ns;
    EXPECT_FALSE(l.reason.empty());
    lost[l.id.stamp_ns] = l.reason;
  }

  int stored = 0, short_figures = 0;
  std::size_t next_practice = 0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlannedFigure& p = plan[i];
    const Figure f = static_cast<Figure>(p.figure - msg::FIG_FORWARD);
    // Uninterrupted: every figure.
    PracticeResult ref{};
    all.begin_figure(p.start_ns, f);
    for (const auto& x : p.x_dot) all.add_sample(xd_dot(), x);
    ASSERT_EQ(all.end_figure(p.end_ns, f, ref), CoachStatus::ok);

    const bool is_stored = by_stamp.count(p.end_ns) > 0, is_lost = lost.count(p.end_ns) > 0;
    EXPECT_TRUE(is_stored != is_lost) << "figure " << i << " (end " << p.end_ns << "): stored "
                                      << is_stored << ", lost " << is_lost;
    if (i > 0 && plan[i - 1].next_while_down) {
      // Started while the coach was dead: recorded lost as incomplete, never scored from part.
      EXPECT_TRUE(is_lost) << "figure " << i << " started while the coach was down, yet stored";
      if (is_lost) {
        EXPECT_NE(lost[p.end_ns].find("incomplete: dtr-coach was not running for part of this figure"),
                  std::string::npos) << lost[p.end_ns];
      }
    }
    if (!is_stored) {
      if (is_lost) std::printf("coach_kill: figure %zu not scored: %s\n", i, lost[p.end_ns].c_str());
      continue;
    }
    ++stored;
    const PracticeResult& got = *by_stamp[p.end_ns];
    PracticeResult want{};
    if (got.samples == p.x_dot.size()) {
      kept.begin_figure(p.start_ns, f);
      for (const auto& x : p.x_dot) kept.add_sample(xd_dot(), x);
      ASSERT_EQ(kept.end_figure(p.end_ns, f, want), CoachStatus::ok);
      EXPECT_EQ(got.error, ref.error) << "figure " << i;  // its own samples, all of them
    } else {
      // Couple states are best effort: one lost on the way (not across a restart) is not
      // scored, and the coach says so ("lost on the way"); the figure is scored from the rest.
      ++short_figures;
      EXPECT_EQ(got.samples + got.missed, p.x_dot.size())
          << "figure " << i << " scored from " << got.samples << " of " << p.x_dot.size()
          << " couple states, " << got.missed << " recorded missed";
      ASSERT_EQ(kept.score_figure(p.end_ns, f, got.error, want), CoachStatus::ok);
      std::printf("coach_kill: figure %zu scored from %llu of %zu couple states (%llu lost on the "
                  "way, recorded in practices.missed)\n", i, static_cast<unsigned long long>(got.samples),
                  p.x_dot.size(), static_cast<unsigned long long>(got.missed));
    }
    EXPECT_EQ(got.practice, want.practice) << "figure " << i;
    EXPECT_EQ(got.n, want.n) << "figure " << i;
    EXPECT_EQ(got.cps, want.cps) << "figure " << i;
    EXPECT_EQ(got.gains.kd[0], want.gains.kd[0]) << "figure " << i;
    EXPECT_EQ(got.gains.kf, want.gains.kf) << "figure " << i;
    EXPECT_EQ(got.practice, ++next_practice);
  }
  EXPECT_EQ(practices.size(), static_cast<std::size_t>(stored));
  EXPECT_EQ(kim->state.practices, kept.student().practices);
  // Only the figure started while the coach was down is lost.
  EXPECT_EQ(lost.size(), 1u);
  const double secs = std::chrono::duration<double>(Clock::now() - t_begin).count();
  std::printf(
      "coach_kill: %d kills (%d-%d ms after a figure end), %zu figure ends sent, %d stored as "
      "practices (%d of them from fewer couple states: transport loss), %zu recorded lost; %d kills came before the practice was stored, %d of them "
      "scored after the restart from the inbox; final CPS %.3f (uninterrupted, all figures: %.3f), %.0f s\n",
      kills, min_delay, max_delay, plan.size(), stored, short_figures, lost.size(), kills - stored_at_kill, rescued,
      kim->state.cps.cps, all.student().cps.cps, secs);
  EXPECT_GE(kills, 20);
  if (::testing::Test::HasFailure()) std::printf("%s\n", read_file(log).c_str());
}

}  // namespace
}  // namespace dtr::coach
