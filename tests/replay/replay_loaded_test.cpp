// A live lesson recorded while the machine is loaded replays exactly. The test starts a CPU
// hog on each of two cores itself (busy child processes, killed after), runs a short
// simulated lesson (dtr-launch lesson: every component a process on loopback, recorded by
// dtr-record) and replays the recording through the admittance and coach cores: identical,
// whatever reached the live controller late or never (dtr/admittance/inputs and
// dtr/coach/inputs record what each core used).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "tool_test_support.hpp"

namespace dtr::testing {
namespace {

// Busy children, one per core; killed (SIGKILL) and reaped by the destructor.
class CpuHogs {
 public:
  explicit CpuHogs(int n) {
    for (int i = 0; i < n; ++i) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        volatile unsigned long x = 0;
        for (;;) x = x + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~CpuHogs() {
    for (const pid_t p : pids_) ::kill(p, SIGKILL);
    for (const pid_t p : pids_) {
      int st = 0;
      ::waitpid(p, &st, 0);
    }
  }
  std::size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

TEST(ReplayLive, ALessonRecordedOnALoadedMachineReplaysExactly) {
  for (const char* exe : {"dtr-launch", "dtr-sim", "dtr-ft-sensor", "dtr-joint-servo", "dtr-leg-tracker",
                          "dtr-admittance", "dtr-coach", "dtr-record", "dtr-replay"}) {
    if (!file_exists(bin(exe))) GTEST_SKIP() << exe << " is not built in this tree";
  }
  const std::string dir = temp_dir("loaded");
  const std::string run_dir = dir + "/run";
  const int domain = test_domain(17);
  // DTR_TEST_PORT_OFFSET: the emulated devices' ports (a shared machine).
  const char* po = std::getenv("DTR_TEST_PORT_OFFSET");
  const int offset = po ? std::atoi(po) : 600 + static_cast<int>(::getpid() % 300);
  std::string out, err;
  {
    CpuHogs hogs(2);
    ASSERT_EQ(hogs.size(), 2u);
    // The lesson's own exit status is not the point (on a loaded machine a stop may cost a
    // figure); its recording is.
    run({bin("dtr-launch"), "lesson", "--figures", "2", "--out", run_dir, "--students-dir", dir + "/students",
         "--domain", std::to_string(domain), "--port-offset", std::to_string(offset), "--no-report", "--timeout",
         "80"},
        dir, 100, &out, &err);
  }
  const std::string file = run_dir + "/lesson.mcap";
  ASSERT_TRUE(file_exists(file)) << out << err;

  // What the live controller used: how old its joint states were (the load shows here).
  mcap::McapReader r;
  r.open(file);
  msg::AdmittanceStepInputs in;
  std::uint64_t steps = 0, coach_inputs = 0;
  std::int64_t max_age = 0;
  r.read([&](const mcap::MessageView& m) {
    if (m.channel->topic == "dtr/coach/inputs") ++coach_inputs;
    if (m.channel->topic != "dtr/admittance/inputs") return true;
    EXPECT_TRUE(tools::deserialize_payload(m.data, m.size, in));
    ++steps;
    if (in.joints().present()) max_age = std::max(max_age, in.header().stamp_ns() - in.joints().stamp_ns());
    return true;
  });
  std::printf("recorded: %llu controller steps, %llu coach inputs; the oldest joint state a step used: %.1f ms\n",
              static_cast<unsigned long long>(steps), static_cast<unsigned long long>(coach_inputs),
              static_cast<double>(max_age) * 1e-6);
  EXPECT_GT(steps, 5000u) << out << err;
  EXPECT_GT(coach_inputs, 100u);

  ASSERT_EQ(run({bin("dtr-replay"), file, "--regression"}, dir, 120, &out, &err), 0) << out << err;
  std::printf("%s%s", out.c_str(), err.c_str());
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/joints/command"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/coach/gains"), std::string::npos) << out;
  std::string cmd = "rm -rf '" + dir + "'";
  if (!HasFailure()) {
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
}

}  // namespace
}  // namespace dtr::testing
