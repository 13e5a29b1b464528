// The cost of DDS Security, side by side in one run (docs/security.md, "Cost"): one-way
// latency (median, p99) of a sample at 1 kHz from a publisher process to a subscriber
// process, and the CPU each of them uses, security off and on, for dtr/ft/wrench (signed:
// rtps_protection SIGN) and dtr/joints/command (also encrypted). Not a test: it prints figures.
//
//   bench_security [--seconds S] [--rate HZ] [--qos FILE] [--domain D] [--no-fifo]
//
// The PKI is made by scripts/make-pki.sh in a temporary folder. The wrench goes from the
// ft_sensor identity to the admittance, the command from the admittance to the joint_servo.
// Latency = arrival (CLOCK_REALTIME) - the stamp written just before write(); both processes
// are on this machine, so one clock. The load average is printed with the figures.
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dtr/common/dds.hpp"
#include "dtr/common/topics.hpp"

namespace {

using namespace std::chrono_literals;

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}
double mono_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}
std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct Args {
  std::string role;      // "", pub, sub
  std::string topic = "wrench";
  std::string security;  // "" = off
  std::string qos;
  int domain = 180;
  double seconds = 10.0;
  double rate = 1000.0;
  bool fifo = true;
};

dtr::DdsOptions dds(const Args& a, const char* name) {
  dtr::DdsOptions o;
  o.domain = a.domain;
  o.qos_file = a.qos;
  o.name = name;
  o.security = a.security;
  return o;
}

template <typename T>
int publish(const Args& a, const dtr::topics::TopicSpec& spec, const char* name) {
  dtr::Participant p(dds(a, name));
  auto w = p.make_writer<T>(spec);
  if (!w.wait_for_readers(1, 60s)) {
    std::printf("RESULT error=no-reader\n");
    return 1;
  }
  std::this_thread::sleep_for(500ms);
  T s{};
  const long period_ns = static_cast<long>(1e9 / a.rate);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const double warm = 1.0;
  const double t0 = mono_s();
  double c0 = -1.0, w0 = 0.0;
  long n = 0;
  while (mono_s() - t0 < a.seconds + warm + 1.0) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    if (c0 < 0 && mono_s() - t0 >= warm) {
      c0 = cpu_s();
      w0 = mono_s();
    }
    s.header().stamp_ns(dtr::wall_time_ns());
    w.write(s);
    ++n;
  }
  const double cpu = (cpu_s() - c0) / (mono_s() - w0) * 100.0;
  std::printf("RESULT role=pub sent=%ld cpu_pct=%.1f\n", n, cpu);
  return 0;
}

template <typename T>
int subscribe(const Args& a, const dtr::topics::TopicSpec& spec, const char* name) {
  dtr::Participant p(dds(a, name));
  auto r = p.make_reader<T>(spec);
  std::vector<double> lat;
  lat.reserve(static_cast<std::size_t>(a.rate * (a.seconds + 5)));
  if (!r.wait_for_writers(1, 60s)) {
    std::printf("RESULT error=no-writer\n");
    return 1;
  }
  dtr::ReadLoop loop;
  T s{};
  double first = -1.0, c0 = 0.0, w0 = 0.0;
  const double warm = 1.5;
  loop.on_data(r, [&] {
    while (r.take(s)) {
      const double l = (dtr::wall_time_ns() - s.header().stamp_ns()) * 1e-3;
      const double now = mono_s();
      if (first < 0) first = now;
      if (now - first < warm) continue;
      if (lat.empty()) {
        c0 = cpu_s();
        w0 = now;
      }
      lat.push_back(l);
    }
  });
  const double t_end = mono_s() + a.seconds + 30.0;
  loop.run(100ms, [&] {
    return mono_s() < t_end && (lat.empty() || mono_s() - w0 < a.seconds);
  });
  if (lat.size() < 10) {
    std::printf("RESULT error=few-samples n=%zu\n", lat.size());
    return 1;
  }
  const double cpu = (cpu_s() - c0) / (mono_s() - w0) * 100.0;
  std::sort(lat.begin(), lat.end());
  const auto q = [&](double f) { return lat[std::min(lat.size() - 1, static_cast<std::size_t>(f * lat.size()))]; };
  std::printf("RESULT role=sub n=%zu median_us=%.1f p99_us=%.1f max_us=%.1f cpu_pct=%.1f\n", lat.size(), q(0.5),
              q(0.99), lat.back(), cpu);
  return 0;
}

int child(const Args& a) {
  // As the lesson runs its processes (SCHED_FIFO where allowed, docs/sim.md): without it a
  // loaded machine's scheduling delays dominate the figures. Fast DDS's threads inherit it.
  if (a.fifo) {
    sched_param sp{};
    sp.sched_priority = 40;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::fprintf(stderr, "bench_security: SCHED_FIFO not allowed\n");
  }
  if (a.topic == "wrench") {
    return a.role == "pub" ? publish<dtr::msg::Wrench>(a, dtr::topics::kWrench, "ft_sensor")
                           : subscribe<dtr::msg::Wrench>(a, dtr::topics::kWrench, "admittance");
  }
  return a.role == "pub" ? publish<dtr::msg::JointCommand>(a, dtr::topics::kJointCommand, "admittance")
                         : subscribe<dtr::msg::JointCommand>(a, dtr::topics::kJointCommand, "joint_servo");
}

// Runs `self` with args, returns its RESULT line.
struct Child {
  pid_t pid = -1;
  int fd = -1;
};
Child spawn(const std::vector<std::string>& argv) {
  int p[2];
  if (pipe(p) != 0) return {};
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    dup2(p[1], 1);
    close(p[0]);
    std::vector<char*> v;
    for (const auto& s : argv) v.push_back(const_cast<char*>(s.c_str()));
    v.push_back(nullptr);
    execv("/proc/self/exe", v.data());
    _exit(127);
  }
  close(p[1]);
  c.fd = p[0];
  return c;
}
std::string finish(Child& c) {
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(c.fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(c.fd);
  int st = 0;
  waitpid(c.pid, &st, 0);
  const auto at = out.find("RESULT ");
  if (at == std::string::npos) return "RESULT error=no-output";
  return out.substr(at, out.find('\n', at) - at);
}
double field(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=");
  return at == std::string::npos ? -1.0 : std::atof(line.c_str() + at + key.size() + 2);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_security: %s needs a value\n", k.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--role") a.role = next();
    else if (k == "--topic") a.topic = next();
    else if (k == "--security") a.security = next();
    else if (k == "--qos") a.qos = next();
    else if (k == "--domain") a.domain = std::atoi(next().c_str());
    else if (k == "--seconds") a.seconds = std::atof(next().c_str());
    else if (k == "--rate") a.rate = std::atof(next().c_str());
    else if (k == "--no-fifo") a.fifo = false;
    else {
      std::fprintf(stderr, "usage: bench_security [--seconds S] [--rate HZ] [--qos FILE] [--domain D] [--no-fifo]\n");
      return 2;
    }
  }
  if (a.qos.empty()) a.qos = std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml";
  if (!a.role.empty()) return child(a);

  const std::string pki = "/tmp/dtr_bench_security_" + std::to_string(getpid());
  const std::string mk = std::string(DTR_SOURCE_DIR) + "/scripts/make-pki.sh " + pki + " --force >/dev/null";
  if (std::system(mk.c_str()) != 0) {
    std::fprintf(stderr, "bench_security: make-pki.sh failed\n");
    return 1;
  }
  std::printf("DDS Security cost: %g Hz, %g s per run, QoS %s, %s, %u CPUs, load average before: %s\n", a.rate,
              a.seconds, a.qos.c_str(), a.fifo ? "SCHED_FIFO 40" : "normal scheduling",
              std::thread::hardware_concurrency(), loadavg().c_str());
  std::printf("%-20s %-9s %8s %10s %10s %10s %9s %9s\n", "topic", "security", "samples", "median_us", "p99_us",
              "max_us", "pub_cpu%", "sub_cpu%");
  int dom = a.domain;
  for (const char* topic : {"wrench", "command"}) {
    for (const bool secure : {false, true}) {
      std::vector<std::string> base = {"bench_security", "--topic", topic, "--qos", a.qos, "--domain",
                                       std::to_string(dom++), "--seconds", std::to_string(a.seconds),
                                       "--rate", std::to_string(a.rate)};
      if (secure) base.insert(base.end(), {"--security", pki});
      if (!a.fifo) base.push_back("--no-fifo");
      auto sub_args = base;
      sub_args.insert(sub_args.end(), {"--role", "sub"});
      auto pub_args = base;
      pub_args.insert(pub_args.end(), {"--role", "pub"});
      Child sub = spawn(sub_args);
      Child pub = spawn(pub_args);
      const std::string s = finish(sub);
      const std::string p = finish(pub);
      std::printf("%-20s %-9s %8.0f %10.1f %10.1f %10.1f %9.1f %9.1f\n",
                  std::string(topic) == "wrench" ? "dtr/ft/wrench" : "dtr/joints/command", secure ? "on" : "off",
                  field(s, "n"), field(s, "median_us"), field(s, "p99_us"), field(s, "max_us"), field(p, "cpu_pct"),
                  field(s, "cpu_pct"));
      if (s.find("error") != std::string::npos || p.find("error") != std::string::npos) {
        std::printf("  (%s | %s)\n", s.c_str(), p.c_str());
      }
      std::fflush(stdout);
    }
  }
  std::printf("load average after: %s\n", loadavg().c_str());
  std::string rm = "rm -rf " + pki;
  return std::system(rm.c_str()) == 0 ? 0 : 1;
}
