// Any DDS vendor can read our topics (SYSTEM.md section 2): an Eclipse Cyclone DDS reader,
// a separate process with types compiled from idl/dtr.idl by Cyclone's idlc, receives a
// best-effort stream (dtr/ft/wrench) and a reliable transient-local sample
// (dtr/coach/feedback, written before the reader exists) from our Fast DDS writers, with
// every value intact.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>
#include <string>

#include "dtr/common/dds.hpp"
#include "dtr/testing/test_domain.hpp"

extern char** environ;

namespace dtr {
namespace {

using ::testing::HasSubstr;

TEST(CycloneInterop, CycloneReaderReadsFastDdsWrenchAndFeedback) {
  const int domain = dtr::testing::test_domain();
  DdsOptions o;
  o.domain = domain;
  o.qos_file = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  o.name = "interop_writer";
  Participant p(o);
  auto wrench_writer = p.make_writer<msg::Wrench>(topics::kWrench);
  auto feedback_writer = p.make_writer<msg::CoachFeedback>(topics::kFeedback);

  // Latched feedback written before the Cyclone reader starts: transient local delivers it.
  msg::CoachFeedback fb;
  fb.header().stamp_ns(42);
  fb.student_id("student-7");
  fb.figure(msg::FIG_CCLF);
  fb.cps(12.5);
  fb.online_zone(msg::ZONE_GREEN);
  fb.colour(msg::ZONE_GREEN);
  fb.error(3.25);
  fb.accuracy(0.5);
  ASSERT_EQ(feedback_writer.write(fb), nullptr);

  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  const std::string path = std::string(DTR_TEST_BIN_DIR) + "/cyclone_reader";
  const std::string d = std::to_string(domain);
  char* argv[] = {const_cast<char*>(path.c_str()), const_cast<char*>(d.c_str()),
                  const_cast<char*>("200"), const_cast<char*>("15"), nullptr};
  const std::string uri = std::string("CYCLONEDDS_URI=file://") + DTR_CYCLONE_CONFIG;
  std::vector<char*> env;
  for (char** e = environ; *e; ++e) env.push_back(*e);
  env.push_back(const_cast<char*>(uri.c_str()));
  env.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, path.c_str(), &actions, nullptr, argv, env.data()), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);

  // Drain the reader's output while it runs (a full pipe would block it).
  std::string out;
  std::thread drain([&out, fd = fds[0]] {
    char buf[4096];
    ssize_t n;
    while ((n = read(fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    close(fd);
  });
  struct Joiner {
    std::thread& t;
    pid_t pid;
    ~Joiner() {
      if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) kill(pid, SIGKILL);
      if (t.joinable()) t.join();
    }
  } joiner{drain, pid};
  ASSERT_TRUE(wrench_writer.wait_for_readers(1, std::chrono::seconds(30)))
      << "the Cyclone reader never matched our wrench writer";
  // Best effort: keep writing numbered samples until the reader has had enough.
  msg::Wrench w;
  w.frame_id("ft_sensor_link");
  int status = 0;
  pid_t done = 0;
  for (std::uint32_t i = 1; i <= 10000 && done == 0; ++i) {
    w.header().stamp_ns(1000 + i);
    w.header().source("");
    w.force({0.5 * i, -0.25 * i, 9.81});
    w.torque({0.0, 0.0, 0.0});
    w.fault(i % 2 == 0);
    ASSERT_EQ(wrench_writer.write(w), nullptr);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    done = waitpid(pid, &status, WNOHANG);
  }
  if (done == 0) done = waitpid(pid, &status, 0);
  joiner.pid = -1;
  drain.join();
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_THAT(out, HasSubstr("feedback stamp=42 student=student-7 cps=12.5 zone=2 colour=2"));
  // Every wrench line carries the values the writer computed from its stamp.
  int checked = 0;
  std::size_t pos = 0;
  while ((pos = out.find("wrench stamp=", pos)) != std::string::npos) {
    long long stamp = 0;
    unsigned long long seq = 0;
    double fx = 0, fy = 0, fz = 0;
    char frame[64] = {0};
    int fault = -1;
    ASSERT_EQ(std::sscanf(out.c_str() + pos,
                          "wrench stamp=%lld seq=%llu fx=%lg fy=%lg fz=%lg frame=%63s fault=%d",
                          &stamp, &seq, &fx, &fy, &fz, frame, &fault),
              7);
    const long long i = stamp - 1000;
    EXPECT_EQ(fx, 0.5 * static_cast<double>(i));
    EXPECT_EQ(fy, -0.25 * static_cast<double>(i));
    EXPECT_EQ(fz, 9.81);
    EXPECT_STREQ(frame, "ft_sensor_link");
    EXPECT_EQ(fault, i % 2 == 0 ? 1 : 0);
    EXPECT_EQ(seq, static_cast<unsigned long long>(i + 0)) << "header.seq is the writer's count";
    ++checked;
    ++pos;
  }
  EXPECT_GE(checked, 200);
}

}  // namespace
}  // namespace dtr
