#pragma once
// Helpers for the tests of dtr-monitor, dtr-record and dtr-replay: child processes with
// captured output and timeouts, a loopback DDS domain from the test's pid, temp folders.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr::testing {

// test_domain(salt): a DDS domain of our own (dtr/testing/test_domain.hpp).

inline std::string loopback_qos() { return std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml"; }
inline std::string bin(const std::string& name) { return std::string(DTR_BIN_DIR) + "/" + name; }
inline std::string test_bin(const std::string& name) { return std::string(DTR_TEST_BIN_DIR) + "/" + name; }

inline std::string temp_dir(const std::string& tag) {
  std::string t = "/tmp/dtr-" + tag + "-XXXXXX";
  if (mkdtemp(t.data()) == nullptr) return "/tmp";
  return t;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

inline bool file_exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

inline long file_size(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

// A child process with stdout and stderr redirected to files.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }

  bool start(const std::vector<std::string>& args, const std::string& out_path, const std::string& err_path) {
    out_ = out_path;
    err_ = err_path;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
    return rc == 0;
  }
  // Exit status, -2 after a timeout (the child is then killed), 128+N for a signal.
  int wait(double timeout_s) {
    if (pid_ <= 0) return -3;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &st, 0);
        pid_ = -1;
        return -2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  pid_t pid() const { return pid_; }
  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }

 private:
  pid_t pid_ = -1;
  std::string out_;
  std::string err_;
};

// Runs to completion; returns the exit status (-2 on timeout).
inline int run(const std::vector<std::string>& args, const std::string& dir, double timeout_s,
               std::string* out = nullptr, std::string* err = nullptr) {
  static int n = 0;
  const std::string base = dir + "/run" + std::to_string(n++);
  Child c;
  if (!c.start(args, base + ".out", base + ".err")) return -3;
  const int rc = c.wait(timeout_s);
  if (out) *out = c.out();
  if (err) *err = c.err();
  return rc;
}

// Waits until `pred` holds or the timeout passes.
template <typename Pred>
bool eventually(double timeout_s, Pred pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace dtr::testing
