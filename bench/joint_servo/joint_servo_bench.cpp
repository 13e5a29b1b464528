// Benchmark of the joint servo (issue 7), printed figures, not a test:
//  1. a bare timer loop (PeriodicLoop at the servo cycle) for the jitter reference;
//  2. in the same run, the servo loop as dtr-joint-servo runs it (ServoMaster, the UDP
//     virtual bus, PeriodicLoop) against seven emulated drives on their own thread and bus
//     socket, with a 1 kHz command producer thread:
//     - command received -> RPDO frame written (median, p99): from the moment a command is
//       handed over (what DDS delivery is to the servo) to the return of the send of the
//       first RPDO that carries it; and the processing part alone (command taken at the
//       cycle -> RPDO written);
//     - SYNC period jitter (time of each SYNC send) against the bare loop;
//     - bus load: frames per cycle computed from the configuration vs counted on the bus.
//
//   bench_joint_servo [--seconds S] [--config FILE]
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dtr/canopen/bus_load.hpp"
#include "dtr/canopen/udp_multicast_transport.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_master.hpp"
#include "dtr/sim_drives/sim_drive_bus.hpp"
#include "dtr/sim_drives/sim_drive_config.hpp"

using namespace dtr;
using namespace dtr::canopen;

namespace {

struct Stats {
  double median, p99, max, mean;
};

Stats stats_of(std::vector<double> v) {
  if (v.empty()) return {0, 0, 0, 0};
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))]; };
  return {at(0.5), at(0.99), v.back(), sum / static_cast<double>(v.size())};
}

struct PeriodStats {
  double mean_ms, rms_jitter_us, p99_abs_us, max_abs_us;
};

PeriodStats periods_of(const std::vector<std::int64_t>& t, double nominal_s) {
  std::vector<double> dev;
  double sum = 0, sq = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double p = static_cast<double>(t[i] - t[i - 1]) * 1e-9;
    sum += p;
    const double d = p - nominal_s;
    sq += d * d;
    dev.push_back(std::fabs(d) * 1e6);
  }
  const double n = static_cast<double>(dev.size());
  const Stats s = stats_of(dev);
  return {n > 0 ? sum / n * 1e3 : 0, n > 0 ? std::sqrt(sq / n) * 1e6 : 0, s.p99, s.max};
}

// The newest command, handed over by the producer thread (a DDS reader's role).
struct Mailbox {
  std::mutex m;
  msg::JointCommand command;
  std::int64_t received_ns = 0;
  std::uint64_t count = 0;
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3.0;
  std::string config_path = std::string(DTR_BENCH_CONFIG_DIR) + "/joint_servo.yaml";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--config") == 0) config_path = argv[i + 1];
  }
  joint_servo::JointServoConfig cfg = joint_servo::JointServoConfig::load(config_path);
  const std::uint16_t port = static_cast<std::uint16_t>(20000 + (getpid() * 17) % 20000);
  cfg.buses = {"udp://239.74.163.2:" + std::to_string(port)};
  const double period_s = 1.0 / cfg.cycle_hz;
  const int cycles = static_cast<int>(seconds * cfg.cycle_hz);
  std::printf("joint servo benchmark: %d cycles at %.0f Hz per part, virtual bus udp://239.74.163.2:%u\n",
              cycles, cfg.cycle_hz, port);

  // ---- 1. bare timer loop -------------------------------------------------------------
  std::vector<std::int64_t> bare;
  bare.reserve(static_cast<std::size_t>(cycles) + 1);
  {
    PeriodicLoop loop(period_s);
    for (int i = 0; i < cycles; ++i) bare.push_back(loop.wait_next());
  }

  // ---- 2. the servo loop --------------------------------------------------------------
  std::atomic<bool> quit{false};
  // Emulated drives on their own thread and socket.
  const auto drive_cfgs =
      sim_drives::SimDrivesConfig::load(std::string(DTR_BENCH_CONFIG_DIR) + "/sim_drives.yaml").drives;
  std::thread drives_thread([&] {
    UdpMulticastTransport bus("239.74.163.2", port);
    sim_drives::SimDriveBus drives(drive_cfgs);
    std::int64_t next = monotonic_ns();
    pollfd p{bus.fd(), POLLIN, 0};
    while (!quit) {
      const std::int64_t wait = std::max<std::int64_t>(0, next - monotonic_ns());
      timespec ts{0, static_cast<long>(std::min<std::int64_t>(wait, 999999999))};
      ppoll(&p, 1, &ts, nullptr);
      CanFrame f;
      while (bus.receive(f) != TransportStatus::kWouldBlock) drives.on_frame(f, monotonic_ns());
      const std::int64_t now = monotonic_ns();
      if (now >= next) {
        next += 1000000;
        drives.step(now);
      }
      while (drives.out().pop(f)) bus.send(f);
    }
  });
  // Command producer at 1 kHz.
  Mailbox mailbox;
  std::thread producer([&] {
    PeriodicLoop loop(0.001);
    msg::JointCommand c;
    c.header().source("bench");
    c.mode(msg::MODE_VELOCITY);
    std::uint64_t seq = 0;
    const std::int64_t t0 = monotonic_ns();
    while (!quit) {
      const std::int64_t now = loop.wait_next();
      const double t = static_cast<double>(now - t0) * 1e-9;
      const double v = t < 0.8 ? 0.0 : 0.2 * std::sin(t);  // zero until enabled, then moving
      c.header().seq(++seq);
      c.header().stamp_ns(now);
      for (auto& x : c.velocity()) x = v;
      std::lock_guard<std::mutex> lock(mailbox.m);
      mailbox.command = c;
      mailbox.received_ns = monotonic_ns();
      ++mailbox.count;
    }
  });

  UdpMulticastTransport bus("239.74.163.2", port);
  joint_servo::ServoMaster master(cfg, "bench");
  std::vector<double> end_to_end_us, processing_us;
  std::vector<std::int64_t> sync_times;
  end_to_end_us.reserve(static_cast<std::size_t>(cycles));
  processing_us.reserve(static_cast<std::size_t>(cycles));
  sync_times.reserve(static_cast<std::size_t>(cycles));
  std::uint64_t taken = 0;
  msg::JointCommand command;
  // Frames on the bus per cycle, counted by function (we see our own frames as well).
  std::uint64_t n_sync = 0, n_rpdo = 0, n_tpdo = 0, n_heartbeat = 0, n_other = 0, bits_seen = 0;
  int measured_cycles = 0;
  bool counting = false;
  PeriodicLoop loop(period_s);
  const std::int64_t boot_deadline = monotonic_ns() + 10'000'000'000LL;
  int cycle = 0;
  bool reset_sent = false;
  while (cycle < cycles) {
    const std::int64_t now = loop.wait_next();
    CanFrame f;
    while (bus.receive(f) != TransportStatus::kWouldBlock) {
      master.on_frame(0, f, now);
      if (!counting) continue;
      bits_seen += static_cast<std::uint64_t>(can_frame_bits_worst_case(f.dlc));
      const std::uint32_t fn = f.id & 0x780;
      if (f.id == 0x080) {
        ++n_sync;
      } else if (fn == 0x200 || fn == 0x300 || fn == 0x400 || fn == 0x500) {
        ++n_rpdo;
      } else if (fn == 0x180 || fn == 0x280 || fn == 0x380 || fn == 0x480) {
        ++n_tpdo;
      } else if (fn == 0x700) {
        ++n_heartbeat;
      } else {
        ++n_other;
      }
    }
    std::int64_t rx_ns = 0;
    bool fresh = false;
    {
      std::lock_guard<std::mutex> lock(mailbox.m);
      if (mailbox.count != taken) {
        taken = mailbox.count;
        command = mailbox.command;
        rx_ns = mailbox.received_ns;
        fresh = true;
      }
    }
    const std::int64_t take_ns = monotonic_ns();
    if (fresh) master.on_command(command, take_ns);
    master.step(take_ns, take_ns);
    if (!reset_sent && master.boot_status() == joint_servo::BootStatus::kReady) {
      // The servo starts stopped until the operator's reset: the bench is the operator.
      msg::StopRequest r;
      r.header().source("operator");
      r.command(msg::STOP_CMD_RESET);
      r.reason(msg::STOP_OPERATOR);
      r.detail("reset: bench");
      master.on_stop_request(r, take_ns);
      reset_sent = true;
    }
    bool rpdo_written = false;
    FrameQueue& q = master.tx(0);
    while (q.pop(f)) {
      bus.send(f);
      if (!rpdo_written && (f.id & 0x780) == 0x200 && master.following()) {
        rpdo_written = true;
        const std::int64_t written = monotonic_ns();
        if (fresh) {
          end_to_end_us.push_back(static_cast<double>(written - rx_ns) * 1e-3);
          processing_us.push_back(static_cast<double>(written - take_ns) * 1e-3);
        }
      }
      if (f.id == 0x080 && master.following()) sync_times.push_back(monotonic_ns());
    }
    joint_servo::StopEvent s;
    while (master.pop_stop_event(s)) std::printf("  servo stop: %s\n", s.detail);
    joint_servo::ServoEvent e;
    while (master.pop_event(e)) {
    }
    if (master.following()) {
      if (counting) ++measured_cycles;
      counting = true;
      ++cycle;
    } else if (now > boot_deadline) {
      std::printf("the servo did not enable within 10 s\n");
      quit = true;
      producer.join();
      drives_thread.join();
      return 1;
    }
  }
  quit = true;
  producer.join();
  drives_thread.join();

  // ---- report -------------------------------------------------------------------------
  const PeriodStats pb = periods_of(bare, period_s);
  const PeriodStats ps = periods_of(sync_times, period_s);
  std::printf("\nperiod jitter (nominal %.3f ms)        mean [ms]  rms [us]  p99 |dev| [us]  max |dev| [us]\n",
              period_s * 1e3);
  std::printf("  bare timer loop (PeriodicLoop)      %9.4f %9.1f %15.1f %15.1f\n", pb.mean_ms, pb.rms_jitter_us,
              pb.p99_abs_us, pb.max_abs_us);
  std::printf("  servo loop, SYNC send times         %9.4f %9.1f %15.1f %15.1f\n", ps.mean_ms, ps.rms_jitter_us,
              ps.p99_abs_us, ps.max_abs_us);
  const Stats e2e = stats_of(end_to_end_us);
  const Stats proc = stats_of(processing_us);
  std::printf("\ncommand -> RPDO written (%zu samples)    median [us]  p99 [us]  max [us]\n", end_to_end_us.size());
  std::printf("  received -> written (1 kHz stream)  %11.1f %9.1f %9.1f\n", e2e.median, e2e.p99, e2e.max);
  std::printf("  taken at the cycle -> written       %11.1f %9.1f %9.1f\n", proc.median, proc.p99, proc.max);

  const BusLoadCalculator load = cfg.bus_load(0);
  const double mc = measured_cycles > 0 ? measured_cycles : 1;
  const double measured_cyclic = static_cast<double>(n_sync + n_rpdo + n_tpdo) / mc;
  std::printf("\nbus load                               computed    measured (%d cycles)\n", measured_cycles);
  std::printf("  cyclic frames per cycle             %8d %12.2f  (SYNC %.2f, RPDO %.2f, TPDO %.2f)\n",
              load.frames_per_cycle(), measured_cyclic, n_sync / mc, n_rpdo / mc, n_tpdo / mc);
  std::printf("  heartbeat frames per second         %8.1f %12.1f\n",
              load.periodic_bits_per_second() / can_frame_bits_worst_case(1),
              static_cast<double>(n_heartbeat) / (mc * period_s));
  std::printf("  worst-case bits per second          %8.0f %12.0f  (other frames: %llu)\n", load.bits_per_second(),
              static_cast<double>(bits_seen) / (mc * period_s), static_cast<unsigned long long>(n_other));
  std::printf("  load at %.0f kbit/s                  %7.1f %% %11.1f %%\n", cfg.bitrate / 1e3, load.load() * 100.0,
              static_cast<double>(bits_seen) / (mc * period_s) / cfg.bitrate * 100.0);
  std::printf("  servo counters: tpdo_missed %llu, stops %llu\n",
              static_cast<unsigned long long>(master.counters().tpdo_missed),
              static_cast<unsigned long long>(master.counters().stops));
  return 0;
}
