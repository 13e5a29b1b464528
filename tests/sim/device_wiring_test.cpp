// The emulated devices as dtr-sim wires them to the world, checked against the protocol
// facts of SYSTEM.md section 5 with hand-built requests and hand-decoded replies (the device
// libraries' own tests belong to their authors; this tests the wiring):
// - Net F/T: RDT start request, 36-byte big-endian records carrying the world's sensor wrench
//   in counts, READCALINFO on TCP, the scenario's status fault and dropout;
// - CiA 402 drives on the virtual CAN bus: boot-up, SDO, the power state machine, the CSV
//   target reaching the physics, the world's feedback in the TPDO objects, a drive fault
//   with its EMCY;
// - UST-10LX: SCIP 2.0 over TCP, line checksums, 3-character decoding, the student's legs
//   where the world puts them, a laser disconnect.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "dtr/canopen/can_frame.hpp"
#include "dtr/canopen/udp_multicast_transport.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/sim/emulated_device.hpp"

namespace dtr::sim {
namespace {

using namespace std::chrono_literals;

SimNodeConfig config() {
  SimNodeConfig c = SimNodeConfig::load_file(std::string(DTR_CONFIG_DIR) + "/sim.yaml");
  c.ft_udp_port = 0;
  c.ft_tcp_port = 0;
  for (auto& l : c.lrfs) l.port = 0;
  c.drives_bus = "udp://239.74.163.2:" + std::to_string(44000 + ::getpid() % 1000);
  return c;
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

// ---------------------------------------------------------------- Net F/T

struct RdtRecord {
  std::uint32_t rdt_seq, ft_seq, status;
  std::int32_t counts[6];
};

bool receive_record(int fd, RdtRecord& r, int timeout_ms = 500) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  std::uint8_t b[64];
  const ssize_t n = ::recv(fd, b, sizeof b, 0);
  if (n != 36) return false;  // SYSTEM.md: a record is 36 bytes
  r.rdt_seq = be32(b);
  r.ft_seq = be32(b + 4);
  r.status = be32(b + 8);
  for (int i = 0; i < 6; ++i) r.counts[i] = static_cast<std::int32_t>(be32(b + 12 + 4 * i));
  return true;
}

TEST(SimWiring, NetFtStreamsTheWorldsSensorWrenchOverRdt) {
  if (!have_ft_device()) GTEST_SKIP() << "components/sim_ft is not in this build";
  const SimNodeConfig c = config();
  auto ft = make_ft_device(c);
  const FtEndpoints ep = ft_endpoints(*ft);
  ASSERT_NE(ep.udp_port, 0);

  WorldOutput out;
  out.sensor.force = {1.5, -2.25, -395.0};
  out.sensor.torque = {0.125, -4.5, 0.75};
  ft->after_step(0, out);

  Fd udp(::socket(AF_INET, SOCK_DGRAM, 0));
  sockaddr_in local = loopback(0);
  ASSERT_EQ(::bind(udp.fd, reinterpret_cast<sockaddr*>(&local), sizeof local), 0);
  const sockaddr_in sensor = loopback(ep.udp_port);
  // Start request: u16 0x1234, u16 0x0002, u32 0 (infinite), big-endian.
  const std::uint8_t start[8] = {0x12, 0x34, 0x00, 0x02, 0, 0, 0, 0};
  ASSERT_EQ(::sendto(udp.fd, start, 8, 0, reinterpret_cast<const sockaddr*>(&sensor), sizeof sensor), 8);

  RdtRecord r{};
  ASSERT_TRUE(receive_record(udp.fd, r));
  const std::uint32_t first = r.rdt_seq;
  EXPECT_EQ(r.status, 0u);
  // config/sim_ft.yaml: 1e6 counts per N and per N m.
  const double expected[6] = {1.5, -2.25, -395.0, 0.125, -4.5, 0.75};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.counts[i], std::lround(expected[i] * 1e6)) << "axis " << i;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(receive_record(udp.fd, r));
    EXPECT_EQ(r.rdt_seq, first + 1 + i) << "no gap without a fault";
  }

  // A status fault from the scenario shows in the status word.
  ActiveFaults f;
  f.ft_status = true;
  f.ft_status_word = 0x80000000u;
  ft->apply_faults(0, f);
  bool saw_status = false;
  for (int i = 0; i < 50 && !saw_status; ++i) {
    ASSERT_TRUE(receive_record(udp.fd, r));
    saw_status = r.status == 0x80000000u;
  }
  EXPECT_TRUE(saw_status);
  ft->apply_faults(0, ActiveFaults{});
  bool healthy = false;
  for (int i = 0; i < 50 && !healthy; ++i) {
    ASSERT_TRUE(receive_record(udp.fd, r));
    healthy = r.status == 0;
  }
  EXPECT_TRUE(healthy);

  // A dropout: records are not sent, the sequence shows the gap.
  ActiveFaults drop;
  drop.ft_dropout = true;
  std::uint32_t last = r.rdt_seq;
  std::uint32_t gap = 0;
  for (int i = 0; i < 30; ++i) {
    ft->apply_faults(0, drop);
    ASSERT_TRUE(receive_record(udp.fd, r, 1000));
    gap = std::max(gap, r.rdt_seq - last - 1);
    last = r.rdt_seq;
  }
  EXPECT_GE(gap, 1u) << "dropped records show as a sequence gap";

  // READCALINFO: 20-byte request (byte 0 = 1), 24-byte reply.
  Fd tcp(::socket(AF_INET, SOCK_STREAM, 0));
  const sockaddr_in cal = loopback(ep.tcp_port);
  ASSERT_EQ(::connect(tcp.fd, reinterpret_cast<const sockaddr*>(&cal), sizeof cal), 0);
  std::uint8_t req[20] = {1};
  ASSERT_EQ(::send(tcp.fd, req, 20, 0), 20);
  std::uint8_t reply[24];
  std::size_t got = 0;
  while (got < 24) {
    const ssize_t n = ::recv(tcp.fd, reply + got, 24 - got, 0);
    ASSERT_GT(n, 0);
    got += static_cast<std::size_t>(n);
  }
  EXPECT_EQ(reply[0], 0x12);
  EXPECT_EQ(reply[1], 0x34);
  EXPECT_EQ(be32(reply + 4), 1000000u);  // counts per force
  EXPECT_EQ(be32(reply + 8), 1000000u);  // counts per torque

  // A NaN wrench from the scenario: the sensor's NaN becomes the integer indefinite
  // (0x80000000) on every axis; gone with the fault.
  ActiveFaults nan;
  nan.ft_nan = true;
  ft->apply_faults(0, nan);
  bool saw_nan = false;
  for (int i = 0; i < 50 && !saw_nan; ++i) {
    ASSERT_TRUE(receive_record(udp.fd, r));
    saw_nan = true;
    for (int a = 0; a < 6; ++a) saw_nan = saw_nan && r.counts[a] == std::numeric_limits<std::int32_t>::min();
  }
  EXPECT_TRUE(saw_nan) << "no record with 0x80000000 counts";
  ft->apply_faults(0, ActiveFaults{});
  bool finite_again = false;
  for (int i = 0; i < 50 && !finite_again; ++i) {
    ASSERT_TRUE(receive_record(udp.fd, r));
    finite_again = r.counts[2] == std::lround(-395.0 * 1e6);
  }
  EXPECT_TRUE(finite_again);

  const std::uint8_t stop[8] = {0x12, 0x34, 0x00, 0x00, 0, 0, 0, 0};
  ::sendto(udp.fd, stop, 8, 0, reinterpret_cast<const sockaddr*>(&sensor), sizeof sensor);
}

// ---------------------------------------------------------------- CiA 402 drives

class DriveBench {
 public:
  explicit DriveBench(const SimNodeConfig& c)
      : device_(make_drive_devices(c, 1)),
        master_(canopen::UdpMulticastTransport::kDefaultGroup,
                static_cast<std::uint16_t>(std::stoi(c.drives_bus.substr(c.drives_bus.rfind(':') + 1)))),
        t0_(monotonic_ns()) {}

  // Runs the simulator's side for `ms` milliseconds, collecting the frames it sends.
  void pump(int ms) {
    const std::int64_t end = monotonic_ns() + ms * 1000000LL;
    while (monotonic_ns() < end) {
      device_->before_step(monotonic_ns(), command_);
      device_->after_step(monotonic_ns(), world_);
      device_->apply_faults(monotonic_ns(), faults_);
      canopen::CanFrame f;
      while (master_.receive(f) == canopen::TransportStatus::kOk) seen_.push_back(f);
      std::this_thread::sleep_for(1ms);
    }
  }
  // One simulator step at simulated time `t` (monotonic), without waiting: a catch-up burst.
  void step_at(std::int64_t t) {
    device_->before_step(t, command_);
    device_->after_step(t, world_);
    device_->apply_faults(t, faults_);
    canopen::CanFrame f;
    while (master_.receive(f) == canopen::TransportStatus::kOk) seen_.push_back(f);
  }
  void send(const canopen::CanFrame& f) { ASSERT_EQ(master_.send(f), canopen::TransportStatus::kOk); }
  // The first frame with this id seen after `from`.
  const canopen::CanFrame* find(std::uint32_t id, std::size_t from = 0) const {
    for (std::size_t i = from; i < seen_.size(); ++i)
      if (seen_[i].id == id) return &seen_[i];
    return nullptr;
  }
  // Expedited SDO upload of node 1; returns the value (or -1 on abort / no reply).
  std::int64_t sdo_read(std::uint16_t index, std::uint8_t sub) {
    const std::size_t mark = seen_.size();
    send(canopen::CanFrame::make(0x601, {0x40, std::uint8_t(index & 0xFF), std::uint8_t(index >> 8), sub, 0, 0, 0, 0}));
    for (int i = 0; i < 50; ++i) {
      pump(2);
      if (const canopen::CanFrame* r = find(0x581, mark)) {
        if ((r->data[0] & 0xE0) != 0x40) return -1;  // abort
        return static_cast<std::int64_t>(canopen::get_u32(&r->data[4]));
      }
    }
    return -1;
  }
  bool sdo_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
    const std::size_t mark = seen_.size();
    const std::uint8_t cmd = bytes == 1 ? 0x2F : bytes == 2 ? 0x2B : 0x23;
    canopen::CanFrame f = canopen::CanFrame::make(
        0x601, {cmd, std::uint8_t(index & 0xFF), std::uint8_t(index >> 8), sub, 0, 0, 0, 0});
    canopen::put_u32(&f.data[4], value);
    send(f);
    for (int i = 0; i < 50; ++i) {
      pump(2);
      if (const canopen::CanFrame* r = find(0x581, mark)) return r->data[0] == 0x60;
    }
    return false;
  }
  DriveCommand command_;
  WorldOutput world_;
  ActiveFaults faults_;
  std::vector<canopen::CanFrame> seen_;

 private:
  std::unique_ptr<EmulatedDevice> device_;
  canopen::UdpMulticastTransport master_;
  std::int64_t t0_;
};

TEST(SimWiring, DrivesFollowTheCia402StateMachineAndFeedThePhysics) {
  if (!have_drive_devices()) GTEST_SKIP() << "components/sim_drives is not in this build";
  DriveBench b(config());
  b.pump(30);
  // NMT reset of node 1 -> boot-up message 0x701 [0x00].
  const std::size_t mark = b.seen_.size();
  b.send(canopen::CanFrame::make(0x000, {0x81, 0x01}));
  b.pump(40);
  const canopen::CanFrame* boot = b.find(0x701, mark);
  ASSERT_NE(boot, nullptr) << "no boot-up after NMT reset node";
  EXPECT_EQ(boot->dlc, 1);
  EXPECT_EQ(boot->data[0], 0x00);
  // Identity over SDO: device type 0x1000 of a CiA 402 drive (config/sim_drives.yaml).
  EXPECT_EQ(b.sdo_read(0x1000, 0), 0x00020192);
  // Statusword after boot: switch on disabled (xxxx xxxx x1xx 0000 under mask 0x4F).
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x4F, 0x40);
  EXPECT_FALSE(b.command_.enabled[0]) << "not powered: the physics brakes the wheel";
  // CSV mode, NMT start, shutdown -> switch on -> enable operation.
  EXPECT_TRUE(b.sdo_write(0x6060, 0, 9, 1));
  b.send(canopen::CanFrame::make(0x000, {0x01, 0x01}));
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x06, 2));
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x6F, 0x21);  // ready to switch on
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x07, 2));
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x6F, 0x23);  // switched on
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x0F, 2));
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x6F, 0x27);  // operation enabled
  // A CSV target of 1.25 rad/s (1e5 counts per rad/s) becomes the physics' command.
  EXPECT_TRUE(b.sdo_write(0x60FF, 0, 125000, 4));
  b.pump(10);
  EXPECT_TRUE(b.command_.enabled[0]);
  EXPECT_NEAR(b.command_.velocity[0], 1.25, 1e-9);
  // The world's measured position and velocity come back in the drive's objects.
  b.world_.joint_position[0] = 0.5;
  b.world_.joint_velocity[0] = 1.2;
  b.pump(5);
  EXPECT_EQ(b.sdo_read(0x6064, 0), 50000);   // position actual, 1e5 counts per rad
  EXPECT_EQ(b.sdo_read(0x606C, 0), 120000);  // velocity actual
  // Quick stop (controlword 0x02): the drive's own ramp at quick_stop_deceleration (40 rad/s^2,
  // config/sim_drives.yaml) from the velocity at its start, whatever the world reports
  // meanwhile; the physics follows it unshaped. Then enable again.
  b.world_.joint_velocity[0] = 1.2;
  ASSERT_TRUE(b.sdo_write(0x605A, 0, 6, 2));  // stay in quick stop active (what the servo writes)
  b.pump(5);
  ASSERT_TRUE(b.sdo_write(0x6040, 0, 0x02, 2));
  const auto qs0 = std::chrono::steady_clock::now();
  b.pump(10);
  EXPECT_TRUE(b.command_.stop_ramp[0]);
  const double ramp_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - qs0).count();
  EXPECT_LT(b.command_.velocity[0], 1.2 - 40.0 * 0.005) << "the ramp does not run on its own";
  EXPECT_GT(b.command_.velocity[0], 1.2 - 40.0 * (ramp_s + 0.01));
  b.pump(40);
  EXPECT_NEAR(b.command_.velocity[0], 0.0, 1e-9) << "the ramp ends at zero after v / d";
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x0F, 2));
  b.pump(5);
  EXPECT_FALSE(b.command_.stop_ramp[0]);
  b.world_.joint_velocity[0] = 1.2;
  // A drive fault from the scenario: EMCY 0x081 with the code (u16 little-endian) and the
  // statusword's fault bit; the physics loses the drive.
  const std::size_t before_fault = b.seen_.size();
  b.faults_.drive_fault_mask = 1u;
  b.faults_.drive_error_code[0] = 0x2310;
  b.pump(300);
  const canopen::CanFrame* emcy = b.find(0x081, before_fault);
  ASSERT_NE(emcy, nullptr) << "no EMCY";
  EXPECT_EQ(canopen::get_u16(&emcy->data[0]), 0x2310);
  EXPECT_NE(emcy->data[2], 0);  // error register
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x4F, 0x08);  // fault
  EXPECT_FALSE(b.command_.enabled[0]);
  // The cause goes away: a fault reset (rising edge of bit 7) brings it to switch on disabled.
  b.faults_ = ActiveFaults{};
  b.pump(5);
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x00, 2));
  EXPECT_TRUE(b.sdo_write(0x6040, 0, 0x80, 2));
  EXPECT_EQ(b.sdo_read(0x6041, 0) & 0x4F, 0x40);
}

// Issue 15: a simulator that fell behind real time catches up in a burst of steps; the frames
// sent meanwhile reach the drives at the step of their send time, not all at the burst's first
// step (the drive's 20 ms consumer of the master heartbeat would then trip although the master
// sent every 4 ms).
TEST(SimWiring, ACatchUpBurstDeliversTheFramesAtTheirSendTime) {
  if (!have_drive_devices()) GTEST_SKIP() << "components/sim_drives is not in this build";
  DriveBench b(config());
  b.pump(30);
  ASSERT_TRUE(b.sdo_write(0x1016, 1, (127u << 16) | 20u, 4));  // what the servo writes
  const canopen::CanFrame hb = canopen::CanFrame::make(0x77F, {0x05});  // master, operational
  for (int i = 0; i < 10; ++i) {
    b.send(hb);
    b.pump(4);
  }
  auto tripped = [&](std::size_t from) {
    for (std::size_t i = from; i < b.seen_.size(); ++i)
      if (b.seen_[i].id == 0x081 && canopen::get_u16(&b.seen_[i].data[0]) == 0x8130) return true;
    return false;
  };
  const std::size_t mark = b.seen_.size();
  ASSERT_FALSE(tripped(0));
  // The simulator does not run for 30 ms; the master's heartbeat goes on every 4 ms.
  const std::int64_t stalled_at = monotonic_ns();
  for (int i = 0; i < 8; ++i) {
    b.send(hb);
    std::this_thread::sleep_for(4ms);
  }
  // The burst: one step per simulated millisecond up to now, as fast as it can.
  for (std::int64_t t = stalled_at; t <= monotonic_ns(); t += 1000000) b.step_at(t);
  for (int i = 0; i < 10; ++i) {
    b.send(hb);
    b.pump(4);
  }
  EXPECT_FALSE(tripped(mark)) << "the drive's heartbeat consumer tripped in the catch-up burst";
  // And it does trip when the heartbeat really stops (30 ms without one).
  b.pump(40);
  EXPECT_TRUE(tripped(mark)) << "the consumer (20 ms) did not trip without heartbeats";
}

TEST(SimWiring, StaleFeedbackFreezesTheTpdoObjectsAndASilentDriveSendsNothing) {
  if (!have_drive_devices()) GTEST_SKIP() << "components/sim_drives is not in this build";
  DriveBench b(config());
  b.pump(30);
  b.send(canopen::CanFrame::make(0x000, {0x81, 0x01}));
  b.pump(40);
  b.world_.joint_position[0] = 0.5;
  b.pump(5);
  ASSERT_EQ(b.sdo_read(0x6064, 0), 50000);
  // Stale joint states: the feedback objects keep the values of the onset.
  b.faults_.drive_stale_mask = 0x7F;
  b.pump(5);
  b.world_.joint_position[0] = 0.75;
  b.world_.joint_velocity[0] = 2.0;
  b.pump(10);
  EXPECT_EQ(b.sdo_read(0x6064, 0), 50000) << "position actual follows the world during drive_stale";
  EXPECT_EQ(b.sdo_read(0x606C, 0), 0);
  b.faults_ = ActiveFaults{};
  b.pump(5);
  EXPECT_EQ(b.sdo_read(0x6064, 0), 75000) << "the feedback is live again after the fault";
  // Silent: node 1 answers nothing (no SDO reply, no heartbeat) while it lasts.
  b.faults_.drive_silent_mask = 1u;
  b.pump(5);
  EXPECT_EQ(b.sdo_read(0x6064, 0), -1) << "a silent drive answered an SDO";
  b.faults_ = ActiveFaults{};
  b.pump(5);
  EXPECT_EQ(b.sdo_read(0x6064, 0), 75000);
}

// ---------------------------------------------------------------- UST-10LX

// SCIP 2.0: every reply line is "text + checksum"; checksum = (sum of bytes & 0x3F) + 0x30.
bool checksum_ok(const std::string& line) {
  if (line.size() < 2) return false;
  unsigned sum = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) sum += static_cast<unsigned char>(line[i]);
  return static_cast<char>((sum & 0x3F) + 0x30) == line.back();
}

// Reads lines until an empty line (the end of a reply).
std::vector<std::string> read_reply(int fd, std::string& buffer, int timeout_ms = 1000) {
  std::vector<std::string> lines;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    std::size_t nl;
    while ((nl = buffer.find('\n')) != std::string::npos) {
      std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      if (line.empty()) return lines;
      lines.push_back(line);
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char b[4096];
      const ssize_t n = ::recv(fd, b, sizeof b, 0);
      if (n <= 0) return {};
      buffer.append(b, static_cast<std::size_t>(n));
    }
  }
  return {};
}

TEST(SimWiring, LasersScanTheLegsWhereTheWorldPutsThem) {
  if (!have_lrf_devices()) GTEST_SKIP() << "components/sim_lrf is not in this build";
  const SimNodeConfig c = config();
  const double radius = 0.06;
  auto lrf = make_lrf_devices(c, radius, 3);
  WorldOutput out;  // robot at the origin; the legs 0.6 m ahead, 0.2 m apart
  out.left_leg = {0.6, -0.1};
  out.right_leg = {0.6, 0.1};
  lrf->after_step(10'000'000, out);

  const RobotModel model = RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  const auto mount = model.frame_in_base(c.lrfs[0].frame, JointPositions{});
  const double mx = mount.translation().x(), my = mount.translation().y();
  const double myaw = std::atan2(mount.linear()(1, 0), mount.linear()(0, 0));

  Fd tcp(::socket(AF_INET, SOCK_STREAM, 0));
  const sockaddr_in a = loopback(lrf_port(*lrf, 0));
  ASSERT_EQ(::connect(tcp.fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  std::string buf;
  const std::string bm = "BM\n";
  ASSERT_EQ(::send(tcp.fd, bm.data(), bm.size(), 0), 3);
  auto r = read_reply(tcp.fd, buf);
  ASSERT_GE(r.size(), 2u);
  EXPECT_EQ(r[0], "BM");
  const std::string gd = "GD0000108000\n";  // one scan, steps 0..1080, no clustering
  ASSERT_EQ(::send(tcp.fd, gd.data(), gd.size(), 0), static_cast<ssize_t>(gd.size()));
  r = read_reply(tcp.fd, buf, 2000);
  ASSERT_GE(r.size(), 4u);
  EXPECT_EQ(r[0], "GD0000108000");
  EXPECT_EQ(r[1].substr(0, 2), "00");
  EXPECT_TRUE(checksum_ok(r[1])) << r[1];
  EXPECT_TRUE(checksum_ok(r[2])) << "timestamp " << r[2];
  std::string data;
  for (std::size_t i = 3; i < r.size(); ++i) {
    ASSERT_TRUE(checksum_ok(r[i])) << "data line " << i;
    ASSERT_LE(r[i].size(), 65u);
    data += r[i].substr(0, r[i].size() - 1);
  }
  ASSERT_EQ(data.size(), 1081u * 3u);
  std::vector<double> range(1081);
  for (std::size_t s = 0; s < 1081; ++s) {
    const unsigned v = (unsigned(data[3 * s] - 0x30) << 12) | (unsigned(data[3 * s + 1] - 0x30) << 6) |
                       unsigned(data[3 * s + 2] - 0x30);
    range[s] = v * 1e-3;
  }
  // Each leg: the step looking at its centre sees it at (distance - radius), within noise.
  for (const auto& leg : {out.left_leg, out.right_leg}) {
    const double dx = leg[0] - mx, dy = leg[1] - my;
    const double ang = std::atan2(dx * -std::sin(myaw) + dy * std::cos(myaw),
                                  dx * std::cos(myaw) + dy * std::sin(myaw));
    const int step = static_cast<int>(std::lround(540 + ang / (2 * M_PI / 1440)));
    ASSERT_GE(step, 0);
    ASSERT_LE(step, 1080);
    const double expected = std::hypot(dx, dy) - radius;
    EXPECT_NEAR(range[static_cast<std::size_t>(step)], expected, 0.05) << "step " << step;
  }

  // A laser disconnect: the connection is closed.
  ActiveFaults f;
  f.lrf_disconnected[c.lrfs[0].frame == "lrf_left_link" ? 0 : 1] = true;
  lrf->apply_faults(20'000'000, f);
  bool closed = false;
  for (int i = 0; i < 40 && !closed; ++i) {
    pollfd p{tcp.fd, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char b[4096];
      closed = ::recv(tcp.fd, b, sizeof b, 0) <= 0;
    }
  }
  EXPECT_TRUE(closed) << "the client was not dropped";
}

}  // namespace
}  // namespace dtr::sim
