// The emulated UST-10LX (components/sim_lrf): ray-cast geometry, noise, mixed pixels, error
// codes; its SCIP 2.0 server answering a raw TCP client byte for byte; the Waltz gait used by
// the benchmark.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "dtr/scip/encoding.hpp"
#include "dtr/scip/info_codec.hpp"
#include "dtr/sim_lrf/scan_synthesizer.hpp"
#include "dtr/sim_lrf/sim_lrf.hpp"
#include "dtr/sim_lrf/waltz_gait.hpp"

namespace dtr::sim_lrf {
namespace {

constexpr double kPi = 3.14159265358979323846;

NoiseModel none() {
  NoiseModel n;
  n.range_sigma = 0.0;
  n.mixed_pixel_probability = 0.0;
  return n;
}

LegPair one_leg(Eigen::Vector2d at) {
  LegPair l;
  l.left = at;
  l.right_present = false;
  l.radius = 0.05;
  return l;
}

TEST(ScanSynthesizer, RangesAreTheDistanceToTheNearestSurface) {
  SensorModel m;
  ScanSynthesizer s(m, none(), 1);
  std::vector<std::uint32_t> mm(1081);
  std::vector<signed char> hits(1081);
  Scene scene;
  scene.walls.push_back({Eigen::Vector2d(3.0, -5.0), Eigen::Vector2d(3.0, 5.0)});
  s.synthesize({0, 0, 0}, scene, one_leg({1.0, 0.0}), mm.data(), hits.data());
  EXPECT_EQ(mm[540], 950u);  // front step: the leg's near side
  EXPECT_EQ(hits[540], kHitLeftLeg);
  // 45 deg to the left (step 720): the wall at x = 3 -> 3 / cos 45.
  EXPECT_EQ(mm[720], static_cast<std::uint32_t>(std::lround(3.0 / std::cos(kPi / 4) * 1000)));
  EXPECT_EQ(hits[720], kHitWall);
  // Behind (step 0 = -135 deg): nothing within DMAX -> the "no object" error code.
  EXPECT_EQ(mm[0], kNoObjectCode);
  EXPECT_EQ(hits[0], kHitNothing);
  // An object nearer than DMIN -> an error code below DMIN.
  s.synthesize({0, 0, 0}, {}, one_leg({0.06, 0.0}), mm.data());
  EXPECT_EQ(mm[540], kTooNearCode);
}

TEST(ScanSynthesizer, ASensorInsideACircleDoesNotSeeIt) {
  SensorModel m;
  ScanSynthesizer s(m, none(), 1);
  std::vector<std::uint32_t> mm(1081);
  Scene body;
  body.circles.push_back({Eigen::Vector2d(0, 0), 0.30});  // the robot's base
  LegPair nobody = one_leg({1, 0});
  nobody.left_present = false;
  s.synthesize({0.24, 0.17, 0.35}, body, nobody, mm.data());  // mounted inside the base outline
  for (auto v : mm) EXPECT_EQ(v, kNoObjectCode);
  // Outside, facing it: the base subtends +-asin(0.30 / 0.40) = +-48.6 deg, about 390 steps.
  // (Facing away, yaw 0, it would be in the 90 deg blind sector behind the sensor but for
  // 2 x 3.6 deg at the edges of the field of view: ~30 steps.)
  s.synthesize({0.40, 0.0, kPi}, body, nobody, mm.data());
  int body_hits = 0;
  for (auto v : mm) body_hits += v != kNoObjectCode;
  EXPECT_GT(body_hits, 100);
}

TEST(ScanSynthesizer, NoiseHasTheConfiguredSpread) {
  SensorModel m;
  NoiseModel n = none();
  n.range_sigma = 0.01;
  ScanSynthesizer s(m, n, 5);
  std::vector<std::uint32_t> mm(1081);
  Scene wall;
  wall.walls.push_back({Eigen::Vector2d(1.0, -5.0), Eigen::Vector2d(1.0, 5.0)});
  LegPair nobody = one_leg({0, 0});
  nobody.left_present = false;
  double sum = 0, sq = 0;
  int k = 0;
  for (int i = 0; i < 200; ++i) {
    s.synthesize({0, 0, 0}, wall, nobody, mm.data());
    const double e = mm[540] * 1e-3 - 1.0;
    sum += e;
    sq += e * e;
    ++k;
  }
  EXPECT_NEAR(sum / k, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(sq / k), 0.01, 0.002);
}

TEST(ScanSynthesizer, MixedPixelsAppearBetweenALegAndTheWallBehind) {
  SensorModel m;
  Scene wall;
  wall.walls.push_back({Eigen::Vector2d(2.0, -5.0), Eigen::Vector2d(2.0, 5.0)});
  const auto phantoms = [&](double p) {
    NoiseModel n = none();
    n.mixed_pixel_probability = p;
    ScanSynthesizer s(m, n, 9);
    std::vector<std::uint32_t> mm(1081);
    std::vector<signed char> hits(1081);
    int count = 0;
    for (int i = 0; i < 20; ++i) {
      s.synthesize({0, 0, 0}, wall, one_leg({0.6, 0.0}), mm.data(), hits.data());
      for (std::size_t j = 500; j < 580; ++j) {
        const double r = mm[j] * 1e-3;
        if (hits[j] == kHitNothing && r > 0.56 && r < 1.99) ++count;
      }
    }
    return count;
  };
  EXPECT_EQ(phantoms(0.0), 0);
  EXPECT_GT(phantoms(1.0), 20);
}

TEST(ScanSynthesizer, TimedStepsSeeAMovingLegWhereItIsWhenMeasured) {
  SensorModel m;
  ScanSynthesizer s(m, none(), 1);
  std::vector<std::uint32_t> a(1081), b(1081);
  s.synthesize_timed({}, [](int, Pose2D& p, LegPair& l) {
    p = {0, 0, 0};
    l = one_leg({1.0, 0.0});
  }, a.data());
  s.synthesize({0, 0, 0}, {}, one_leg({1.0, 0.0}), b.data());
  EXPECT_EQ(a, b);
}

// A raw SCIP client for the server tests.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send(const std::string& s) { ASSERT_EQ(::send(fd_, s.data(), s.size(), MSG_NOSIGNAL), static_cast<ssize_t>(s.size())); }
  // The next complete reply (through its empty line), or "" after the timeout.
  std::string reply(double timeout_s = 2.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const auto end = buf_.find("\n\n");
      if (end != std::string::npos) {
        std::string r = buf_.substr(0, end + 2);
        buf_.erase(0, end + 2);
        return r;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
      if (left <= 0) return "";
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) return "";
      char b[8192];
      const ssize_t n = ::recv(fd_, b, sizeof b, 0);
      if (n <= 0) return "";
      buf_.append(b, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buf_;
};

std::string status_reply(const std::string& echo, const std::string& st) {
  return echo + "\n" + st + scip::checksum(st) + "\n\n";
}

class ScipServerTest : public ::testing::Test {
 protected:
  ScipServerTest() : sim_(config()) { sim_.start(); }
  static SimLrfConfig config() {
    SimLrfConfig c;
    c.port = 0;
    c.noise = none();
    return c;
  }
  SimLrf sim_;
};

TEST_F(ScipServerTest, AnswersPpVvIiLikeAUst10lx) {
  RawClient c(sim_.port());
  ASSERT_TRUE(c.connected());
  c.send("PP\n");
  const std::string pp = c.reply();
  EXPECT_EQ(pp, "PP\n00P\nMODL:UST-10LX;D\nDMIN:20;4\nDMAX:30000;G\nARES:1440;^\nAMIN:0;?\n"
                "AMAX:1080;Z\nAFRT:540;0\nSCAN:2400;U\n\n");
  c.send("VV\n");
  const std::string vv = c.reply();
  EXPECT_EQ(vv.rfind("VV\n00P\nVEND:Hokuyo Automatic Co., Ltd.;", 0), 0u) << vv;
  EXPECT_NE(vv.find("PROT:SCIP 2.0;"), std::string::npos);
  c.send("II\n");
  EXPECT_NE(c.reply().find("LASR:OFF;"), std::string::npos);
}

TEST_F(ScipServerTest, GivesTheSpecificationsErrorStatuses) {
  RawClient c(sim_.port());
  c.send("XY\n");
  EXPECT_EQ(c.reply(), status_reply("XY", "0E"));
  c.send("MD0000200000000\n");  // end beyond AMAX
  EXPECT_EQ(c.reply(), status_reply("MD0000200000000", "04"));
  c.send("MD00001080000\n");  // too short
  EXPECT_EQ(c.reply(), status_reply("MD00001080000", "0C"));
  c.send("GD0000108001\n");  // laser off
  EXPECT_EQ(c.reply(), status_reply("GD0000108001", "10"));
  c.send("BM\n");
  EXPECT_EQ(c.reply(), status_reply("BM", "00"));
  c.send("BM\n");
  EXPECT_EQ(c.reply(), status_reply("BM", "02"));  // already on
  c.send("GD0000108001\n");
  const std::string gd = c.reply();
  EXPECT_EQ(gd.rfind("GD0000108001\n00P\n", 0), 0u);
  EXPECT_EQ(std::count(gd.begin(), gd.end(), '\n'), 3 + 51 + 1);
  c.send("QT\n");
  EXPECT_EQ(c.reply(), status_reply("QT", "00"));
}

TEST_F(ScipServerTest, StreamsTheRequestedNumberOfScansCountingDown) {
  RawClient c(sim_.port());
  c.send("MD0000108000003\n");
  EXPECT_EQ(c.reply(), status_reply("MD0000108000003", "00"));
  std::uint32_t last_stamp = 0;
  for (const char* remaining : {"02", "01", "00"}) {
    const std::string r = c.reply();
    ASSERT_EQ(r.rfind(std::string("MD00001080000") + remaining + "\n99b\n", 0), 0u) << r.substr(0, 30);
    const std::uint32_t stamp = static_cast<std::uint32_t>(scip::decode(r.data() + 20, 4));
    if (last_stamp) {
      EXPECT_NEAR(static_cast<double>(stamp - last_stamp), 25.0, 1.0);
    }
    last_stamp = stamp;
  }
  EXPECT_EQ(c.reply(0.2), "");  // no fourth scan
  EXPECT_FALSE(sim_.server().stats().streaming);
}

TEST_F(ScipServerTest, ClusterAndIntervalAreHonoured) {
  RawClient c(sim_.port());
  c.send("MD0000108003102\n");  // clusters of 3, every other scan, 2 scans
  EXPECT_EQ(c.reply(), status_reply("MD0000108003102", "00"));
  const auto t0 = std::chrono::steady_clock::now();
  const std::string a = c.reply();
  const std::string b = c.reply();
  const double gap = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(b.empty());
  // 361 points x 3 characters = 1083 = 16 lines of 64 + 59.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 3 + 17 + 1);
  EXPECT_GT(gap, 0.035);  // the skipped scan in between
}

TEST_F(ScipServerTest, ServesOneClientAtATimeAndResetsForTheNext) {
  {
    RawClient c(sim_.port());
    c.send("BM\n");
    EXPECT_EQ(c.reply(), status_reply("BM", "00"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  RawClient d(sim_.port());
  d.send("BM\n");
  EXPECT_EQ(d.reply(), status_reply("BM", "00"));  // laser was switched off when the first left
  EXPECT_EQ(sim_.server().stats().clients_accepted, 2u);
}

TEST(WaltzGait, FeetNeverOverlapAndVelocitiesMatchPositions) {
  WaltzGaitParams p;
  const WaltzGait g(p, WaltzGait::six_figure_lesson(2));
  EXPECT_NEAR(g.duration_s(), 12 * 3 * p.beat_s, 1e-9);
  double min_gap = 1e9, max_speed = 0.0, worst = 0.0;
  const double h = 1e-4;
  for (double t = 0.0; t < g.duration_s() - h; t += 0.003) {
    const GaitSample a = g.at(t), b = g.at(t + h);
    min_gap = std::min(min_gap, (a.left - a.right).norm());
    max_speed = std::max(max_speed, a.left_vel.norm());
    worst = std::max(worst, ((b.left - a.left) / h - 0.5 * (a.left_vel + b.left_vel)).norm());
    worst = std::max(worst, ((b.right - a.right) / h - 0.5 * (a.right_vel + b.right_vel)).norm());
  }
  EXPECT_GE(min_gap, 2 * p.leg_radius);
  EXPECT_LT(max_speed, 2.5);
  EXPECT_LT(worst, 0.02);
  // Every round of the six figures comes back to where it started.
  const GaitSample s = g.at(0.0), e = g.at(g.duration_s());
  EXPECT_LT((0.5 * (s.left + s.right) - 0.5 * (e.left + e.right)).norm(), 1e-9);
}

}  // namespace
}  // namespace dtr::sim_lrf
