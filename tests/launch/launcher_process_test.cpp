// dtr-launch as its users run it: starts the processes of a file with their arguments and
// environment, prefixes their output, reports a death (status and signal), restarts where
// the file says so, ends when an ends_deployment process exits, and on SIGINT stops every
// process (SIGKILL for one that ignores SIGINT) and exits 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;

struct Launch {
  pid_t pid = -1;
  int out = -1;
  std::string output;
  int status = -1;
};

std::string temp_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("dtr_launch_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = temp_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

Launch start(const std::vector<std::string>& args) {
  int p[2];
  EXPECT_EQ(::pipe(p), 0);
  Launch l;
  l.pid = ::fork();
  if (l.pid == 0) {
    ::dup2(p[1], 1);
    ::dup2(p[1], 2);
    ::close(p[0]);
    std::vector<std::string> a{std::string(DTR_BIN_DIR) + "/dtr-launch"};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::setenv("NO_COLOR", "1", 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(p[1]);
  l.out = p[0];
  ::fcntl(l.out, F_SETFL, O_NONBLOCK);
  return l;
}

// Reads output until `pred(output)` or the timeout.
template <typename P>
bool read_until(Launch& l, P pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred(l.output)) return true;
    pollfd f{l.out, POLLIN, 0};
    if (::poll(&f, 1, 50) > 0) {
      char b[4096];
      const ssize_t n = ::read(l.out, b, sizeof b);
      if (n > 0) l.output.append(b, static_cast<std::size_t>(n));
      if (n == 0) return pred(l.output);
    }
  }
  return pred(l.output);
}

bool wait_exit(Launch& l, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    read_until(l, [](const std::string&) { return false; }, 20ms);
    int st = 0;
    if (::waitpid(l.pid, &st, WNOHANG) == l.pid) {
      read_until(l, [](const std::string&) { return false; }, 100ms);
      l.status = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
      return true;
    }
  }
  return false;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }

// SYSTEM.md section 7: every executable takes --help, --config, --domain and --qos, and a
// usage error is one line naming the cause with a non-zero exit.
TEST(Launcher, CommonCommandLine) {
  const std::string f = write_file("cli.yaml", R"(
name: cli
variables: {DOMAIN: "0", QOS: default.xml}
boards:
  - name: b
    processes:
      - {name: p, command: /bin/echo, args: ["${DOMAIN}", "${QOS}"]}
)");
  Launch help = start({"--help"});
  ASSERT_TRUE(wait_exit(help, 10s));
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--config"), std::string::npos) << help.output;

  Launch none = start({});
  ASSERT_TRUE(wait_exit(none, 10s));
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(count(none.output, "\n"), 1u) << none.output;
  EXPECT_NE(none.output.find("dtr-launch: error: a deployment file is required"), std::string::npos) << none.output;

  Launch bad = start({"--config", f, "--no-such-option"});
  ASSERT_TRUE(wait_exit(bad, 10s));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("dtr-launch: error:"), std::string::npos) << bad.output;

  Launch checked = start({"--config", f, "--domain", "17", "--qos", "other.xml", "--check"});
  ASSERT_TRUE(wait_exit(checked, 10s));
  EXPECT_EQ(checked.status, 0) << checked.output;
  EXPECT_NE(checked.output.find("/bin/echo 17 other.xml"), std::string::npos) << checked.output;

  Launch missing = start({"--config", temp_dir() + "/missing.yaml"});
  ASSERT_TRUE(wait_exit(missing, 10s));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("missing.yaml"), std::string::npos) << missing.output;
}

TEST(Launcher, StartsPrefixesAndEndsWithTheDeployment) {
  const std::string f = write_file("ends.yaml", R"(
name: ends
variables: {WORD: hello}
boards:
  - name: one
    processes:
      - {name: greeter, command: /bin/sh, args: [-c, "echo ${WORD} $GREETING; echo oops >&2; sleep 30"], env: {GREETING: world}, ready_when: hello}
      - {name: finisher, command: /bin/sh, args: [-c, "echo done; exit 0"], after: [greeter], ends_deployment: true}
)");
  Launch l = start({f});
  ASSERT_TRUE(wait_exit(l, 10s)) << l.output;
  EXPECT_EQ(l.status, 0) << l.output;
  EXPECT_NE(l.output.find("[greeter]  hello world"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("[greeter]  oops"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("[finisher] done"), std::string::npos) << l.output;
  // finisher starts after greeter printed its ready line.
  EXPECT_LT(l.output.find("hello world"), l.output.find("started finisher")) << l.output;
  EXPECT_NE(l.output.find("it ends the deployment"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("greeter stopped"), std::string::npos) << l.output;
}

TEST(Launcher, ReportsADeathAndStopsTheDeploymentWhenRequired) {
  const std::string f = write_file("death.yaml", R"(
name: death
boards:
  - name: one
    processes:
      - {name: steady, command: sleep, args: ["30"]}
      - {name: fragile, command: /bin/sh, args: [-c, "sleep 0.3; exit 5"]}
)");
  Launch l = start({f});
  ASSERT_TRUE(wait_exit(l, 10s)) << l.output;
  EXPECT_EQ(l.status, 1) << l.output;
  EXPECT_NE(l.output.find("fragile exited with status 5"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("stopping the deployment (fragile is required)"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("steady stopped"), std::string::npos) << l.output;
}

TEST(Launcher, ReportsASignalAndRestartsWhereTheFileSaysSo) {
  const std::string f = write_file("restart.yaml", R"(
name: restart
boards:
  - name: one
    processes:
      - {name: crasher, command: /bin/sh, args: [-c, "echo up; kill -SEGV $$$$"], restart: on-failure, max_restarts: 2, restart_delay_s: 0.1}
)");
  Launch l = start({f});
  ASSERT_TRUE(wait_exit(l, 10s)) << l.output;
  EXPECT_EQ(l.status, 1) << l.output;
  EXPECT_EQ(count(l.output, "started crasher"), 3u) << l.output;
  EXPECT_EQ(count(l.output, "[crasher] up"), 3u) << l.output;
  EXPECT_NE(l.output.find("killed by signal 11 (SIGSEGV)"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("restart 2 of 2"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("no restarts left"), std::string::npos) << l.output;
}

TEST(Launcher, SigintStopsEveryProcessAndKillsOneThatIgnoresIt) {
  const std::string dir = temp_dir();
  const std::string f = write_file("sigint.yaml", R"(
name: sigint
variables: {DIR: ")" + dir + R"("}
boards:
  - name: one
    processes:
      - {name: polite, command: /bin/sh, args: [-c, "echo $$$$ > ${DIR}/polite.pid; exec sleep 60"]}
      - {name: stubborn, command: /bin/sh, args: [-c, "trap '' INT; echo $$$$ > ${DIR}/stubborn.pid; while true; do sleep 0.1; done"], stop_timeout_s: 1}
  - name: two
    processes:
      - {name: other, command: /bin/sh, args: [-c, "echo $$$$ > ${DIR}/other.pid; exec sleep 60"]}
)");
  for (const char* p : {"polite.pid", "stubborn.pid", "other.pid"}) std::filesystem::remove(dir + "/" + p);
  Launch l = start({f});
  auto pid_of = [&](const char* name) {
    std::ifstream in(dir + "/" + name);
    pid_t p = -1;
    in >> p;
    return p;
  };
  ASSERT_TRUE(read_until(l, [&](const std::string&) {
    return pid_of("polite.pid") > 0 && pid_of("stubborn.pid") > 0 && pid_of("other.pid") > 0;
  }, 10s)) << l.output;
  std::this_thread::sleep_for(200ms);
  const pid_t pids[3] = {pid_of("polite.pid"), pid_of("stubborn.pid"), pid_of("other.pid")};
  for (pid_t p : pids) ASSERT_TRUE(alive(p));
  ::kill(l.pid, SIGINT);
  ASSERT_TRUE(wait_exit(l, 10s)) << l.output;
  EXPECT_EQ(l.status, 0) << l.output;
  for (pid_t p : pids) EXPECT_FALSE(alive(p)) << "pid " << p << " survived\n" << l.output;
  EXPECT_NE(l.output.find("stubborn did not stop within 1 s: SIGKILL"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("polite stopped"), std::string::npos) << l.output;
}

TEST(Launcher, OneBoardOnlyAndMissingExecutables) {
  const std::string f = write_file("boards.yaml", R"(
name: boards
boards:
  - name: head
    processes:
      - {name: face, command: /bin/sh, args: [-c, "echo on-head"], ends_deployment: true}
  - name: base
    processes:
      - {name: missing, command: /nonexistent/dtr-nothing}
      - {name: maybe, command: /nonexistent/dtr-optional, optional: true}
)");
  Launch head = start({f, "--board", "head"});
  ASSERT_TRUE(wait_exit(head, 10s)) << head.output;
  EXPECT_EQ(head.status, 0) << head.output;
  EXPECT_NE(head.output.find("on-head"), std::string::npos);
  Launch base = start({f, "--board", "base"});
  ASSERT_TRUE(wait_exit(base, 10s)) << base.output;
  EXPECT_EQ(base.status, 1);
  EXPECT_NE(base.output.find("cannot start missing: /nonexistent/dtr-nothing not found"), std::string::npos)
      << base.output;
  EXPECT_NE(base.output.find("skipping maybe"), std::string::npos) << base.output;
  Launch bad = start({f, "--board", "arm"});
  ASSERT_TRUE(wait_exit(bad, 10s));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("no board 'arm'"), std::string::npos) << bad.output;
  Launch help = start({"--help"});
  ASSERT_TRUE(wait_exit(help, 10s));
  EXPECT_EQ(help.status, 0);
}

}  // namespace
