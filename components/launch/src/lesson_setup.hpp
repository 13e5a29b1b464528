#pragma once
// What `dtr-launch lesson` and `dtr-launch faults` share: the options of a simulated lesson,
// its run folder (lesson plan), the variables of
// deploy/sim-lesson.yaml, and the terminal that the progress line and the launcher's lines
// share.
#include <unistd.h>

#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "dtr/common/config.hpp"
#include "dtr/launch/deployment.hpp"

#include "pki.hpp"

namespace dtr::launch {

namespace fs = std::filesystem;

struct LessonOptions {
  unsigned figures = 48;
  std::string out = "run/lesson";
  std::string student = "ana";
  std::string mode = "pt";
  std::string scenario;        // "" = config/scenarios/lesson.yaml; "none" = nothing scripted
  std::string students_dir;    // "" = <root>/run/students
  std::string deploy;          // "" = <root>/deploy/sim-lesson.yaml
  int domain = 0;
  int port_offset = 0;
  std::int64_t seed = 1;
  double timeout_s = 0.0;      // 0 = from the number of figures
  double tempo = 30.0;
  std::vector<std::string> sets;
  bool verbose = false;
  bool report = true;
  bool realtime = true;
  double operator_reset_s = 3.0;
  bool foxglove = false;       // also start dtr-foxglove (the live view)
  int foxglove_port = 8765;
  bool secure = false;         // DDS Security: a PKI in OUT/security, --security for every process
  std::string boards = "none";           // netns: one network namespace per board (netns_boards.hpp)
  std::vector<std::string> cut_links;    // BOARD@T:D
};

inline fs::path exe_dir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : p.parent_path();
}

inline fs::path project_root() {
  if (const char* r = std::getenv("DTR_ROOT"); r != nullptr && *r != '\0') return r;
  return DTR_LAUNCH_SOURCE_DIR;
}

inline std::string mmss(double s) {
  const int t = static_cast<int>(s);
  char b[16];
  std::snprintf(b, sizeof b, "%02d:%02d", t / 60, t % 60);
  return b;
}

inline const char* const kSequence[] = {"forward", "backward", "cclf", "cclb", "ccrf", "ccrb"};

inline void write_lesson_plan(const fs::path& file, const LessonOptions& o) {
  std::ofstream f(file);
  f << "# Lesson plan written by dtr-launch lesson (" << o.figures << " figures).\n";
  f << "tempo_bars_per_min: " << o.tempo << "\n";
  f << "count_in_bars: 1\n";
  f << "repeat: 1\n";
  f << "figures: [";
  for (unsigned i = 0; i < o.figures; ++i) f << (i ? ", " : "") << kSequence[i % 6];
  f << "]\n";
  f << "student:\n  name: " << o.student << "\n  step_length: 1.0\n  height: 1.0\n";
  if (!f) throw ConfigError(file.string() + ": cannot write the lesson plan");
}

// The terminal: launcher lines and the progress line share it.
class Terminal {
 public:
  explicit Terminal(std::ofstream& log) : log_(log), tty_(::isatty(1) != 0) {}
  void line(const std::string& text, bool to_terminal) {
    std::lock_guard<std::mutex> l(m_);
    log_ << text;
    log_.flush();
    if (!to_terminal) return;
    if (tty_ && progress_shown_) std::fputs("\r\033[K", stdout);
    std::fputs(text.c_str(), stdout);
    if (tty_ && progress_shown_) std::fputs(progress_.c_str(), stdout);
    std::fflush(stdout);
  }
  void progress(const std::string& text, bool changed) {
    std::lock_guard<std::mutex> l(m_);
    progress_ = text;
    if (tty_) {
      std::fputs(("\r\033[K" + text).c_str(), stdout);
      progress_shown_ = true;
    } else if (changed) {
      std::fputs((text + "\n").c_str(), stdout);
    }
    std::fflush(stdout);
  }
  void end_progress() {
    std::lock_guard<std::mutex> l(m_);
    if (tty_ && progress_shown_) std::fputs("\n", stdout);
    progress_shown_ = false;
    std::fflush(stdout);
  }

 private:
  std::mutex m_;
  std::ofstream& log_;
  bool tty_;
  bool progress_shown_ = false;
  std::string progress_;
};

inline void copy_if_exists(const fs::path& from, const fs::path& to_dir) {
  std::error_code ec;
  if (!fs::exists(from, ec)) return;
  fs::create_directories(to_dir, ec);
  fs::copy_file(from, to_dir / from.filename(), fs::copy_options::overwrite_existing, ec);
}

struct LessonPaths {
  fs::path root, bin, config, out, students, deploy, scenario, admittance_config;
};

// READCALINFO is on 49151 in config/ft_sensor.yaml; with --port-offset the reader gets a
// copy with its own port (and the simulator listens there), so another lesson on this
// machine does not collide with this one.
inline void use_own_calibration_port(Deployment& d, const LessonPaths& paths, int port) {
  std::ifstream in(paths.config / "ft_sensor.yaml");
  if (!in) throw ConfigError((paths.config / "ft_sensor.yaml").string() + ": cannot read");
  const fs::path derived = paths.out / "config" / "ft_sensor.yaml";
  fs::create_directories(derived.parent_path());
  std::ofstream out(derived);
  out << "# config/ft_sensor.yaml with calibration.tcp_port " << port << " (dtr-launch --port-offset)\n";
  std::string line;
  bool in_cal = false, done = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') in_cal = line.rfind("calibration:", 0) == 0;
    const auto k = line.find("tcp_port:");
    if (in_cal && k != std::string::npos && line.find_first_not_of(' ') == k) {
      const auto hash = line.find('#');
      line = line.substr(0, k) + "tcp_port: " + std::to_string(port) +
             (hash == std::string::npos ? "" : "  " + line.substr(hash));
      done = true;
    }
    out << line << "\n";
  }
  if (!done) throw ConfigError((paths.config / "ft_sensor.yaml").string() + ": no calibration.tcp_port line");
  for (auto& p : d.processes) {
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i) {
      if (p.name == "ft-sensor" && p.args[i] == "--config") p.args[i + 1] = derived.string();
      if (p.name == "sim" && p.args[i] == "--ft-port") {
        const auto colon = p.args[i + 1].find(':');
        p.args[i + 1] = p.args[i + 1].substr(0, colon) + ":" + std::to_string(port);
      }
    }
  }
}

// Checks the options, creates the run folder (fresh), writes the lesson plan (the controller
// runs the shipped config/admittance.yaml); throws ConfigError naming the option.
inline LessonPaths prepare_lesson(const LessonOptions& o) {
  LessonPaths p;
  p.root = project_root();
  p.bin = exe_dir();
  p.config = p.root / "config";
  p.out = fs::absolute(o.out).lexically_normal();
  p.students = o.students_dir.empty() ? p.root / "run" / "students" : fs::absolute(o.students_dir);
  p.deploy = o.deploy.empty() ? p.root / "deploy" / "sim-lesson.yaml" : fs::path(o.deploy);
  p.scenario = o.scenario.empty() ? p.config / "scenarios" / "lesson.yaml" : fs::path(o.scenario);
  if (o.scenario == "none") p.scenario = p.config / "scenarios" / "none.yaml";
  if (o.mode != "pt" && o.mode != "constant") throw ConfigError("--mode '" + o.mode + "': allowed pt, constant");
  if (o.figures < 1 || o.figures > 2000) throw ConfigError("--figures " + std::to_string(o.figures) + ": allowed 1..2000");
  fs::create_directories(p.out / "data");
  fs::create_directories(p.out / "logs");
  fs::create_directories(p.students);
  // A fresh run folder: what an earlier lesson left there would mix with this one.
  for (const char* stale : {"report.md", "face.avi", "lesson.mcap", "summary.json"}) fs::remove(p.out / stale);
  fs::remove_all(p.out / "plots");
  write_lesson_plan(p.out / "lesson.yaml", o);
  // The shipped controller configuration, unchanged: its wrench_sign reads dtr/ft/wrench in the
  // convention dtr-ft-sensor publishes (SYSTEM.md section 4; tests/sim wrench_convention).
  p.admittance_config = p.config / "admittance.yaml";
  return p;
}

// The variables of deploy/sim-lesson.yaml for this lesson (then --set overrides).
inline std::map<std::string, std::string> lesson_variables(const LessonOptions& o, const LessonPaths& p) {
  std::map<std::string, std::string> vars = {
      {"BIN", p.bin.string()},
      {"CONFIG", p.config.string()},
      {"OUT", p.out.string()},
      {"DOMAIN", std::to_string(o.domain)},
      {"QOS", (p.config / "qos" / "loopback.xml").string()},
      {"STUDENT", o.student},
      {"STUDENTS_DIR", p.students.string()},
      {"MODE", o.mode},
      {"LESSON", (p.out / "lesson.yaml").string()},
      {"SCENARIO", p.scenario.string()},
      {"SEED", std::to_string(o.seed)},
      {"FT_PORT", std::to_string(49152 + o.port_offset)},
      {"LRF_LEFT_PORT", std::to_string(10940 + 2 * o.port_offset)},
      {"LRF_RIGHT_PORT", std::to_string(10941 + 2 * o.port_offset)},
      {"CAN_BUS", "udp://239.74.163.2:" + std::to_string(43113 + o.port_offset)},
      {"ADMITTANCE_CONFIG", p.admittance_config.string()},
  };
  // --secure: the run folder's own PKI; every process gets --security ${SECURITY}.
  vars["SECURITY"] = o.secure ? make_pki((p.root / "scripts" / "make-pki.sh").string(), (p.out / "security").string()) : "";
  for (const auto& s : o.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set '" + s + "': expected NAME=VALUE");
    vars[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return vars;
}

}  // namespace dtr::launch
