// An executable under a Type=notify unit: READY=1 once active, WATCHDOG=1 from its loop at
// least every quarter of WatchdogSec, STOPPING=1 when it deactivates. systemd's side is played
// by a datagram socket in NOTIFY_SOCKET, as the service manager does. The executable is
// dtr-face (headless; its loop feeds the health reporter like every component's).
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>
#include "dtr/testing/test_domain.hpp"

namespace {

TEST(SystemdNotify, ReadyWatchdogFromTheLoopAndStopping) {
  const std::string exe = std::string(DTR_BIN_DIR) + "/dtr-face";
  if (::access(exe.c_str(), X_OK) != 0) GTEST_SKIP() << exe << " is not built";
  const std::string path =
      (std::filesystem::temp_directory_path() / ("dtr_notify_" + std::to_string(::getpid()))).string();
  ::unlink(path.c_str());
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "400000", 1);  // WatchdogSec=0.4s: a kick at least every 100 ms
    ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    ::unsetenv("DISPLAY");
    const std::string domain = std::to_string(dtr::testing::test_domain());
    std::vector<std::string> a = {exe, "--headless", "--duration", "2.5", "--domain", domain,
                                  "--snapshot", path + ".png", "run"};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::vector<std::pair<double, std::string>> got;
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char buf[256];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0)
        got.emplace_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                         std::string(buf, static_cast<std::size_t>(n)));
      continue;
    }
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ::close(fd);
  ::unlink(path.c_str());
  ASSERT_TRUE(exited) << "dtr-face did not stop after --duration";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);

  double ready_t = -1, stopping_t = -1, max_gap = 0, last_kick = -1;
  int kicks = 0;
  for (const auto& [t, m] : got) {
    if (m == "READY=1" && ready_t < 0) ready_t = t;
    if (m == "STOPPING=1") stopping_t = t;
    if (m == "WATCHDOG=1" && ready_t >= 0 && stopping_t < 0) {
      if (last_kick >= 0) max_gap = std::max(max_gap, t - last_kick);
      last_kick = t;
      ++kicks;
    }
  }
  ASSERT_GE(ready_t, 0.0) << "no READY=1";
  ASSERT_GE(stopping_t, ready_t) << "no STOPPING=1 after READY=1";
  // ~2.5 s active, a kick every >= 100 ms (a quarter of the period): at least a dozen, and
  // never a gap near the 0.4 s period.
  EXPECT_GE(kicks, 12) << "watchdog kicks while active";
  EXPECT_LT(max_gap, 0.3) << "longest gap between kicks (s)";
  std::printf("READY at %.2f s, STOPPING at %.2f s, %d kicks, longest gap %.0f ms\n", ready_t, stopping_t,
              kicks, max_gap * 1e3);
}

}  // namespace
