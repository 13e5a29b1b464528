// The emulated Net F/T over real sockets on 127.0.0.1: start/stop/count/bias requests,
// record contents and sequences, READCALINFO, and every injected fault as a client sees it.
// Also the dtr-sim-ft executable (ports line, clean exit on SIGTERM).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "dtr/ft_sensor/calibration_client.hpp"
#include "dtr/ft_sensor/rdt_client.hpp"
#include "dtr/sim_ft/sim_ft_server.hpp"

extern char** environ;

namespace dtr::sim_ft {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

SimFtConfig test_config() {
  SimFtConfig c = load_sim_ft_config(std::string(DTR_CONFIG_DIR) + "/sim_ft.yaml");
  c.udp_port = 0;  // any free port: tests run in parallel
  c.tcp_port = 0;
  c.wrench = {1.5, -2.0, 300.0, 0.25, -0.5, 1.0};
  return c;
}

struct Received {
  std::vector<rdt::Record> records;
  std::vector<std::size_t> malformed_lengths;
};

// Collects what arrives for `duration` (or until at least `count` records: a batch may
// bring a few more).
Received collect(ft::RdtClient& c, std::chrono::milliseconds duration, std::size_t count = 0) {
  Received r;
  const auto until = Clock::now() + duration;
  while (Clock::now() < until && (count == 0 || r.records.size() < count)) {
    c.wait_readable(2000000);
    const std::size_t n = c.receive_batch();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& d = c.datagram(i);
      rdt::Record rec[rdt::kMaxRecordsPerDatagram];
      std::size_t k = 0;
      if (!d.truncated && rdt::decode_records(d.data, d.length, 1, rec, k) == rdt::DecodeError::kNone) {
        r.records.push_back(rec[0]);
      } else {
        r.malformed_lengths.push_back(d.length);
      }
    }
  }
  return r;
}

TEST(SimFt, StreamsCountsWithConsecutiveSequencesUntilStopped) {
  SimFtServer sim(test_config());
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  ASSERT_TRUE(c.send(rdt::Command::kStartRealTime, 0));
  const Received r = collect(c, std::chrono::seconds(5), 50);
  ASSERT_GE(r.records.size(), 50u);
  EXPECT_TRUE(r.malformed_lengths.empty());
  const auto want = sim.to_counts({1.5, -2.0, 300.0, 0.25, -0.5, 1.0});
  EXPECT_EQ(want, (std::array<std::int32_t, 6>{1500000, -2000000, 300000000, 250000, -500000, 1000000}));
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    EXPECT_EQ(r.records[i].rdt_sequence, i + 1) << "a new stream starts at 1";
    EXPECT_EQ(r.records[i].status, 0u);
    EXPECT_EQ(r.records[i].counts, want);
    if (i > 0) {
      EXPECT_EQ(r.records[i].ft_sequence, r.records[i - 1].ft_sequence + 1);
    }
  }
  ASSERT_TRUE(c.send(rdt::Command::kStopStreaming, 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  collect(c, std::chrono::milliseconds(10));  // what was in flight
  EXPECT_TRUE(collect(c, std::chrono::milliseconds(50)).records.empty());
  EXPECT_FALSE(sim.stats().streaming);
  EXPECT_EQ(sim.stats().stop_requests, 1u);
}

TEST(SimFt, AFiniteRequestSendsExactlyThatManyRecords) {
  SimFtServer sim(test_config());
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  ASSERT_TRUE(c.send(rdt::Command::kStartRealTime, 25));
  const Received r = collect(c, std::chrono::milliseconds(300));
  EXPECT_EQ(r.records.size(), 25u);
  EXPECT_EQ(r.records.back().rdt_sequence, 25u);
}

TEST(SimFt, FollowsTheWrenchSourceAndTheSoftwareBias) {
  SimFtServer sim(test_config());
  sim.set_wrench_source([](std::int64_t, std::array<double, 6>& w) { w = {0, 0, 10.0, 0, 0, 0}; });
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  c.send(rdt::Command::kStartRealTime, 0);
  Received r = collect(c, std::chrono::seconds(5), 5);
  ASSERT_FALSE(r.records.empty());
  EXPECT_EQ(r.records.back().counts[2], 10000000);
  c.send(rdt::Command::kSetSoftwareBias, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  collect(c, std::chrono::milliseconds(5));
  r = collect(c, std::chrono::seconds(5), 5);
  ASSERT_FALSE(r.records.empty());
  EXPECT_EQ(r.records.back().counts[2], 0) << "the sensor's own tare";
  EXPECT_EQ(sim.stats().bias_requests, 1u);
  sim.set_wrench_source({});
  sim.set_wrench({0, 0, 12.0, 0, 0, 0});
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  collect(c, std::chrono::milliseconds(5));
  r = collect(c, std::chrono::seconds(5), 3);
  EXPECT_EQ(r.records.back().counts[2], 2000000) << "12 N - the 10 N bias";
}

TEST(SimFt, ReadCalInfoOverTcp) {
  SimFtServer sim(test_config());
  const rdt::CalibrationInfo info = ft::read_calibration("127.0.0.1", sim.tcp_port(), 2.0);
  EXPECT_EQ(info.counts_per_force, 1000000u);
  EXPECT_EQ(info.counts_per_torque, 1000000u);
  EXPECT_EQ(info.force_unit, 2);   // N
  EXPECT_EQ(info.torque_unit, 3);  // N-m
  EXPECT_EQ(sim.stats().calinfo_requests, 1u);
}

TEST(SimFt, InjectedFaultsAsTheClientSeesThem) {
  SimFtServer sim(test_config());
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  c.send(rdt::Command::kStartRealTime, 0);
  Received r = collect(c, std::chrono::seconds(5), 5);
  ASSERT_GE(r.records.size(), 5u);
  std::uint32_t last = r.records.back().rdt_sequence;

  sim.drop_records(7);
  r = collect(c, std::chrono::seconds(5), 20);
  std::uint32_t gaps = 0;
  for (const rdt::Record& rec : r.records) {
    gaps += rec.rdt_sequence - last - 1;
    last = rec.rdt_sequence;
  }
  EXPECT_EQ(gaps, 7u) << "dropped records leave an exact sequence gap";

  sim.set_status(0x80000004u);
  r = collect(c, std::chrono::seconds(5), 5);
  EXPECT_EQ(r.records.back().status, 0x80000004u);
  sim.set_status(0);

  sim.set_saturated(2, true);
  r = collect(c, std::chrono::seconds(5), 5);
  EXPECT_EQ(r.records.back().counts[2], 2079000000) << "1.05 x 1980 N";
  sim.set_saturated(2, false);

  sim.send_malformed(4);
  r = collect(c, std::chrono::seconds(5), 10);
  EXPECT_THAT(r.malformed_lengths, ::testing::UnorderedElementsAre(35u, 37u, 0u, 8u));
  EXPECT_EQ(sim.stats().malformed_sent, 4u);
}

TEST(SimFt, RepeatedStartContinuesTheStreamAndOfflineForgetsIt) {
  SimFtServer sim(test_config());
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  c.send(rdt::Command::kStartRealTime, 0);
  Received r = collect(c, std::chrono::seconds(5), 20);
  ASSERT_GE(r.records.size(), 20u);
  c.send(rdt::Command::kStartRealTime, 0);
  r = collect(c, std::chrono::seconds(5), 5);
  EXPECT_GT(r.records.front().rdt_sequence, 20u) << "same client, running stream: continues";
  EXPECT_EQ(sim.stats().streams, 1u);

  sim.set_offline(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  collect(c, std::chrono::milliseconds(10));
  c.send(rdt::Command::kStartRealTime, 0);  // nobody answers while it is off
  EXPECT_TRUE(collect(c, std::chrono::milliseconds(60)).records.empty());
  EXPECT_THROW(ft::read_calibration("127.0.0.1", sim.tcp_port(), 0.5), std::runtime_error);
  sim.set_offline(false);
  EXPECT_TRUE(collect(c, std::chrono::milliseconds(30)).records.empty())
      << "back on, it waits for a start request";
  c.send(rdt::Command::kStartRealTime, 0);
  r = collect(c, std::chrono::seconds(5), 3);
  ASSERT_FALSE(r.records.empty());
  EXPECT_EQ(r.records.front().rdt_sequence, 1u) << "a new stream";
  EXPECT_EQ(sim.stats().streams, 2u);
}

TEST(SimFt, BadRequestsAreIgnoredAndCounted) {
  SimFtServer sim(test_config());
  ft::RdtClient c("127.0.0.1", sim.udp_port());
  const int fd = c.fd();
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::send(fd, junk, sizeof junk, 0), 5);
  const std::uint8_t wrong_header[8] = {0x43, 0x21, 0, 2, 0, 0, 0, 0};
  ASSERT_EQ(::send(fd, wrong_header, sizeof wrong_header, 0), 8);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sim.stats().bad_requests, 2u);
  EXPECT_FALSE(sim.stats().streaming);
}

TEST(SimFtExecutable, PrintsItsPortsStreamsAndStopsCleanly) {
  const std::string bin = std::string(DTR_BIN_DIR) + "/dtr-sim-ft";
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const char* argv[] = {bin.c_str(), "--udp-port", "0", "--tcp-port", "0", "--rate", "500",
                        "--log-level", "warn", nullptr};
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, bin.c_str(), &fa, nullptr, const_cast<char**>(argv), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  FILE* f = fdopen(out[0], "r");
  char line[256] = "";
  ASSERT_NE(fgets(line, sizeof line, f), nullptr);
  unsigned udp = 0, tcp = 0;
  double rate = 0;
  ASSERT_EQ(std::sscanf(line, "dtr-sim-ft: RDT on udp://127.0.0.1:%u, READCALINFO on tcp://127.0.0.1:%u, %lf Hz",
                        &udp, &tcp, &rate),
            3)
      << line;
  EXPECT_EQ(rate, 500.0);
  {
    ft::RdtClient c("127.0.0.1", static_cast<std::uint16_t>(udp));
    c.send(rdt::Command::kStartRealTime, 0);
    EXPECT_GE(collect(c, std::chrono::seconds(5), 10).records.size(), 10u);
    EXPECT_EQ(ft::read_calibration("127.0.0.1", static_cast<std::uint16_t>(tcp), 2.0).counts_per_force,
              1000000u);
  }
  ASSERT_GT(pid, 0);
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  fclose(f);
}

}  // namespace
}  // namespace dtr::sim_ft
