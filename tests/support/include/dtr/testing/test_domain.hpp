#pragma once
// The DDS domain of a test process. ctest runs two tests at a time, and two tests on one
// domain read each other's samples: face_window once drew the eyes of coach_kill's real
// coach, because both had picked a domain from the pid. So a domain is reserved: held with
// flock(2) on /tmp/dtr-test-domains/<domain> for the life of the process (the kernel drops
// the lock when the process dies, however it dies), and a second process scans on.
//
// test_domain(salt) reserves one domain per salt and returns the same one on every call of
// that salt, so helpers may call it repeatedly. DTR_TEST_DOMAIN=D (a shared machine):
// D + salt % 4, unchecked, as before.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace dtr::testing {

// Domains a test may take: [20, 230). Fast DDS's default port mapping ends at domain 232;
// below 20 are the fixed domains of the RUN_SERIAL suites and the examples in the docs.
constexpr int kFirstTestDomain = 20;
constexpr int kTestDomainCount = 210;

inline int test_domain(int salt = 0) {
  if (const char* d = std::getenv("DTR_TEST_DOMAIN")) return std::atoi(d) + salt % 4;
  static std::mutex mutex;
  static std::map<int, int> reserved;  // salt -> domain, held until exit
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = reserved.find(salt); it != reserved.end()) return it->second;
  const std::string dir = "/tmp/dtr-test-domains";
  ::mkdir(dir.c_str(), 01777);  // sticky and world-writable like /tmp: several users' tests
  const int start = static_cast<int>((static_cast<long>(::getpid()) * 7 + salt * 13) % kTestDomainCount);
  for (int i = 0; i < kTestDomainCount; ++i) {
    const int domain = kFirstTestDomain + (start + i) % kTestDomainCount;
    bool taken = false;
    for (const auto& [s, d] : reserved) taken = taken || d == domain;
    if (taken) continue;
    const std::string path = dir + "/" + std::to_string(domain);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      reserved.emplace(salt, domain);  // fd stays open: the lock lasts as long as the process
      return domain;
    }
    ::close(fd);
  }
  throw std::runtime_error("test_domain: every DDS domain in [20, 230) is held by another test "
                           "process (locks in /tmp/dtr-test-domains)");
}

}  // namespace dtr::testing
