// bench_e2e: the sensor-to-drive path of the robot with the real executables, against the
// floors measured side by side in the same run (not a test: prints figures).
//
//   bench_e2e [--seconds N] [--json] [--no-realtime]
//
// What runs: `dtr-launch lesson` (every executable its own process, the simulator's emulated
// F/T sensor at 1 kHz and drives, the servo at 250 Hz; DDS on the loopback profile) on a DDS
// domain and device ports of its own (--domain, --port-offset). This process observes without
// changing the product:
//   - a DDS reader of dtr/ft/wrench: header.stamp_ns is the RDT datagram's arrival (kernel
//     SO_TIMESTAMPNS, CLOCK_REALTIME) in dtr-ft-sensor; a reader in another process is what
//     dtr-admittance gets;
//   - a DDS reader of dtr/joints/command: dtr-admittance steps on each wrench and stamps the
//     command with that wrench's stamp, so each command names the wrench (and datagram) it
//     came from;
//   - a sniffer on the virtual CAN bus (UDP multicast, python-can wire format): the RPDOs of
//     each SYNC cycle carry the 7 targets in drive counts (llround(v * counts_per_unit)), which
//     identify the command the servo used (cycles whose targets match no command or more than
//     one are not counted: standstill, repeated values).
// Hops (all in microseconds, CLOCK_REALTIME on one machine):
//   ft_to_admittance    datagram arrival -> wrench taken by a reader in another process
//                       (dtr-ft-sensor + one DDS hop + the reader's wake-up)
//   admittance_to_servo wrench taken by a reader -> its command taken by a reader (the
//                       controller's wake-up and step + one DDS hop + the reader's wake-up; the
//                       wrench's transfer to the controller and to this reader run in parallel)
//   servo_to_can        command taken by a reader -> its RPDO on the bus (includes waiting for
//                       the next 4 ms servo cycle: uniform 0..4 ms by design)
//   e2e                 datagram arrival -> RPDO on the bus
// The readers here are Fast DDS wait-set readers like the product's (dtr::ReadLoop): each
// reading includes one receive (wake-up) latency, the same a product reader pays.
// Floors in the same run: (b) Cyclone DDS `ddsperf` ping/pong at 1 kHz on loopback (one-way =
// RTT / 2), at the product's real-time priority; cyclictest (rt-tests) at the controller's
// priority and period; the bare UDP receive of the CAN sniffer. After the lesson: (a) the same
// cores in one process without DDS (FtCore -> AdmittanceCore -> ServoMaster with emulated
// drives in memory), their step() costs. CPU and resident memory per process from /proc over
// the window, deadline misses from dtr/health.
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "dtr/admittance/admittance_core.hpp"
#include "dtr/canopen/udp_multicast_transport.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/ft_sensor/ft_core.hpp"
#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_master.hpp"
#include "dtr/sim_drives/sim_drive_bus.hpp"
#include "dtr/sim_drives/sim_drive_config.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct Stats {
  std::size_t n = 0;
  double median = 0, p99 = 0, max = 0;
};

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double load_average() {
  double l = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = 0;
    std::fclose(f);
  }
  return l;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  // Children start with normal scheduling whatever this process runs at (the launcher and
  // chrt set their own).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sched_param normal{};
  posix_spawnattr_setschedpolicy(&attr, SCHED_OTHER);
  posix_spawnattr_setschedparam(&attr, &normal);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSCHEDULER);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    std::fprintf(stderr, "bench_e2e: cannot start %s: %s\n", args[0].c_str(), std::strerror(rc));
    return -1;
  }
  return pid;
}

bool have_program(const char* name) {
  const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// ---- /proc ---------------------------------------------------------------------------------

struct ProcSample {
  std::string name;
  double cpu_s = 0;
  double rss_mb = 0;
};

std::map<pid_t, ProcSample> descendants(pid_t root) {
  std::map<pid_t, pid_t> parent;
  std::map<pid_t, ProcSample> all;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string n = e.path().filename().string();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0]))) continue;
    const pid_t pid = std::atoi(n.c_str());
    const std::string stat = read_text("/proc/" + n + "/stat");
    const auto open = stat.find('(');
    const auto close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    ProcSample s;
    s.name = stat.substr(open + 1, close - open - 1);
    std::istringstream in(stat.substr(close + 2));
    std::string f;
    unsigned long long ut = 0, st = 0;
    long ppid = 0, rss_pages = 0;
    for (int i = 3; i <= 24 && in >> f; ++i) {
      if (i == 4) ppid = std::atol(f.c_str());
      if (i == 14) ut = std::stoull(f);
      if (i == 15) st = std::stoull(f);
      if (i == 24) rss_pages = std::atol(f.c_str());
    }
    s.cpu_s = static_cast<double>(ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
    s.rss_mb = static_cast<double>(rss_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
    parent[pid] = static_cast<pid_t>(ppid);
    all[pid] = s;
  }
  std::map<pid_t, ProcSample> out;
  for (const auto& [pid, s] : all) {
    for (pid_t p = pid; p > 1 && parent.count(p); p = parent[p]) {
      if (p == root) {
        out[pid] = s;
        break;
      }
    }
  }
  return out;
}

// ---- observations --------------------------------------------------------------------------

// stamp: header.stamp_ns (the datagram's arrival); written: the DDS source timestamp (the
// writer's clock at write()); received: the DDS reception timestamp (in this reader's
// history); recv: taken by this process's wait-set thread.
struct WrenchSeen {
  std::int64_t stamp, written, received, recv;
};
struct CommandSeen {
  std::int64_t stamp, written, received, recv;
  std::array<std::int64_t, 7> counts;
};
// rpdo_recv / sync_recv: the sender's wall clock at send (python-can timestamp in the frame:
// the servo's own time of putting the frame on the bus, free of this sniffer's latency).
struct CycleSeen {
  std::int64_t rpdo_recv = 0, sync_recv = 0;
  std::array<std::int64_t, 7> counts{};
  unsigned have = 0;  // bit per node
};

struct Observer {
  std::atomic<bool> measuring{false};
  std::atomic<bool> quit{false};
  std::vector<WrenchSeen> wrenches;
  std::vector<CommandSeen> commands;
  std::vector<CycleSeen> cycles;
  std::vector<double> can_udp_us;     // python-can sender stamp -> received here
  std::atomic<std::uint64_t> commands_moving{0};
  std::map<std::string, double> deadline_misses;  // component -> at window start
  std::map<std::string, double> deadline_misses_end;
  std::array<double, 7> counts_per_unit{};
  std::array<std::uint8_t, 7> node_ids{};
};

void can_sniffer(Observer& o, const std::string& group, std::uint16_t port) {
  dtr::canopen::UdpMulticastTransport bus(group, port);
  pollfd p{bus.fd(), POLLIN, 0};
  CycleSeen cur;
  while (!o.quit.load()) {
    if (poll(&p, 1, 100) <= 0) continue;
    dtr::canopen::CanFrame f;
    while (bus.receive(f) == dtr::canopen::TransportStatus::kOk) {
      const std::int64_t now = dtr::wall_time_ns();
      if (!o.measuring.load()) continue;
      const auto sent = static_cast<std::int64_t>(std::llround(bus.last_timestamp() * 1e9));
      if (f.id == 0x080) {  // SYNC: the cycle's RPDOs precede it
        cur.sync_recv = sent;
        o.cycles.push_back(cur);
        o.can_udp_us.push_back(static_cast<double>(now - sent) * 1e-3);
        cur = CycleSeen{};
        continue;
      }
      if ((f.id & 0x780) != 0x200 || f.dlc < 6) continue;  // RPDO1: controlword, target_velocity
      const unsigned node = f.id & 0x7F;
      for (std::size_t a = 0; a < 7; ++a) {
        if (o.node_ids[a] != node) continue;
        std::int32_t v = 0;
        std::memcpy(&v, &f.data[2], 4);  // CANopen: little endian (this machine too)
        cur.counts[a] = v;
        cur.have |= 1u << a;
        cur.rpdo_recv = sent;
      }
    }
  }
}

// ---- floors --------------------------------------------------------------------------------

struct Ddsperf {
  double rtt_median = 0, rtt_p99 = 0, rtt_max = 0;
  long count = 0;
  bool ok = false;
};

// ddsperf prints one line per second: "... 50% Xus 90% Yus 99% Zus max Wus cnt N".
Ddsperf parse_ddsperf(const std::string& path) {
  Ddsperf d;
  std::ifstream in(path);
  std::string line;
  std::vector<double> med, p99;
  while (std::getline(in, line)) {
    const auto a = line.find(" 50% ");
    const auto b = line.find(" 99% ");
    const auto c = line.find(" max ");
    const auto e = line.find(" cnt ");
    if (a == std::string::npos || b == std::string::npos || c == std::string::npos || e == std::string::npos) continue;
    const long cnt = std::atol(line.c_str() + e + 5);
    if (cnt <= 0) continue;
    med.push_back(std::atof(line.c_str() + a + 5));
    p99.push_back(std::atof(line.c_str() + b + 5));
    d.rtt_max = std::max(d.rtt_max, std::atof(line.c_str() + c + 5));
    d.count += cnt;
  }
  if (med.empty()) return d;
  d.rtt_median = stats_of(med).median;  // median of the 1 s medians
  d.rtt_p99 = stats_of(p99).median;     // median of the 1 s p99s
  d.ok = true;
  return d;
}

struct Cyclic {
  double p99 = 0, max = 0, median = 0;
  long samples = 0;
  bool ok = false;
};

// cyclictest -h: histogram lines "USEC COUNT" then "# Max Latencies: N".
Cyclic parse_cyclictest(const std::string& path) {
  Cyclic c;
  std::ifstream in(path);
  std::string line;
  std::vector<std::pair<long, long>> hist;
  while (std::getline(in, line)) {
    if (line.rfind("# Max Latencies:", 0) == 0) c.max = std::atof(line.c_str() + 16);
    if (line.empty() || line[0] == '#') continue;
    long us = 0, n = 0;
    if (std::sscanf(line.c_str(), "%ld %ld", &us, &n) == 2) hist.emplace_back(us, n);
  }
  for (const auto& h : hist) c.samples += h.second;
  if (c.samples == 0) return c;
  long acc = 0;
  bool have_median = false;
  for (const auto& h : hist) {
    acc += h.second;
    if (!have_median && acc >= c.samples / 2) {
      c.median = static_cast<double>(h.first);
      have_median = true;
    }
    if (acc >= static_cast<long>(0.99 * static_cast<double>(c.samples))) {
      c.p99 = static_cast<double>(h.first);
      break;
    }
  }
  c.ok = true;
  return c;
}

// ---- (a): the cores in one process ---------------------------------------------------------

struct CoresResult {
  Stats ft_us, admittance_us, servo_us, chain_us;
  bool servo_following = false;
};

CoresResult run_cores(double seconds) {
  using namespace dtr;
  CoresResult r;
  ft::FtSensorConfig fc = ft::load_ft_sensor_config(std::string(DTR_CONFIG_DIR) + "/ft_sensor.yaml");
  fc.bias_at_startup = false;
  fc.when_missing = ft::MissingJointState::kNominal;
  const RobotModel ft_model = RobotModel::load(fc.urdf);
  ft::FtCore ft_core(fc, {1e-6, 1e-6}, ft_model);

  admittance::AdmittanceConfig ac =
      admittance::AdmittanceConfig::load_file(std::string(DTR_CONFIG_DIR) + "/admittance.yaml");
  const RobotModel model = RobotModel::load(ac.urdf);
  const figure_db::FigureDatabase figures = figure_db::FigureDatabase::load_directory(ac.figures_dir);
  admittance::LessonPlan lesson = admittance::LessonPlan::load_file(ac.lesson);
  lesson.count_in_bars = 0;
  lesson.repeat = 1000;
  admittance::AdmittanceCore core(ac, model, figures, lesson);
  const auto out_frame = model.frame_id(fc.output_frame);
  admittance::CoreInputs in;
  admittance::CoreOutputs out;

  joint_servo::JointServoConfig sc = joint_servo::JointServoConfig::load(std::string(DTR_CONFIG_DIR) + "/joint_servo.yaml");
  sc.buses = {"udp://239.74.163.2:1"};  // never opened: the frames go to the drives in memory
  joint_servo::ServoMaster master(sc, "bench");
  const auto drive_cfgs =
      sim_drives::SimDrivesConfig::load(std::string(DTR_CONFIG_DIR) + "/sim_drives.yaml").drives;
  sim_drives::SimDriveBus drives(drive_cfgs);
  msg::JointCommand cmd;
  cmd.header().source("bench");
  cmd.mode(msg::MODE_VELOCITY);

  std::vector<double> ft_ns, adm_ns, servo_ns, chain_ns;
  rdt::Record rec;
  rec.counts = {1000, -2000, -395208000, -4942000, 23977000, 3000};
  const long steps = static_cast<long>(seconds * 1000.0);
  admittance::Axes pos{};
  const std::int64_t t0 = monotonic_ns();
  for (long k = 1; k <= steps + 5000; ++k) {
    const std::int64_t t = t0 + k * 1'000'000;
    const bool measure = k > 5000;  // the drives boot and enable first
    const auto a = Clock::now();
    rec.rdt_sequence = static_cast<std::uint32_t>(k);
    rec.counts[0] = static_cast<std::int32_t>(200000.0 * std::sin(static_cast<double>(k) * 0.004));
    const ft::FtEvent e = ft_core.on_record(t, t, rec);
    const auto b = Clock::now();
    in.t_ns = t;
    in.wrench.present = e.publish;
    in.wrench.stamp_ns = e.wrench.stamp_ns;
    in.wrench.frame = out_frame ? *out_frame : admittance::kNoFrame;
    for (int i = 0; i < 3; ++i) {
      in.wrench.force[static_cast<std::size_t>(i)] = e.wrench.value[i];
      in.wrench.torque[static_cast<std::size_t>(i)] = e.wrench.value[i + 3];
    }
    in.wrench.fault = e.wrench.fault;
    in.joints.present = true;
    in.joints.stamp_ns = t;
    in.joints.drive_state.fill(msg::DRIVE_OPERATION_ENABLED);
    for (std::size_t i = 0; i < admittance::kAxes; ++i) {
      in.joints.velocity[i] = out.drive_velocity[i];
      pos[i] += out.drive_velocity[i] * 0.001;
    }
    in.joints.position = pos;
    in.legs.fresh = k % 25 == 0;
    in.legs.partner_position = {0.35, 0.0};
    in.legs.confidence = 0.9;
    core.step(in, out);
    const auto c = Clock::now();
    double servo = 0;
    if (k % 4 == 0) {  // 250 Hz
      for (std::size_t i = 0; i < 7; ++i) cmd.velocity()[i] = out.drive_velocity[i];
      cmd.header().stamp_ns(t);
      cmd.header().seq(static_cast<std::uint64_t>(k));
      const auto s0 = Clock::now();
      master.on_command(cmd, t);
      master.step(t, t);
      const auto s1 = Clock::now();
      servo = std::chrono::duration<double, std::micro>(s1 - s0).count();
      canopen::CanFrame f;
      while (master.tx(0).pop(f)) drives.on_frame(f, t);
    }
    drives.step(t);
    canopen::CanFrame f;
    while (drives.out().pop(f)) master.on_frame(0, f, t);
    if (!measure) continue;
    const double ft_us = std::chrono::duration<double, std::micro>(b - a).count();
    const double adm_us = std::chrono::duration<double, std::micro>(c - b).count();
    ft_ns.push_back(ft_us);
    adm_ns.push_back(adm_us);
    if (k % 4 == 0) {
      servo_ns.push_back(servo);
      chain_ns.push_back(ft_us + adm_us + servo);
    }
  }
  r.ft_us = stats_of(ft_ns);
  r.admittance_us = stats_of(adm_ns);
  r.servo_us = stats_of(servo_ns);
  r.chain_us = stats_of(chain_ns);
  r.servo_following = master.following();
  return r;
}

void add_hop(std::vector<std::pair<std::string, double>>& kv, const std::string& name, const Stats& s) {
  kv.emplace_back(name + "_samples", static_cast<double>(s.n));
  kv.emplace_back(name + "_median_us", s.median);
  kv.emplace_back(name + "_p99_us", s.p99);
  kv.emplace_back(name + "_max_us", s.max);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  bool json = false, realtime = true;
  std::string qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  bool data_sharing = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--json")) {
      json = true;
    } else if (!std::strcmp(argv[i], "--qos") && i + 1 < argc) {
      qos = fs::absolute(argv[++i]).string();
    } else if (!std::strcmp(argv[i], "--no-data-sharing")) {
      data_sharing = false;
    } else if (!std::strcmp(argv[i], "--no-realtime")) {
      realtime = false;
    } else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("usage: bench_e2e [--seconds N] [--json] [--no-realtime] [--qos FILE] [--no-data-sharing]\n"
                  "  N: measurement window (default 60; the figures need >= 60, shorter is a smoke run)\n"
                  "  FILE: the Fast DDS profiles of the lesson and the observers (default config/qos/loopback.xml)\n"
                  "  --no-data-sharing: FILE with <data_sharing> OFF in every endpoint profile (the option of\n"
                  "    the UDP transport only, since config/qos/loopback.xml has no shared-memory transport;\n"
                  "    Fast DDS uses data sharing for bounded types by default)\n");
      return 0;
    } else {
      std::fprintf(stderr, "bench_e2e: unknown argument '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (!(seconds >= 1.0 && seconds <= 3600.0)) {
    std::fprintf(stderr, "bench_e2e: --seconds %g: allowed 1..3600\n", seconds);
    return 2;
  }
  if (!fs::is_regular_file(qos)) {
    std::fprintf(stderr, "bench_e2e: --qos %s: no such file\n", qos.c_str());
    return 2;
  }
  FILE* out = json ? stderr : stdout;  // --json: the object alone on stdout
  const pid_t me = getpid();
  const int domain = 200 + static_cast<int>(me % 30);
  const int port_offset = 400 + static_cast<int>(me % 200);
  const std::uint16_t can_port = static_cast<std::uint16_t>(43113 + port_offset);
  const std::string dir = "/tmp/bench_e2e_" + std::to_string(me);
  fs::create_directories(dir);
  const double load0 = load_average();
  std::fprintf(out, "bench_e2e: %.0f s window, %u CPUs, load average %.2f, DDS domain %d, CAN udp://239.74.163.2:%u\n"
               "  QoS %s\n", seconds, std::thread::hardware_concurrency(), load0, domain, can_port, qos.c_str());

  // The observers (DDS readers, the CAN sniffer) at the product's real-time priority, so that
  // they wake up like the product's readers do (the DDS threads inherit it).
  bool observer_rt = false;
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = 45;
    observer_rt = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    if (!observer_rt) std::fprintf(out, "bench_e2e: SCHED_FIFO not allowed: the observers run at normal priority\n");
  }
  if (!data_sharing) {
    std::string text = read_text(qos);
    std::string variant;
    const std::string tag = "<qos>";
    std::size_t pos = 0, n = 0;
    for (std::size_t at; (at = text.find(tag, pos)) != std::string::npos; pos = at + tag.size(), ++n) {
      variant += text.substr(pos, at + tag.size() - pos);
      variant += "<data_sharing><kind>OFF</kind></data_sharing>";
    }
    variant += text.substr(pos);
    qos = dir + "/qos-no-data-sharing.xml";
    std::ofstream(qos) << variant;
    std::fprintf(out, "  data sharing OFF in %zu endpoint profiles: %s\n", n, qos.c_str());
  }
  Observer obs;
  {
    const auto sc = dtr::joint_servo::JointServoConfig::load(std::string(DTR_CONFIG_DIR) + "/joint_servo.yaml");
    for (std::size_t a = 0; a < 7; ++a) {
      obs.counts_per_unit[a] = sc.axes[a].velocity_counts_per_unit;
      obs.node_ids[a] = static_cast<std::uint8_t>(sc.axes[a].node_id);
    }
  }
  obs.wrenches.reserve(static_cast<std::size_t>(seconds * 1100));
  obs.commands.reserve(static_cast<std::size_t>(seconds * 1100));
  obs.cycles.reserve(static_cast<std::size_t>(seconds * 300));
  std::thread sniffer([&] { can_sniffer(obs, "239.74.163.2", can_port); });

  // The lesson: long enough for start-up and the window.
  const unsigned figures = static_cast<unsigned>(std::min(2000.0, (seconds + 120.0) / 2.0));
  std::vector<std::string> launch = {std::string(DTR_BIN_DIR) + "/dtr-launch", "lesson",
                                     "--domain", std::to_string(domain), "--port-offset", std::to_string(port_offset),
                                     "--figures", std::to_string(figures), "--out", dir + "/run",
                                     "--scenario", "none", "--no-report", "--operator-reset", "1",
                                     "--set", "QOS=" + qos};
  if (!realtime) launch.push_back("--no-realtime");
  const pid_t lesson = spawn(launch, dir + "/lesson.log");
  if (lesson < 0) return 1;

  dtr::DdsOptions o;
  o.domain = domain;
  o.qos_file = qos;
  o.name = "bench_e2e";
  auto participant = std::make_unique<dtr::Participant>(o);
  // Deep-history readers (profile dtr_stream, compatible with the 5 ms writers): a late wake-up
  // here loses no sample.
  auto wrench_r = participant->make_reader<dtr::msg::Wrench>(dtr::topics::kWrench.name, "dtr_stream");
  auto command_r = participant->make_reader<dtr::msg::JointCommand>(dtr::topics::kJointCommand.name, "dtr_stream");
  auto health_r = participant->make_reader<dtr::msg::Health>(dtr::topics::kHealth);
  dtr::msg::Wrench w;
  dtr::msg::JointCommand c;
  dtr::msg::Health h;
  std::map<std::string, double> misses_now;
  dtr::ReadLoop loop;
  eprosima::fastdds::dds::SampleInfo info;
  const auto ok = eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  loop.on_data(wrench_r, [&] {
    while (wrench_r.raw()->take_next_sample(&w, &info) == ok) {
      const std::int64_t now = dtr::wall_time_ns();
      if (!info.valid_data) continue;
      if (obs.measuring.load() && !w.fault()) {
        obs.wrenches.push_back({w.header().stamp_ns(), info.source_timestamp.to_ns(),
                                info.reception_timestamp.to_ns(), now});
      }
    }
  });
  loop.on_data(command_r, [&] {
    while (command_r.raw()->take_next_sample(&c, &info) == ok) {
      const std::int64_t now = dtr::wall_time_ns();
      if (!info.valid_data) continue;
      CommandSeen s{c.header().stamp_ns(), info.source_timestamp.to_ns(), info.reception_timestamp.to_ns(), now, {}};
      bool moving = false;
      for (std::size_t a = 0; a < 7; ++a) {
        s.counts[a] = std::llround(c.velocity()[a] * obs.counts_per_unit[a]);
        moving = moving || s.counts[a] != 0;
      }
      if (moving) obs.commands_moving.fetch_add(1);
      if (obs.measuring.load()) obs.commands.push_back(s);
    }
  });
  loop.on_data(health_r, [&] {
    while (health_r.take(h)) misses_now[h.component_name().to_string()] = static_cast<double>(h.deadline_misses());
  });
  std::thread reader([&] { loop.run(std::chrono::milliseconds(100), [&] { return !obs.quit.load(); }); });

  // Wait until the robot dances (moving commands), then 5 s more.
  const auto give_up = Clock::now() + std::chrono::seconds(180);
  int status = 0;
  bool died = false;
  while (obs.commands_moving.load() < 500 && Clock::now() < give_up) {
    if (waitpid(lesson, &status, WNOHANG) == lesson) {
      died = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (died || obs.commands_moving.load() < 500) {
    std::fprintf(stderr, "bench_e2e: the lesson did not start moving (see %s/lesson.log)\n", dir.c_str());
    obs.quit.store(true);
    loop.request_stop();
    reader.join();
    sniffer.join();
    if (!died) {
      kill(lesson, SIGINT);
      waitpid(lesson, &status, 0);
    }
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::seconds(5));

  // The floors, side by side with the window.
  const std::string cyclone_uri =
      "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  setenv("CYCLONEDDS_URI", cyclone_uri.c_str(), 1);
  const std::string dds_domain = std::to_string(domain + 1 > 232 ? domain - 1 : domain + 1);
  const std::string dur = std::to_string(static_cast<int>(seconds + 2));
  const bool have_ddsperf = have_program("ddsperf");
  const bool have_cyclictest = have_program("cyclictest");
  const bool have_chrt = realtime && geteuid() == 0 && have_program("chrt");
  auto rt = [&](std::vector<std::string> cmd, int prio) {
    if (!have_chrt) return cmd;
    std::vector<std::string> v = {"chrt", "-f", std::to_string(prio)};
    v.insert(v.end(), cmd.begin(), cmd.end());
    return v;
  };
  pid_t pong = -1, ping = -1, cyclic = -1;
  if (have_ddsperf) {
    pong = spawn(rt({"ddsperf", "-i", dds_domain, "-D", std::to_string(static_cast<int>(seconds + 6)), "pong", "waitset"}, 45),
                 dir + "/pong.log");
    std::this_thread::sleep_for(std::chrono::seconds(1));
    ping = spawn(rt({"ddsperf", "-i", dds_domain, "-D", dur, "ping", "1000Hz", "waitset"}, 45), dir + "/ping.log");
  }
  if (have_cyclictest) {
    cyclic = spawn({"cyclictest", "-q", "-m", "-t1", "-p", realtime ? "45" : "0", "-i", "1000", "-h", "20000",
                    "-D", dur},
                   dir + "/cyclictest.log");
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));

  // The window.
  const auto proc0 = descendants(lesson);
  obs.deadline_misses = misses_now;  // read on the reader thread; benign for a benchmark
  obs.measuring.store(true);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  obs.measuring.store(false);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto proc1 = descendants(lesson);
  const double load1 = load_average();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // one more health sample
  obs.deadline_misses_end = misses_now;

  for (pid_t p : {ping, pong, cyclic}) {
    if (p > 0) waitpid(p, &status, 0);
  }
  kill(lesson, SIGINT);
  obs.quit.store(true);
  loop.request_stop();
  reader.join();
  sniffer.join();
  participant.reset();
  waitpid(lesson, &status, 0);
  // Keep the logs, not the lesson's recording and video (tens of MB per run).
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/run", ec)) {
    if (e.path().filename() != "logs") fs::remove_all(e.path(), ec);
  }

  // ---- the hops ----
  std::unordered_map<std::int64_t, const WrenchSeen*> wrench_of;
  std::vector<double> ft_hop, ft_publish, wrench_dds, wrench_wake, adm_hop, controller, command_dds, command_wake,
      servo_hop, e2e, cmd_interval_dev, sync_period_dev, arrival_to_cmd, wrench_interval_dev;
  const auto us = [](std::int64_t d) { return static_cast<double>(d) * 1e-3; };
  for (std::size_t i = 0; i < obs.wrenches.size(); ++i) {
    const WrenchSeen& x = obs.wrenches[i];
    wrench_of[x.stamp] = &x;
    ft_hop.push_back(us(x.recv - x.stamp));
    ft_publish.push_back(us(x.written - x.stamp));
    wrench_dds.push_back(us(x.recv - x.written));
    wrench_wake.push_back(us(x.recv - x.received));
    if (i > 0) wrench_interval_dev.push_back(std::fabs(us(x.stamp - obs.wrenches[i - 1].stamp) - 1000.0));
  }
  std::map<std::array<std::int64_t, 7>, std::vector<std::size_t>> by_counts;
  for (std::size_t i = 0; i < obs.commands.size(); ++i) {
    const CommandSeen& x = obs.commands[i];
    by_counts[x.counts].push_back(i);
    const auto it = wrench_of.find(x.stamp);
    if (it != wrench_of.end()) {
      adm_hop.push_back(us(x.recv - it->second->recv));
      controller.push_back(us(x.written - it->second->recv));
    }
    command_dds.push_back(us(x.recv - x.written));
    command_wake.push_back(us(x.recv - x.received));
    arrival_to_cmd.push_back(us(x.recv - x.stamp));
    if (i > 0) cmd_interval_dev.push_back(std::fabs(us(x.written - obs.commands[i - 1].written) - 1000.0));
  }
  std::size_t ambiguous = 0, unmatched = 0, standstill = 0;
  for (std::size_t k = 0; k < obs.cycles.size(); ++k) {
    const CycleSeen& cy = obs.cycles[k];
    if (k > 0) sync_period_dev.push_back(std::fabs(us(cy.sync_recv - obs.cycles[k - 1].sync_recv) - 4000.0));
    if (cy.have != 0x7F) continue;
    bool zero = true;
    for (auto v : cy.counts) zero = zero && v == 0;
    if (zero) {
      ++standstill;
      continue;
    }
    const auto it = by_counts.find(cy.counts);
    if (it == by_counts.end()) {
      ++unmatched;
      continue;
    }
    if (it->second.size() != 1) {
      ++ambiguous;
      continue;
    }
    const CommandSeen& x = obs.commands[it->second.front()];
    servo_hop.push_back(us(cy.rpdo_recv - x.recv));
    e2e.push_back(us(cy.rpdo_recv - x.stamp));
  }
  const Stats s_ft = stats_of(ft_hop), s_adm = stats_of(adm_hop), s_servo = stats_of(servo_hop),
              s_e2e = stats_of(e2e), s_a2c = stats_of(arrival_to_cmd), s_cmd_jit = stats_of(cmd_interval_dev),
              s_sync_jit = stats_of(sync_period_dev), s_can = stats_of(obs.can_udp_us),
              s_ft_pub = stats_of(ft_publish), s_wdds = stats_of(wrench_dds), s_wwake = stats_of(wrench_wake),
              s_ctl = stats_of(controller), s_cdds = stats_of(command_dds), s_cwake = stats_of(command_wake),
              s_w_jit = stats_of(wrench_interval_dev);

  const Ddsperf floor = have_ddsperf ? parse_ddsperf(dir + "/ping.log") : Ddsperf{};
  const Cyclic cyc = have_cyclictest ? parse_cyclictest(dir + "/cyclictest.log") : Cyclic{};
  const double ow_med = floor.rtt_median / 2.0, ow_p99 = floor.rtt_p99 / 2.0;

  // ---- (a) the cores in one process, after the lesson ----
  const CoresResult cores = run_cores(std::min(seconds, 20.0));

  // ---- CPU per process ----
  struct Cpu {
    std::string name;
    double pct, rss;
  };
  std::vector<Cpu> cpu;
  double robot_total = 0, sim_total = 0;
  for (const auto& [pid, s1] : proc1) {
    const auto it = proc0.find(pid);
    if (it == proc0.end()) continue;
    const double pct = 100.0 * (s1.cpu_s - it->second.cpu_s) / wall;
    cpu.push_back({s1.name, pct, s1.rss_mb});
    if (s1.name == "dtr-sim" || s1.name.rfind("dtr-sim-", 0) == 0) {
      sim_total += pct;
    } else if (s1.name.rfind("dtr-", 0) == 0 && s1.name != "dtr-launch") {  // not the supervisor
      robot_total += pct;
    }
  }
  std::sort(cpu.begin(), cpu.end(), [](const Cpu& a, const Cpu& b) { return a.pct > b.pct; });

  // ---- report ----
  auto ratio = [](double v, double f) { return f > 0 ? v / f : 0.0; };
  std::fprintf(out, "\nobservers (DDS readers, CAN sniffer) %s\n", observer_rt ? "SCHED_FIFO 45" : "normal priority");
  std::fprintf(out, "load average %.2f at the start, %.2f at the end of the window (%.1f s)\n", load0, load1, wall);
  std::fprintf(out, "\n%-22s %8s %10s %10s %10s %10s\n", "hop (us)", "samples", "median", "p99", "max", "p99/floor");
  auto row = [&](const char* name, const Stats& s, bool with_ratio) {
    std::fprintf(out, "%-22s %8zu %10.0f %10.0f %10.0f", name, s.n, s.median, s.p99, s.max);
    if (with_ratio && ow_p99 > 0) std::fprintf(out, " %10.2f", s.p99 / ow_p99);
    std::fprintf(out, "\n");
  };
  row("ft_to_admittance", s_ft, true);
  row("  ft: arrival->write", s_ft_pub, false);
  row("  wrench DDS hop", s_wdds, true);
  row("    of which wake-up", s_wwake, false);
  row("admittance_to_servo", s_adm, true);
  row("  controller step", s_ctl, false);
  row("  command DDS hop", s_cdds, true);
  row("    of which wake-up", s_cwake, false);
  row("arrival_to_command", s_a2c, false);
  row("servo_to_can", s_servo, false);
  row("e2e", s_e2e, false);
  std::fprintf(out, "  (DDS hop = source timestamp (write) -> taken by a wait-set reader in another process, the one-way\n"
               "   figure the floor's RTT / 2 measures; wake-up = in the reader's history -> taken; controller step =\n"
               "   the wrench taken here -> its command written; servo_to_can waits for the next 4 ms cycle)\n");
  std::fprintf(out, "  rates: wrench %.0f Hz, command %.0f Hz, SYNC %.0f Hz\n", static_cast<double>(obs.wrenches.size()) / wall,
               static_cast<double>(obs.commands.size()) / wall, static_cast<double>(obs.cycles.size()) / wall);
  std::fprintf(out, "  (servo_to_can waits for the next 4 ms cycle; cycles: %zu, matched %zu, standstill %zu, "
               "ambiguous %zu, unmatched %zu)\n", obs.cycles.size(), s_servo.n, standstill, ambiguous, unmatched);
  std::fprintf(out, "%-22s %8zu %10.0f %10.0f %10.0f   (python-can sender stamp -> sniffer)\n", "can_udp_receive",
               s_can.n, s_can.median, s_can.p99, s_can.max);
  if (floor.ok) {
    std::fprintf(out, "floor (b) ddsperf ping/pong 1 kHz, %ld round trips: RTT median %.0f, p99 %.0f, max %.0f -> "
                 "one-way median %.0f, p99 %.0f%s\n", floor.count, floor.rtt_median, floor.rtt_p99, floor.rtt_max,
                 ow_med, ow_p99, have_chrt ? " (SCHED_FIFO 45)" : "");
    std::fprintf(out, "  (p99 = median of ddsperf's 1 s p99s; median likewise)\n");
  } else {
    std::fprintf(out, "floor (b): ddsperf %s\n", have_ddsperf ? "gave no figures (see the log)" : "not installed (cyclonedds-tools)");
  }
  std::fprintf(out, "\nloop timing (us)          samples     median        p99        max\n");
  std::fprintf(out, "%-22s %10zu %10.0f %10.0f %10.0f   |interval - 1 ms| of the datagram arrivals (the source)\n",
               "F/T datagrams 1 kHz", s_w_jit.n, s_w_jit.median, s_w_jit.p99, s_w_jit.max);
  std::fprintf(out, "%-22s %10zu %10.0f %10.0f %10.0f   |period - 4 ms| of the SYNC sends\n", "servo 250 Hz", s_sync_jit.n,
               s_sync_jit.median, s_sync_jit.p99, s_sync_jit.max);
  std::fprintf(out, "%-22s %10zu %10.0f %10.0f %10.0f   |interval - 1 ms| of the command writes\n",
               "controller 1 kHz", s_cmd_jit.n, s_cmd_jit.median, s_cmd_jit.p99, s_cmd_jit.max);
  if (cyc.ok) {
    std::fprintf(out, "%-22s %10ld %10.0f %10.0f %10.0f   wake-up latency, 1 ms, %s\n", "cyclictest", cyc.samples,
                 cyc.median, cyc.p99, cyc.max, realtime ? "SCHED_FIFO 45" : "normal priority");
  } else {
    std::fprintf(out, "cyclictest: %s\n", have_cyclictest ? "gave no figures" : "not installed (rt-tests)");
  }
  std::fprintf(out, "\n(a) the cores in one process, no DDS (us)  median    p99    max\n");
  std::fprintf(out, "  FtCore::on_record                      %7.2f %7.2f %7.1f\n", cores.ft_us.median, cores.ft_us.p99, cores.ft_us.max);
  std::fprintf(out, "  AdmittanceCore::step                   %7.2f %7.2f %7.1f\n", cores.admittance_us.median,
               cores.admittance_us.p99, cores.admittance_us.max);
  std::fprintf(out, "  ServoMaster on_command + step          %7.2f %7.2f %7.1f%s\n", cores.servo_us.median,
               cores.servo_us.p99, cores.servo_us.max, cores.servo_following ? "" : " (drives not following!)");
  std::fprintf(out, "  the chain (one servo cycle)            %7.2f %7.2f %7.1f\n", cores.chain_us.median,
               cores.chain_us.p99, cores.chain_us.max);
  std::fprintf(out, "\nCPU over the window (%% of one core), resident MB, deadline misses in the window\n");
  for (const Cpu& p : cpu) {
    if (p.pct < 0.05 && p.name.rfind("dtr-", 0) != 0) continue;
    std::string comp = p.name.substr(p.name.rfind("dtr-", 0) == 0 ? 4 : 0);
    std::replace(comp.begin(), comp.end(), '-', '_');
    double miss = -1;
    const auto e = obs.deadline_misses_end.find(comp);
    const auto b = obs.deadline_misses.find(comp);
    if (e != obs.deadline_misses_end.end()) miss = e->second - (b != obs.deadline_misses.end() ? b->second : 0);
    std::fprintf(out, "  %-18s %6.1f %8.1f", p.name.c_str(), p.pct, p.rss);
    if (miss >= 0) std::fprintf(out, " %8.0f", miss);
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "  robot's executables %5.1f %% (goal <= 30), simulator and emulators %.1f %%\n", robot_total, sim_total);
  std::fprintf(out, "(lesson log and floor logs: %s)\n", dir.c_str());

  if (json) {
    std::vector<std::pair<std::string, double>> kv;
    kv.emplace_back("seconds", wall);
    kv.emplace_back("load_avg_start", load0);
    kv.emplace_back("load_avg_end", load1);
    add_hop(kv, "ft_to_admittance", s_ft);
    add_hop(kv, "admittance_to_servo", s_adm);
    add_hop(kv, "arrival_to_command", s_a2c);
    add_hop(kv, "servo_to_can", s_servo);
    add_hop(kv, "e2e", s_e2e);
    add_hop(kv, "can_udp_receive", s_can);
    add_hop(kv, "ft_publish", s_ft_pub);
    add_hop(kv, "wrench_dds_hop", s_wdds);
    add_hop(kv, "wrench_wakeup", s_wwake);
    add_hop(kv, "controller_step", s_ctl);
    add_hop(kv, "command_dds_hop", s_cdds);
    add_hop(kv, "command_wakeup", s_cwake);
    kv.emplace_back("wrench_rate_hz", static_cast<double>(obs.wrenches.size()) / wall);
    kv.emplace_back("command_rate_hz", static_cast<double>(obs.commands.size()) / wall);
    kv.emplace_back("cycles_matched", static_cast<double>(s_servo.n));
    kv.emplace_back("cycles_unmatched", static_cast<double>(unmatched));
    kv.emplace_back("cycles_ambiguous", static_cast<double>(ambiguous));
    kv.emplace_back("floor_rtt_median_us", floor.rtt_median);
    kv.emplace_back("floor_rtt_p99_us", floor.rtt_p99);
    kv.emplace_back("floor_rtt_max_us", floor.rtt_max);
    kv.emplace_back("floor_oneway_median_us", ow_med);
    kv.emplace_back("floor_oneway_p99_us", ow_p99);
    kv.emplace_back("ft_to_admittance_p99_ratio", ratio(s_ft.p99, ow_p99));
    kv.emplace_back("ft_to_admittance_median_ratio", ratio(s_ft.median, ow_med));
    kv.emplace_back("admittance_to_servo_p99_ratio", ratio(s_adm.p99, ow_p99));
    kv.emplace_back("admittance_to_servo_median_ratio", ratio(s_adm.median, ow_med));
    kv.emplace_back("wrench_dds_hop_p99_ratio", ratio(s_wdds.p99, ow_p99));
    kv.emplace_back("wrench_dds_hop_median_ratio", ratio(s_wdds.median, ow_med));
    kv.emplace_back("command_dds_hop_p99_ratio", ratio(s_cdds.p99, ow_p99));
    kv.emplace_back("command_dds_hop_median_ratio", ratio(s_cdds.median, ow_med));
    kv.emplace_back("servo_cycle_jitter_p99_us", s_sync_jit.p99);
    kv.emplace_back("servo_cycle_jitter_max_us", s_sync_jit.max);
    kv.emplace_back("controller_interval_jitter_p99_us", s_cmd_jit.p99);
    kv.emplace_back("controller_interval_jitter_max_us", s_cmd_jit.max);
    kv.emplace_back("cyclictest_p99_us", cyc.p99);
    kv.emplace_back("cyclictest_max_us", cyc.max);
    kv.emplace_back("servo_cycle_jitter_p99_ratio", ratio(s_sync_jit.p99, cyc.p99));
    kv.emplace_back("core_ft_median_us", cores.ft_us.median);
    kv.emplace_back("core_admittance_median_us", cores.admittance_us.median);
    kv.emplace_back("core_admittance_p99_us", cores.admittance_us.p99);
    kv.emplace_back("core_servo_median_us", cores.servo_us.median);
    kv.emplace_back("core_chain_p99_us", cores.chain_us.p99);
    kv.emplace_back("cpu_robot_pct", robot_total);
    kv.emplace_back("cpu_sim_pct", sim_total);
    std::printf("{");
    for (std::size_t i = 0; i < kv.size(); ++i) {
      std::printf("%s\"%s\": %.3f", i ? ", " : "", kv[i].first.c_str(), std::isfinite(kv[i].second) ? kv[i].second : 0.0);
    }
    std::printf("}\n");
  }
  return 0;
}
