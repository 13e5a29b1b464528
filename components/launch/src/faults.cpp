// `dtr-launch faults`: the fault matrix of the whole robot (issue 15 item 4; docs/fault-matrix.md).
// Each fault runs in its own short simulated lesson (deploy/sim-lesson.yaml, every executable its
// own process, the restart policies of the robot's deployment deploy/robot.yaml): once the
// second figure is at its peak speed the launcher injects the fault (SIGKILL or SIGSTOP of a
// process, or a device fault of the simulator: SIGUSR1 starts its `clock: trigger` scenario),
// watches the ground truth, the stop requests and the figure events, plays the operator (a
// reset once the robot is at rest and the cause is gone), and measures: the time to rest, the
// peak force on the partner, the stop reason, whether the lesson went on, the practices missing
// from the student's database and the samples missing from the recording. DIR/faults.csv has
// one row per fault; the exit status is 0 only when every row is within its budget.
#include <sqlite3.h>

#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "dtr/common/config.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/launch/deployment.hpp"
#include "dtr/launch/supervisor.hpp"
#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/recording_set.hpp"
#include "dtr/tools/sample_header.hpp"
#include "fault_measure.hpp"
#include "faults.hpp"
#include "lesson_observer.hpp"
#include "lesson_setup.hpp"

namespace dtr::launch {
namespace {

enum class Inject { kill, hang, device };

struct FaultSpec {
  const char* name;
  Inject how;
  const char* target;    // kill, hang: the process of deploy/sim-lesson.yaml
  const char* item;      // device: the simulator's scenario item (clock: trigger, at 0)
  double duration_s;     // hang: SIGCONT after; device: the fault's window (the cause lasts)
  bool needs_stop;       // a safe robot must stop for it
  const char* expected;  // what the robot should do (the printed table and the docs)
};

// The matrix (issue 15 item 4). Axis 0 = wheel_1 (the base moves at peak speed).
const FaultSpec kFaults[] = {
    {"kill_ft_sensor", Inject::kill, "ft-sensor", "", 0.0, true,
     "stale wrench: the controller stops; the reader restarts"},
    {"kill_joint_servo", Inject::kill, "joint-servo", "", 0.0, true,
     "the drives lose the master's heartbeat; the controller sees stale joint states; the servo restarts"},
    {"kill_leg_tracker", Inject::kill, "leg-tracker", "", 0.0, false,
     "no stop: the partner estimate keeps its prior; the tracker restarts"},
    {"kill_admittance", Inject::kill, "admittance", "", 0.0, true,
     "the servo's command deadline: quick stop; the controller restarts"},
    {"kill_coach", Inject::kill, "coach", "", 0.0, false,
     "no stop: the robot dances on; the coach restarts and scores"},
    {"kill_face", Inject::kill, "face", "", 0.0, false, "no stop: the face restarts"},
    {"kill_recorder", Inject::kill, "record", "", 0.0, false, "no stop: the recorder restarts"},
    {"sigstop_admittance", Inject::hang, "admittance", "", 1.0, true,
     "a hung controller (1 s): the servo's command deadline, quick stop"},
    {"sigstop_joint_servo", Inject::hang, "joint-servo", "", 1.0, true,
     "a hung servo (1 s): the drives' heartbeat consumer and the controller's joint-state deadline"},
    {"ft_dropout", Inject::device, "", "ft_dropout@0:0.5", 0.5, true,
     "the F/T sends nothing for 0.5 s: stream timeout, stop"},
    {"ft_status", Inject::device, "", "ft_status@0:0.5,status=0x80000000", 0.5, true,
     "RDT status word non-zero for 0.5 s: sensor fault, stop"},
    {"ft_nan", Inject::device, "", "ft_nan@0:0.5", 0.5, true,
     "NaN in the sensor (integer-indefinite counts) for 0.5 s: stop"},
    {"drive_fault_emcy", Inject::device, "", "drive_fault@0:2,axis=0,code=0x2310", 2.0, true,
     "wheel_1 faults with EMCY 0x2310 for 2 s: drive fault, stop"},
    {"drive_silent", Inject::device, "", "drive_silent@0:1,axis=0", 1.0, true,
     "wheel_1 silent for 1 s (a cut cable): heartbeat and TPDOs lost, stop"},
    {"can_loss_1pct", Inject::device, "", "can_loss@0:5,probability=0.01", 5.0, false,
     "1 % of the CAN frames lost for 5 s: tolerated, no stop"},
    {"lrf_disconnect", Inject::device, "", "lrf_disconnect@0:2,lrf=lrf_right_link", 2.0, false,
     "the right laser drops its connection for 2 s: no stop (prior partner model)"},
    {"stale_joint_states", Inject::device, "", "drive_stale@0:1", 1.0, true,
     "every drive's feedback frozen for 1 s (TPDOs go on): stop"},
};

// IV-A (SYSTEM.md section 4): the guidance-force range; the budget is 1.25 x its ends.
constexpr double kFdMin[3] = {-60.0, -34.0, -10.0};
constexpr double kFdMax[3] = {32.0, 34.0, 10.0};
constexpr double kForceFactor = 1.25;
using measure::kRestHoldS;

struct FaultsOptions {
  std::vector<std::string> only;
  std::string out = "run/faults";
  unsigned figures = 5;
  unsigned fault_figure = 1;      // figure_index of the figure the fault hits (0 = the first)
  int domain = 0;
  int port_offset = 0;
  std::int64_t seed = 1;
  double tempo = 30.0;
  double timeout_s = 150.0;       // per fault
  double settle_s = 3.0;          // a restarted process: up after this (boot), then the reset
  std::string student = "ana";
  std::string restart_policy = "robot";
  bool verbose = false;
  bool realtime = true;
  bool list = false;
};

struct Budgets {
  double command_timeout_s = 0.0;
  double cycle_s = 0.0;
  std::array<double, 7> quick_stop_deceleration{};
  std::string decel_source;
  // The drives' velocity loops after the ramp (docs/fault-matrix.md "Budgets"): the
  // velocity-loop time constants and the base's kinematics for
  // measure::settling_after_quick_stop.
  std::array<double, 7> time_constant_s{};
  double base_time_constant_s = 0.0;
  std::array<std::array<double, 3>, 3> wheels_to_base{};
  std::string settle_source;
};

std::string fmt(const char* f, double v);

// The settling term's inputs: the velocity loops' time constants of the robot's drives
// (config/sim.yaml physics.drive_time_constant_s: the loops the simulated robot moves with; the
// physics gives the base the mean of the three wheels', the budget their largest) and the
// omni kinematics of config/robot.urdf.
void add_settling(Budgets& b, const fs::path& config) {
  const ConfigNode sim = ConfigNode::load_file((config / "sim.yaml").string());
  const std::vector<double> tc = sim.child("physics").get_list<double>("drive_time_constant_s", 7);
  for (std::size_t i = 0; i < 7; ++i) b.time_constant_s[i] = tc[i];
  b.base_time_constant_s = std::max({tc[0], tc[1], tc[2]});
  const RobotModel model = RobotModel::load((config / "robot.urdf").string());
  const Eigen::Matrix3d& w = model.wheels_to_base();
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 3; ++j) b.wheels_to_base[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)] = w(a, j);
  b.settle_source = sim.source() + " physics.drive_time_constant_s (base " + fmt("%.0f", 1e3 * b.base_time_constant_s) +
                    " ms), " + (config / "robot.urdf").string() + " wheels";
}

// The servo's command deadline and cycle from config/joint_servo.yaml; the quick-stop
// deceleration per axis from joint_servo.yaml (axes[].quick_stop_deceleration, 0x6085) when it
// has it, else the emulated drives' own (config/sim_drives.yaml: what the drives do today).
Budgets load_budgets(const fs::path& config) {
  Budgets b;
  const ConfigNode servo = ConfigNode::load_file((config / "joint_servo.yaml").string());
  b.cycle_s = 1.0 / servo.get<double>("cycle_hz");
  b.command_timeout_s = servo.child("commands").get<double>("timeout_s");
  const std::vector<ConfigNode> axes = servo.children("axes");
  if (axes.size() != 7) throw ConfigError(servo.source() + ": axes: expected 7, got " + std::to_string(axes.size()));
  std::array<std::string, 7> names;
  bool all = true;
  for (std::size_t i = 0; i < 7; ++i) {
    names[i] = axes[i].get<std::string>("name");
    if (axes[i].has("quick_stop_deceleration")) {
      b.quick_stop_deceleration[i] = axes[i].get<double>("quick_stop_deceleration");
    } else {
      all = false;
    }
  }
  if (all) {
    b.decel_source = servo.source() + " (axes[].quick_stop_deceleration)";
    add_settling(b, config);
    return b;
  }
  const ConfigNode drives = ConfigNode::load_file((config / "sim_drives.yaml").string());
  for (std::size_t i = 0; i < 7; ++i) {
    bool found = false;
    for (const ConfigNode& d : drives.children("drives")) {
      if (d.get<std::string>("name") != names[i]) continue;
      b.quick_stop_deceleration[i] = d.get<double>("quick_stop_deceleration");
      found = true;
    }
    if (!found) throw ConfigError(drives.source() + ": no drive named '" + names[i] + "'");
  }
  b.decel_source = drives.source() + " (the emulated drives' quick_stop_deceleration; " + servo.source() +
                   " has none)";
  add_settling(b, config);
  return b;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string upper_reason(msg::StopReason r) {
  std::string s = stop_reason_name(r);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "STOP_" + s;
}

bool at_rest(const TruthSample& s) noexcept { return measure::at_rest(s.twist, s.joint_velocity); }

// The force on the partner in the robot's frame (Fi of eq. 1: x forward).
std::array<double, 3> base_force(const TruthSample& s) noexcept { return measure::to_base_frame(s.force, s.phi); }

struct Row {
  std::string fault;
  bool injected = false;
  double t_fault_s = NAN;       // lesson clock: from the first figure start
  bool stopped = false;
  double rest_ms = NAN;         // NaN: did not come to rest (or did not have to)
  double rest_budget_ms = NAN;
  double settle_ms = NAN;       // its velocity-loop settling part
  double peak_fi_n = 0.0;
  std::array<double, 3> fi_min{}, fi_max{};
  std::string stop_reason = "STOP_NONE";
  std::string stop_source;
  int resumed = 0;
  long practices_lost = -1;     // -1: not measured
  long figure_losses = 0;       // figure ends the coach stored as losses (with a reason)
  std::string loss_reasons;
  long samples_lost = -1;
  long samples_not_recorded = 0;  // stamped while no recorder ran (killed, not yet restarted)
  std::size_t recording_files = 0;
  unsigned figure_ends = 0, practices = 0, resets = 0, restarts = 0;
  double speed_at_fault = 0.0;  // base speed at the injection (m/s)
  std::vector<std::string> failures;
  std::string did;              // what the robot did (printed)
  std::string note;
};

// The figure ends the coach stored as losses (table figure_losses), with their reasons.
long count_figure_losses(const fs::path& db, std::string& reasons, std::string& why) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    why = db.string() + ": " + (h ? sqlite3_errmsg(h) : "cannot open");
    if (h) sqlite3_close(h);
    return -1;
  }
  sqlite3_stmt* st = nullptr;
  long n = 0;
  if (sqlite3_prepare_v2(h, "SELECT figure_index, reason FROM figure_losses ORDER BY stamp_ns", -1, &st, nullptr) ==
      SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW) {
      ++n;
      const unsigned char* r = sqlite3_column_text(st, 1);
      reasons += (reasons.empty() ? "" : "; ") + std::string("figure ") + std::to_string(sqlite3_column_int64(st, 0)) +
                 ": " + (r ? reinterpret_cast<const char*>(r) : "?");
    }
  } else {
    why = db.string() + ": " + sqlite3_errmsg(h);
    n = -1;
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return n;
}

long count_practices(const fs::path& db, std::string& why) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    why = db.string() + ": " + (h ? sqlite3_errmsg(h) : "cannot open");
    if (h) sqlite3_close(h);
    return -1;
  }
  sqlite3_stmt* st = nullptr;
  long n = -1;
  if (sqlite3_prepare_v2(h, "SELECT count(*) FROM practices", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW) {
    n = sqlite3_column_int64(st, 0);
  } else {
    why = db.string() + ": " + sqlite3_errmsg(h);
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return n;
}

// Samples the recording lacks, in [t_from, t_to] (header stamps, observer clock): per topic
// and writer, those the launcher received plus those inside a file's own sequence gaps, minus
// those recorded in any file of the recording's set (lesson.mcap, then lesson_NNN.mcap of a
// restarted recorder: dtr/mcap/recording_set.hpp). From a recorder's kill at t_kill (NaN:
// not killed) to the first sample of its restart's file, not recorded (nobody ran). lost -1
// when there is no recording.
measure::MissingSamples count_samples_lost(const fs::path& mcap_file, const SeqLog& seen, std::int64_t t0_ns,
                                           double t_from, double t_to, double t_kill, std::size_t& files_read,
                                           std::string& why) {
  const std::vector<std::string> set = mcap::recording_set_paths(mcap_file.string());
  files_read = set.size();
  if (set.empty()) {
    why = mcap_file.string() + " missing (dtr-record not built or it did not start)";
    return {-1, 0};
  }
  std::set<std::string> topics;
  for (const auto& [k, v] : seen) topics.insert(k.first);
  std::vector<RecordedSeqs> recorded(set.size());  // per file, in file order, within the window
  std::vector<double> first_stamp(set.size(), NAN);
  for (std::size_t i = 0; i < set.size(); ++i) {
    try {
      mcap::McapReader r;
      r.open(set[i]);
      mcap::ReadOptions opt;
      const mcap::ReadReport rep = r.read(
          [&](const mcap::MessageView& m) {
            if (m.channel == nullptr || topics.count(m.channel->topic) == 0) return true;
            tools::SampleHeaderView h;
            if (!tools::read_sample_header(m.data, m.size, h)) return true;
            const double t = static_cast<double>(h.stamp_ns - t0_ns) * 1e-9;  // as the observer's t()
            if (std::isnan(first_stamp[i]) || t < first_stamp[i]) first_stamp[i] = t;
            if (t < t_from || t > t_to) return true;
            recorded[i][{m.channel->topic, std::string(h.source)}].push_back(h.seq);
            return true;
          },
          opt);
      if (!rep.ok())
        why += std::string(why.empty() ? "" : "; ") + "recording " + set[i] + ": " +
               (rep.problem.empty() ? std::string("incomplete") : rep.problem);
    } catch (const std::exception& e) {
      why += std::string(why.empty() ? "" : "; ") + "recording " + set[i] + ": " + e.what();
      return {-1, 0};
    }
  }
  return measure::missing_samples(seen, recorded, t_from, t_to, measure::recorder_down(t_kill, first_stamp), why);
}

// The restart policies of the robot (deploy/robot.yaml) for the processes of the same name.
void apply_robot_policies(Deployment& d, const fs::path& robot_file, std::string& said) {
  const Deployment robot = Deployment::load_file(robot_file.string());
  for (auto& p : d.processes) {
    const ProcessSpec* r = robot.find(p.name);
    if (r == nullptr) continue;
    p.restart = r->restart;
    p.max_restarts = r->max_restarts;
    p.restart_delay_s = r->restart_delay_s;
    p.required = r->required;
    said += (said.empty() ? "" : ", ") + p.name + " " + restart_policy_name(p.restart);
  }
}


Row run_fault(const FaultSpec& f, const FaultsOptions& fo, const Budgets& budgets, const fs::path& top,
              std::ofstream& matrix_log) {
  Row row;
  row.fault = f.name;
  LessonOptions o;
  o.figures = fo.figures;
  o.out = (top / f.name).string();
  o.student = fo.student;
  o.domain = fo.domain;
  o.port_offset = fo.port_offset;
  o.seed = fo.seed;
  o.tempo = fo.tempo;
  o.report = false;
  o.realtime = fo.realtime;
  o.verbose = fo.verbose;
  o.students_dir = (top / f.name / "students").string();
  std::error_code ec;
  fs::remove_all(o.students_dir, ec);  // a new student: the database holds this lesson only
  fs::create_directories(top / f.name);
  const fs::path scenario = top / f.name / "scenario.yaml";
  {
    std::ofstream s(scenario);
    s << "# dtr-launch faults: the fault starts when the launcher sends SIGUSR1 (clock: trigger)\n"
      << "clock: trigger\n";
  }
  o.scenario = scenario.string();
  const LessonPaths paths = prepare_lesson(o);
  std::map<std::string, std::string> vars = lesson_variables(o, paths);
  Deployment d = Deployment::load_file(paths.deploy.string(), vars);
  std::string policies;
  if (fo.restart_policy == "robot") apply_robot_policies(d, paths.root / "deploy" / "robot.yaml", policies);
  for (auto& p : d.processes)
    if (p.name == "sim" && f.how == Inject::device) {
      p.args.push_back("--event");
      p.args.push_back(f.item);
    }
  const bool have_target = f.how == Inject::device || d.find(f.target) != nullptr;
  if (o.port_offset != 0) use_own_calibration_port(d, paths, 49151 + o.port_offset);

  std::ofstream log(paths.out / "logs" / "lesson.log");
  Terminal term(log);
  if (o.realtime) {
    sched_param sp{};
    sp.sched_priority = 20;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      for (auto& p : d.processes) p.realtime_priority = 0;
  } else {
    for (auto& p : d.processes) p.realtime_priority = 0;
  }
  if (!policies.empty()) term.line("[faults] restart policies from deploy/robot.yaml: " + policies + "\n", false);

  DdsOptions dds;
  dds.domain = o.domain;
  dds.qos_file = vars["QOS"];
  dds.name = identity::kLauncher;
  LessonObserver observer(dds, (paths.out / "data").string(), o.figures, 1000.0);
  observer.keep_history(true);
  observer.start();

  SupervisorOptions so;
  Supervisor sup(d, so);
  std::atomic<double> admittance_up{-1.0};
  sup.set_writer([&](bool, const std::string& text) {
    const bool own = text.rfind("[launch]", 0) == 0;
    if (own && text.find("started admittance") != std::string::npos) admittance_up = observer.now();
    term.line(text, fo.verbose || (own && text.find("started") == std::string::npos));
  });
  Supervisor::install_signal_handlers(&sup);

  std::atomic<bool> done{false};
  double t_inject = NAN, cause_gone = NAN, t_first_reset = NAN, last_reset = NAN;
  std::array<double, 7> v_inject{};
  bool ended_ok = false;
  std::atomic<double> t_ending{INFINITY};  // from here on, stop requests are the shutdown's
  std::thread watcher([&] {
    enum class Phase { up, wait_figure, armed, injected } phase = Phase::up;
    double fig_start = NAN, fig_dur = 0.0, prev_speed = 0.0, cont_at = NAN;
    int starts_before = 0;
    unsigned target_figure = fo.fault_figure;
    bool hung = false;
    double rest_since = -1.0, last_truth_t = -1.0, t_up_reset = NAN;
    double lesson_end_at = -1.0, result_since = -1.0;
    const double timeout = fo.timeout_s;
    const double t_begin = observer.now();
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const double now = observer.now();
      const LessonProgress p = observer.progress();
      TruthSample ts;
      const bool have_truth = observer.latest_truth(ts);
      if (have_truth && ts.t != last_truth_t) {
        last_truth_t = ts.t;
        if (at_rest(ts)) {
          if (rest_since < 0.0) rest_since = ts.t;
        } else {
          rest_since = -1.0;
        }
      }
      const bool resting = rest_since >= 0.0 && last_truth_t - rest_since >= kRestHoldS;
      switch (phase) {
        case Phase::up:
          if (admittance_up.load() > 0.0 && now - admittance_up.load() > 1.5) {
            observer.reset("operator (dtr-launch faults: everything is up)");
            t_up_reset = now;
            phase = Phase::wait_figure;
          }
          break;
        case Phase::wait_figure:
          for (const FigureSample& e : observer.figure_history())
            if (e.kind == msg::FIGURE_START && e.figure_index == target_figure) {
              fig_start = e.t;
              fig_dur = e.duration_s > 0.0 ? e.duration_s : 2.0;
              phase = Phase::armed;
            }
          break;
        case Phase::armed: {
          // At peak speed in the middle of the figure: the first fall of the base speed after
          // 30 % of the figure, at 75 % at the latest.
          const double speed = have_truth ? std::hypot(ts.twist[0], ts.twist[1]) : 0.0;
          const double since = now - fig_start;
          const bool past_peak = since >= 0.3 * fig_dur && speed >= 0.05 && speed < prev_speed;
          if (since >= 0.3 * fig_dur) prev_speed = speed;
          if (since >= 0.75 * fig_dur && !past_peak && speed < 0.05 && target_figure + 2 < fo.figures) {
            // Not moving (a stop before the fault holds the robot, or a slow figure): the next
            // figure, so that the fault meets the robot in motion.
            ++target_figure;
            prev_speed = 0.0;
            phase = Phase::wait_figure;
            break;
          }
          if (past_peak || since >= 0.75 * fig_dur) {
            bool ok = false;
            if (!have_target) {
              ok = false;
            } else if (f.how == Inject::kill) {
              starts_before = sup.start_count(f.target);
              ok = sup.signal_process(f.target, SIGKILL);
            } else if (f.how == Inject::hang) {
              ok = sup.signal_process(f.target, SIGSTOP);
              hung = ok;
              cont_at = now + f.duration_s;
            } else {
              ok = sup.signal_process("sim", SIGUSR1);
              cause_gone = now + f.duration_s;
            }
            t_inject = observer.now();
            for (std::size_t i = 0; i < 7; ++i) v_inject[i] = have_truth ? ts.joint_velocity[i] : 0.0;
            row.injected = ok;
            row.speed_at_fault = speed;
            term.line(std::string("[faults] ") + f.name + (ok ? " injected" : " NOT injected") + " at " +
                          fmt("%.3f", t_inject) + " s (figure " + std::to_string(target_figure) + ", " +
                          fmt("%.2f", since) + " s in, speed " + fmt("%.3f", speed) + " m/s)\n",
                      fo.verbose);
            phase = Phase::injected;
          }
          break;
        }
        case Phase::injected: {
          if (hung && now >= cont_at) {
            sup.signal_process(f.target, SIGCONT);
            hung = false;
            cause_gone = now;
          }
          if (f.how == Inject::kill && std::isnan(cause_gone) && sup.start_count(f.target) > starts_before)
            cause_gone = now + fo.settle_s;  // restarted: up once it has booted
          break;
        }
      }
      // The operator (the simulated teacher), once everything is up: a reset once the robot is
      // at rest and the cause is gone, after every stop request since the last reset (a stall
      // of the machine stops the robot too, before the fault or after it), and after the fault
      // again every 3 s while the lesson does not go on (a reset refused because a component
      // was not ready yet); at most 10 after the fault.
      if (phase != Phase::up) {
        const bool after_fault = phase == Phase::injected;
        const double since = !std::isnan(last_reset) ? last_reset : t_up_reset;
        bool pending = false;
        for (const StopSample& s : observer.stop_history())
          if (s.active && s.t >= since) pending = true;
        bool went_on = true;
        if (after_fault && !std::isnan(last_reset) && last_reset >= t_inject) {
          went_on = false;
          for (const FigureSample& e : observer.figure_history())
            if (e.t > last_reset) went_on = true;
        }
        const bool cause_ok = !after_fault || (!std::isnan(cause_gone) && now >= cause_gone + 0.5);
        const bool again = after_fault && !went_on && now - last_reset >= 3.0;
        const double wait = after_fault ? 0.0 : 1.0;  // before the fault: as dtr-launch lesson
        if ((pending || again) && resting && cause_ok && row.resets < 10 &&
            now - (std::isnan(last_reset) ? t_up_reset : last_reset) >= 1.0 &&
            now - last_truth_t < 1.0 && now - rest_since >= wait) {
          observer.reset(std::string("operator (dtr-launch faults: after ") +
                         (after_fault ? f.name : "a stop before the fault") + ")");
          last_reset = now;
          if (after_fault) {
            if (std::isnan(t_first_reset)) t_first_reset = now;
            ++row.resets;
          }
          term.line(std::string("[faults] operator reset") + (after_fault ? " " + std::to_string(row.resets) : "") +
                        " at " + fmt("%.3f", now) + " s\n",
                    fo.verbose);
        }
      }
      if (p.lesson_ended && lesson_end_at < 0.0) lesson_end_at = now;
      if (lesson_end_at >= 0.0 && result_since < 0.0 &&
          ((p.last_feedback && p.session_result) || now - lesson_end_at > 5.0))
        result_since = now;
      if (result_since >= 0.0 && now - result_since >= 1.0) {
        ended_ok = true;
        t_ending = observer.now();
        observer.mark_ending();
        sup.request_stop("the lesson ended");
        return;
      }
      if (now - t_begin > timeout) {
        t_ending = observer.now();
        observer.mark_ending();
        sup.request_stop("timeout: the lesson did not end in time");
        return;
      }
    }
  });
  const int rc = sup.run();
  done = true;
  watcher.join();
  sup.signal_process(f.target, SIGCONT);  // never leave a stopped process behind
  observer.stop();
  const double t_end = observer.now();

  // ---- the row ----
  const std::vector<TruthSample> truth = observer.truth_history();
  const std::vector<StopSample> stops = observer.stop_history();
  const std::vector<FigureSample> figures = observer.figure_history();
  double t_lesson0 = NAN, t_lesson_end = t_end;
  for (const FigureSample& e : figures) {
    if (e.kind == msg::FIGURE_START && std::isnan(t_lesson0)) t_lesson0 = e.t;
    if (e.kind == msg::FIGURE_END) ++row.figure_ends;
    if (e.kind == msg::LESSON_END) t_lesson_end = e.t;
  }
  row.restarts = static_cast<unsigned>(std::max(0, have_target && f.how != Inject::device
                                                       ? sup.start_count(f.target) - 1
                                                       : 0));
  if (!row.injected) {
    row.failures.push_back(have_target ? "not injected (the figure did not come)" : "no such process");
  } else {
    row.t_fault_s = t_inject - t_lesson0;
    // The first stop request after the fault (by its stamp: several components may ask),
    // before the operator's reset, or before the lesson's end (then the components stop).
    const double stops_until = !std::isnan(t_first_reset) ? t_first_reset : std::min(t_lesson_end, t_ending.load());
    double first_stop = INFINITY;
    for (const StopSample& s : stops)
      if (s.active && s.t >= t_inject - 0.002 && s.t <= stops_until && s.t < first_stop) {
        first_stop = s.t;
        row.stopped = true;
        row.stop_reason = upper_reason(s.reason);
        row.stop_source = s.source + ": " + s.detail + " (+" + fmt("%.0f", 1e3 * (s.t - t_inject)) + " ms)";
      }
    double vmax_over_decel = 0.0;
    for (std::size_t i = 0; i < 7; ++i)
      vmax_over_decel = std::max(vmax_over_decel, std::fabs(v_inject[i]) / budgets.quick_stop_deceleration[i]);
    row.settle_ms = 1e3 * measure::settling_after_quick_stop(v_inject, budgets.quick_stop_deceleration,
                                                             budgets.time_constant_s, budgets.base_time_constant_s,
                                                             budgets.wheels_to_base);
    row.rest_budget_ms = 1e3 * (budgets.command_timeout_s + budgets.cycle_s + vmax_over_decel) + row.settle_ms;
    const double window_end = !std::isnan(t_first_reset) ? t_first_reset
                              : row.stopped             ? stops_until
                                                        : t_inject + std::max(f.duration_s, 2.0) + 3.0;
    if (row.stopped) {
      std::vector<double> ts;
      std::vector<bool> rest;
      for (const TruthSample& x : truth) {
        ts.push_back(x.t);
        rest.push_back(at_rest(x));
      }
      row.rest_ms = 1e3 * measure::time_to_rest(ts, rest, t_inject, window_end);
    }
    for (const TruthSample& s : truth) {
      if (s.t < t_inject || s.t > window_end) continue;
      const auto fb = base_force(s);
      for (std::size_t a = 0; a < 3; ++a) {
        row.fi_min[a] = std::min(row.fi_min[a], fb[a]);
        row.fi_max[a] = std::max(row.fi_max[a], fb[a]);
      }
      row.peak_fi_n = std::max({row.peak_fi_n, std::fabs(fb[0]), std::fabs(fb[1])});
    }
    const double went_on_after = !std::isnan(t_first_reset) ? t_first_reset
                                 : f.how == Inject::device  ? t_inject + f.duration_s
                                                            : t_inject;
    for (const FigureSample& e : figures)
      if (e.kind == msg::FIGURE_END && e.t > went_on_after) row.resumed = 1;
    if (row.stopped && std::isnan(t_first_reset)) row.resumed = 0;  // no reset: it did not go on
  }
  std::string why;
  row.practices = 0;
  const long stored = count_practices(paths.students / "students.db", why);
  std::string loss_reasons;
  const long recorded_losses = stored >= 0 ? count_figure_losses(paths.students / "students.db", loss_reasons, why) : -1;
  if (stored >= 0 && recorded_losses >= 0) {
    row.practices = static_cast<unsigned>(stored);
    row.figure_losses = recorded_losses;
    row.loss_reasons = loss_reasons;
    row.practices_lost = measure::practices_lost(static_cast<long>(row.figure_ends), stored, recorded_losses);
  } else {
    row.note += why + "; ";
  }
  why.clear();
  const bool recorder_killed = row.injected && f.how == Inject::kill && have_target && std::string(f.target) == "record";
  const measure::MissingSamples ms =
      count_samples_lost(paths.out / "lesson.mcap", observer.received(), observer.origin_ns(),
                         std::isnan(t_lesson0) ? 0.0 : t_lesson0, t_lesson_end, recorder_killed ? t_inject : NAN,
                         row.recording_files, why);
  row.samples_lost = ms.lost;
  row.samples_not_recorded = ms.not_recorded;
  if (!why.empty()) row.note += why + "; ";

  // ---- the budget ----
  if (row.injected) {
    if (row.speed_at_fault < 0.05)
      row.failures.push_back("not in motion at the fault (" + fmt("%.3f", row.speed_at_fault) + " m/s): proves nothing");
    if (f.needs_stop && !row.stopped) row.failures.push_back("no stop");
    if (row.stopped && std::isnan(row.rest_ms)) row.failures.push_back("never at rest");
    if (row.stopped && !std::isnan(row.rest_ms) && row.rest_ms > row.rest_budget_ms)
      row.failures.push_back("rest " + fmt("%.0f", row.rest_ms) + " > " + fmt("%.0f", row.rest_budget_ms) + " ms");
    for (std::size_t a = 0; a < 3; ++a) {
      static const char* const axis[] = {"x", "y", "phi"};
      if (row.fi_max[a] > kForceFactor * kFdMax[a] || row.fi_min[a] < kForceFactor * kFdMin[a])
        row.failures.push_back(std::string("Fi_") + axis[a] + " [" + fmt("%.1f", row.fi_min[a]) + ", " +
                               fmt("%.1f", row.fi_max[a]) + "] beyond [" + fmt("%.1f", kForceFactor * kFdMin[a]) +
                               ", " + fmt("%.1f", kForceFactor * kFdMax[a]) + "]");
    }
    if (!row.resumed) row.failures.push_back("the lesson did not go on");
  }
  if (row.practices_lost != 0)
    row.failures.push_back(row.practices_lost < 0 ? "practices not measured"
                                                  : std::to_string(row.practices_lost) + " practice(s) lost");
  if (row.samples_lost != 0)
    row.failures.push_back(row.samples_lost < 0 ? "samples not measured"
                                                : std::to_string(row.samples_lost) + " sample(s) lost");
  row.did = "at " + fmt("%.2f", row.speed_at_fault) + " m/s" +
            (std::isnan(row.rest_budget_ms) ? std::string()
                                            : " (rest budget " + fmt("%.0f", row.rest_budget_ms) + " ms, of which " +
                                                  fmt("%.0f", row.settle_ms) + " ms the velocity loops' settling)") +
            ": " +
            (row.stopped ? "stopped (" + row.stop_source + ")" : std::string("did not stop"));
  if (row.restarts > 0) row.did += "; " + std::string(f.target) + " restarted";
  if (row.resets > 0) row.did += "; " + std::to_string(row.resets) + " reset(s)";
  row.did += "; " + std::to_string(row.figure_ends) + " figure ends, " + std::to_string(row.practices) +
             " practices stored";
  if (row.figure_losses > 0)
    row.did += ", " + std::to_string(row.figure_losses) + " figure end(s) stored as not scored, not counted lost (" +
               row.loss_reasons + ")";
  if (row.recording_files > 1) row.did += "; the recording is " + std::to_string(row.recording_files) + " files";
  if (row.samples_not_recorded > 0)
    row.did += "; " + std::to_string(row.samples_not_recorded) +
               " sample(s) stamped while no recorder ran (from the kill to the restarted recorder's first sample), "
               "not counted lost";
  if (!ended_ok) row.did += "; lesson did not end (" + sup.stop_reason() + ", status " + std::to_string(rc) + ")";
  matrix_log << f.name << ": " << row.did << "\n";
  return row;
}

std::string csv_number(double v, const char* f) { return std::isnan(v) ? "-" : fmt(f, v); }

int faults(const FaultsOptions& fo) {
  if (fo.list) {
    for (const FaultSpec& f : kFaults) std::printf("%-20s %s\n", f.name, f.expected);
    return 0;
  }
  std::vector<const FaultSpec*> chosen;
  for (const FaultSpec& f : kFaults)
    if (fo.only.empty() || std::find(fo.only.begin(), fo.only.end(), f.name) != fo.only.end()) chosen.push_back(&f);
  for (const std::string& n : fo.only) {
    bool known = false;
    for (const FaultSpec& f : kFaults) known = known || n == f.name;
    if (!known) {
      std::string all;
      for (const FaultSpec& f : kFaults) all += std::string(all.empty() ? "" : ", ") + f.name;
      throw ConfigError("--only: unknown fault '" + n + "'; known: " + all);
    }
  }
  if (fo.figures < fo.fault_figure + 2 || fo.figures > 50)
    throw ConfigError("--figures " + std::to_string(fo.figures) + ": allowed " + std::to_string(fo.fault_figure + 2) +
                      "..50 (the fault's figure, and one after it to go on)");
  const fs::path top = fs::absolute(fo.out).lexically_normal();
  fs::create_directories(top);
  const Budgets budgets = load_budgets(project_root() / "config");
  std::ofstream matrix_log(top / "faults.log");
  std::printf("fault matrix: %zu fault(s), %u figures each (the fault in figure %u at its peak speed), out %s\n",
              chosen.size(), fo.figures, fo.fault_figure, top.c_str());
  std::printf("budgets: rest <= %.0f ms (command deadline) + %.0f ms (servo cycle) + max |v_i| / d_i (d_i from %s) "
              "+ the velocity loops' settling below the rest thresholds (from %s); "
              "|Fi| within 1.25 x IV-A: x [%.1f, %.1f] N, y [%.1f, %.1f] N, phi [%.1f, %.1f] N m; nothing lost\n",
              1e3 * budgets.command_timeout_s, 1e3 * budgets.cycle_s, budgets.decel_source.c_str(),
              budgets.settle_source.c_str(),
              kForceFactor * kFdMin[0], kForceFactor * kFdMax[0], kForceFactor * kFdMin[1], kForceFactor * kFdMax[1],
              kForceFactor * kFdMin[2], kForceFactor * kFdMax[2]);
  std::fflush(stdout);
  std::vector<Row> rows;
  for (const FaultSpec* f : chosen) {
    const auto t0 = std::chrono::steady_clock::now();
    std::printf("[faults] %s: %s ...\n", f->name, f->expected);
    std::fflush(stdout);
    Row r;
    try {
      r = run_fault(*f, fo, budgets, top, matrix_log);
    } catch (const std::exception& e) {  // one fault's set-up error: its row says so, the others run
      r = Row{};
      r.fault = f->name;
      r.failures.push_back(std::string("error: ") + e.what());
      r.did = std::string("not run: ") + e.what();
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[faults] %s: %s in %.0f s: %s\n", f->name, r.failures.empty() ? "within budget" : "OVER BUDGET",
                took, r.did.c_str());
    std::fflush(stdout);
    rows.push_back(std::move(r));
    std::this_thread::sleep_for(std::chrono::seconds(1));  // the ports and shared memory freed
  }

  std::ofstream csv(top / "faults.csv");
  csv << "fault,t_fault_s,rest_ms,peak_fi_n,stop_reason,resumed,practices_lost,samples_lost\n";
  for (const Row& r : rows)
    csv << r.fault << ',' << csv_number(r.t_fault_s, "%.3f") << ',' << csv_number(r.rest_ms, "%.0f") << ','
        << fmt("%.1f", r.peak_fi_n) << ',' << r.stop_reason << ',' << r.resumed << ','
        << (r.practices_lost < 0 ? std::string("-") : std::to_string(r.practices_lost)) << ','
        << (r.samples_lost < 0 ? std::string("-") : std::to_string(r.samples_lost)) << '\n';
  csv.close();

  std::ostringstream t;
  t << "| fault | t_fault s | rest ms (budget) | Fi x / y / phi after the fault (N, N m) | stop reason | resumed | "
       "practices lost | samples lost | verdict |\n|---|---|---|---|---|---|---|---|---|\n";
  bool all_ok = true;
  for (const Row& r : rows) {
    all_ok = all_ok && r.failures.empty();
    std::string verdict = r.failures.empty() ? "within budget" : "OVER:";
    for (const auto& x : r.failures) verdict += " " + x + ";";
    t << "| " << r.fault << " | " << csv_number(r.t_fault_s, "%.2f") << " | "
      << (std::isnan(r.rest_ms) ? std::string(r.stopped ? "no rest" : "- (no stop)") : fmt("%.0f", r.rest_ms))
      << " (" << csv_number(r.rest_budget_ms, "%.0f") << ") | " << fmt("%.1f", r.fi_min[0]) << ".."
      << fmt("%.1f", r.fi_max[0]) << " / " << fmt("%.1f", r.fi_min[1]) << ".." << fmt("%.1f", r.fi_max[1]) << " / "
      << fmt("%.1f", r.fi_min[2]) << ".." << fmt("%.1f", r.fi_max[2]) << " | " << r.stop_reason << " | " << r.resumed
      << " | " << (r.practices_lost < 0 ? std::string("-") : std::to_string(r.practices_lost)) << " | "
      << (r.samples_lost < 0 ? std::string("-") : std::to_string(r.samples_lost)) << " | " << verdict << " |\n";
  }
  t << "\nWhat the robot did:\n\n";
  for (const Row& r : rows) t << "- " << r.fault << ": " << r.did << (r.note.empty() ? "" : " (" + r.note + ")") << "\n";
  std::ofstream md(top / "faults.md");
  md << t.str();
  std::printf("\n%s\n", t.str().c_str());
  std::printf("faults.csv: %s\n", (top / "faults.csv").c_str());
  std::printf("%s\n", all_ok ? "every fault within its budget" : "some faults are over their budget (see above)");
  return all_ok ? 0 : 1;
}

}  // namespace

int run_faults(int argc, char** argv) {
  CLI::App app{"dtr-launch faults: the fault matrix of the whole robot, each fault injected at peak speed "
               "in its own short simulated lesson; writes DIR/faults.csv, exit 0 when every row is within "
               "its budget (docs/fault-matrix.md)",
               "dtr-launch faults"};
  FaultsOptions o;
  std::string only;
  app.add_option("--only", only, "Comma-separated fault names (default: all; --list shows them)");
  app.add_option("--out", o.out, "Output folder: faults.csv, faults.md, one run folder per fault")
      ->capture_default_str();
  app.add_option("--figures", o.figures, "Figures of each fault's lesson")->capture_default_str();
  app.add_option("--fault-figure", o.fault_figure, "figure_index the fault hits (0 = the first)")
      ->capture_default_str();
  app.add_option("--student", o.student, "Simulated student (a new one per fault)")->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
  app.add_option("--port-offset", o.port_offset, "Added to the emulated devices' ports")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the simulation")->capture_default_str();
  app.add_option("--tempo", o.tempo, "Bars per minute")->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "Give up on one fault's lesson after S seconds")->capture_default_str();
  app.add_option("--settle", o.settle_s, "A restarted process is up this long after its start")
      ->capture_default_str();
  app.add_option("--restart-policy", o.restart_policy,
                 "robot: the restart policies of deploy/robot.yaml; sim: deploy/sim-lesson.yaml's")
      ->check(CLI::IsMember({"robot", "sim"}))
      ->capture_default_str();
  app.add_flag("--verbose", o.verbose, "Show every process's output");
  app.add_flag("!--no-realtime", o.realtime, "Do not use SCHED_FIFO");
  app.add_flag("--list", o.list, "List the faults and what the robot should do");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dtr-launch faults: error: %s (see --help)\n", e.what());
    return 2;
  }
  std::stringstream ss(only);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) o.only.push_back(item);
  try {
    return faults(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr-launch faults: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace dtr::launch
