#pragma once
// Helpers of the face tests: temporary folders, child processes (the dtr-face binary,
// Xvfb) with their output in files, pixel access in RGB.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "dtr/face/face_config.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr::face::testing {

inline std::string make_temp_dir(const char* tag) {
  std::string tmpl = std::string("/tmp/dtr-face-") + tag + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = ::mkdtemp(buf.data());
  return d ? std::string(d) : std::string("/tmp");
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// A child process: argv[0] is the program path; stdout and stderr go to `log`. `env` adds
// or replaces variables ("NAME=value"); "-NAME" removes one.
class Child {
 public:
  Child() = default;
  Child(const std::vector<std::string>& argv, const std::string& log,
        const std::vector<std::string>& env = {}) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
      for (const auto& e : env) {
        if (!e.empty() && e[0] == '-') {
          ::unsetenv(e.c_str() + 1);
        } else {
          ::putenv(const_cast<char*>(e.c_str()));
        }
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      std::perror("execv");
      ::_exit(127);
    }
  }
  ~Child() { kill_and_wait(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& o) noexcept : pid_(o.pid_), status_(o.status_) { o.pid_ = -1; }
  Child& operator=(Child&& o) noexcept {
    kill_and_wait();
    pid_ = o.pid_;
    status_ = o.status_;
    o.pid_ = -1;
    return *this;
  }

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0) return false;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      pid_ = -1;
      return false;
    }
    return true;
  }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  // Waits up to `timeout` for the exit; returns the exit code, or -1 (still running / killed
  // by a signal).
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (pid_ > 0) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  int stop(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    signal(SIGTERM);
    const int rc = wait(timeout);
    kill_and_wait();
    return rc;
  }
  void kill_and_wait() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
};

// Runs a program to completion; returns its exit code (-1 on a signal) and its output.
inline int run_program(const std::vector<std::string>& argv, std::string& output,
                       const std::vector<std::string>& env = {}) {
  const std::string log = make_temp_dir("run") + "/out.txt";
  Child c(argv, log, env);
  const int rc = c.wait(std::chrono::seconds(60));
  output = read_file(log);
  return rc;
}

// Pixel at p of a BGR frame, as RGB.
inline Rgb rgb_at(const cv::Mat& bgr, cv::Point p) {
  const cv::Vec3b v = bgr.at<cv::Vec3b>(p);
  return Rgb{v[2], v[1], v[0]};
}

inline std::string text(const Rgb& c) {
  return "(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")";
}

inline int distance(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

inline int test_domain(int salt) { return dtr::testing::test_domain(salt); }

inline std::string binary() { return std::string(DTR_BIN_DIR) + "/dtr-face"; }
inline std::string test_config() { return std::string(DTR_SOURCE_DIR) + "/tests/face/data/face_test.yaml"; }
inline std::string qos_file() { return std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml"; }

}  // namespace dtr::face::testing
