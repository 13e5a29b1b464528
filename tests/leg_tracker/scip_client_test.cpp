// The LRF driver against the emulated UST-10LX (in-process, loopback): handshake, decoded
// scans and time stamps, QT on shutdown, and every failure counted and survived: bad
// checksums, corrupt lines, error statuses, a dropped connection, a stalled stream, a
// refused connection, the wrong sensor.
#include "dtr/leg_tracker/scip_client.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <poll.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "dtr/sim_lrf/sim_lrf.hpp"

namespace dtr::leg_tracker {
namespace {

using ::testing::HasSubstr;

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

sim_lrf::SimLrfConfig quiet_sensor() {
  sim_lrf::SimLrfConfig c;
  c.port = 0;  // any free port
  c.noise.range_sigma = 0.0;
  c.noise.mixed_pixel_probability = 0.0;
  c.mount = {0.24, 0.17, 0.349};
  c.room.walls.push_back({Eigen::Vector2d(2.0, -2.0), Eigen::Vector2d(2.0, 2.0)});
  return c;
}

DriverConfig fast_timing() {
  DriverConfig d;
  d.connect_timeout_s = 0.5;
  d.reply_timeout_s = 0.5;
  d.stream_timeout_s = 0.3;
  d.reconnect_min_s = 0.05;
  d.reconnect_max_s = 0.4;
  return d;
}

// Runs the client's poll loop until `done` or the timeout; calls on_scan for each scan.
bool run(ScipClient& c, double timeout_s, const std::function<bool()>& done,
         const std::function<void(const DecodedScan&)>& on_scan = {}) {
  const std::int64_t until = clock_ns(CLOCK_MONOTONIC) + static_cast<std::int64_t>(timeout_s * 1e9);
  while (clock_ns(CLOCK_MONOTONIC) < until) {
    pollfd p{c.fd(), c.events(), 0};
    const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
    const int wait = static_cast<int>(std::clamp<std::int64_t>((c.next_deadline_ns() - now) / 1000000 + 1, 0, 5));
    if (p.fd >= 0 && p.events != 0) {
      ::poll(&p, 1, wait);
    } else {
      ::poll(nullptr, 0, wait);
      p.revents = 0;
    }
    c.service(p.revents, clock_ns(CLOCK_MONOTONIC), clock_ns(CLOCK_REALTIME));
    if (const DecodedScan* s = c.take_scan()) {
      if (on_scan) on_scan(*s);
    }
    if (done()) return true;
  }
  return false;
}

LrfEndpoint at(std::uint16_t port) { return {"lrf_left_link", "127.0.0.1", port}; }

TEST(ScipClient, StreamsDecodedScansAndStopsWithQt) {
  sim_lrf::SimLrf sim(quiet_sensor());
  sim.set_legs({0.6, -0.08}, {0.6, 0.08}, sim_lrf::Frame::kWorld);
  sim.start();
  ScipClient client(at(sim.port()), fast_timing());
  std::vector<DecodedScan> scans;
  ASSERT_TRUE(run(client, 3.0, [&] { return scans.size() >= 8; },
                  [&](const DecodedScan& s) { scans.push_back(s); }));
  EXPECT_EQ(client.state(), ClientState::kStreaming);
  EXPECT_EQ(client.parameters().steps(), 1081);
  EXPECT_EQ(client.parameters().ares, 1440);
  EXPECT_EQ(client.version().protocol.view(), "SCIP 2.0");
  EXPECT_EQ(client.parameters().model.view(), "UST-10LX");
  std::vector<std::uint32_t> expected(1081);
  sim.synthesize(0.0, expected.data());  // static, noiseless: every scan is the same
  const DecodedScan& s = scans.back();
  ASSERT_EQ(s.count, 1081u);
  int valid = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    if (expected[i] < 20) {
      EXPECT_TRUE(std::isnan(s.ranges[i])) << i;
    } else {
      ASSERT_NEAR(s.ranges[i], expected[i] * 1e-3, 1e-6) << i;
      ++valid;
    }
  }
  EXPECT_GT(valid, 100);
  EXPECT_NEAR(s.angle_min, -135.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_NEAR(s.angle_increment, 0.25 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_NEAR(s.range_min, 0.02, 1e-12);
  // Step 0 was measured about a sweep (18.75 ms) before the reply was complete.
  const double lead_ms = (s.received_ns - s.stamp_ns) * 1e-6;
  EXPECT_GT(lead_ms, 15.0);
  EXPECT_LT(lead_ms, 30.0);
  EXPECT_GT(scans.back().stamp_ns - scans.front().stamp_ns, 6 * 24000000LL);
  EXPECT_EQ(client.counters().checksum_errors + client.counters().corrupt_lines, 0u);
  client.shutdown(0.5);
  EXPECT_EQ(client.state(), ClientState::kStopped);
  const auto cmds = sim.server().commands();
  ASSERT_GE(cmds.size(), 6u);
  EXPECT_EQ(cmds[0], "QT");
  EXPECT_EQ(cmds[1], "PP");
  EXPECT_EQ(cmds[2], "VV");
  EXPECT_EQ(cmds[3], "II");
  EXPECT_EQ(cmds[4], "MD0000108000000");
  EXPECT_EQ(cmds.back(), "QT");
}

TEST(ScipClient, CountsDamagedRepliesAndNeverDecodesThem) {
  sim_lrf::SimLrf sim(quiet_sensor());
  sim.start();
  ScipClient client(at(sim.port()), fast_timing());
  std::size_t scans = 0;
  ASSERT_TRUE(run(client, 3.0, [&] { return scans >= 3; }, [&](const DecodedScan&) { ++scans; }));
  sim.server().inject(sim_lrf::Fault::kBadChecksum, 3);
  sim.server().inject(sim_lrf::Fault::kCorruptLine, 2);
  sim.server().inject(sim_lrf::Fault::kStatusError, 1);
  sim.server().inject(sim_lrf::Fault::kTruncated, 1);
  const std::uint64_t sent_before = sim.server().stats().scans_sent;
  ASSERT_TRUE(run(client, 3.0, [&] { return sim.server().stats().scans_sent >= sent_before + 12; },
                  [&](const DecodedScan&) { ++scans; }));
  run(client, 0.1, [] { return false; }, [&](const DecodedScan&) { ++scans; });
  const ClientCounters& c = client.counters();
  EXPECT_EQ(c.checksum_errors, 3u);
  EXPECT_EQ(c.corrupt_lines, 3u);  // two lines run together, one reply cut short
  EXPECT_EQ(c.status_errors, 1u);
  EXPECT_EQ(client.state(), ClientState::kStreaming);
  EXPECT_EQ(c.reconnects, 0u);
  EXPECT_THAT(client.last_error(), HasSubstr("lrf_left_link"));
  // Damaged replies were not delivered: scans decoded = sent - damaged (the last few may be in flight).
  EXPECT_LE(c.scans + 7, sim.server().stats().scans_sent + 1);
}

TEST(ScipClient, ReconnectsAfterTheSensorDropsTheConnection) {
  sim_lrf::SimLrf sim(quiet_sensor());
  sim.start();
  ScipClient client(at(sim.port()), fast_timing());
  std::size_t scans = 0;
  ASSERT_TRUE(run(client, 3.0, [&] { return scans >= 2; }, [&](const DecodedScan&) { ++scans; }));
  sim.server().drop_client();
  ASSERT_TRUE(run(client, 3.0, [&] { return client.counters().reconnects >= 1 && scans >= 6; },
                  [&](const DecodedScan&) { ++scans; }));
  EXPECT_EQ(client.counters().disconnects, 1u);
  EXPECT_EQ(client.counters().connects, 2u);
  EXPECT_THAT(client.last_error(), HasSubstr("connection closed by the sensor"));
  EXPECT_EQ(sim.server().stats().clients_accepted, 2u);
}

TEST(ScipClient, AStalledStreamTimesOutAndReconnects) {
  sim_lrf::SimLrf sim(quiet_sensor());
  sim.start();
  ScipClient client(at(sim.port()), fast_timing());
  std::size_t scans = 0;
  ASSERT_TRUE(run(client, 3.0, [&] { return scans >= 2; }, [&](const DecodedScan&) { ++scans; }));
  sim.server().stall(0.6);
  ASSERT_TRUE(run(client, 4.0, [&] { return client.counters().reconnects >= 1 && client.state() == ClientState::kStreaming; },
                  [&](const DecodedScan&) { ++scans; }));
  EXPECT_GE(client.counters().timeouts, 1u);
  EXPECT_THAT(client.last_error(), HasSubstr("no valid scan for 0.30 s"));
}

TEST(ScipClient, RetriesARefusedConnectionWithBackoff) {
  sim_lrf::SimLrfConfig cfg = quiet_sensor();
  std::uint16_t port = 0;
  {
    sim_lrf::SimLrf probe(cfg);
    probe.start();
    port = probe.port();
  }  // closed: nothing listens there now
  ScipClient client(at(port), fast_timing());
  std::uint64_t errors = 0;
  run(client, 1.0, [&] {
    errors = client.error_count();
    return false;
  });
  EXPECT_GE(errors, 2u);
  EXPECT_LE(errors, 8u);  // back-off 0.05, 0.1, 0.2, 0.4, 0.4 s
  EXPECT_NE(client.state(), ClientState::kStreaming);
  EXPECT_THAT(client.last_error(), HasSubstr("Connection refused"));
  EXPECT_THAT(client.last_error(), HasSubstr("reconnecting in"));
  // The sensor comes up on that port: the client finds it.
  cfg.port = port;
  sim_lrf::SimLrf sim(cfg);
  sim.start();
  std::size_t scans = 0;
  EXPECT_TRUE(run(client, 3.0, [&] { return scans >= 1; }, [&](const DecodedScan&) { ++scans; }));
}

TEST(ScipClient, RefusesASensorWithTheWrongGeometry) {
  sim_lrf::SimLrf sim(quiet_sensor());
  sim.start();
  DriverConfig d = fast_timing();
  d.expected_steps = 769;
  ScipClient client(at(sim.port()), d);
  run(client, 0.5, [&] { return client.error_count() > 0; });
  EXPECT_NE(client.state(), ClientState::kStreaming);
  EXPECT_THAT(client.last_error(), HasSubstr("has 1081 steps"));
}

TEST(ScipClient, AnUnresolvableHostIsASetUpError) {
  EXPECT_THROW(ScipClient({"lrf_left_link", "no-such-host.invalid", 10940}, fast_timing()), ConfigError);
}

}  // namespace
}  // namespace dtr::leg_tracker
