// `dtr-launch lesson`: the simulated lesson of the README. Writes the lesson plan, starts the
// deployment deploy/sim-lesson.yaml (every executable its own process, DDS on loopback),
// shows a progress line, records the lesson's topics as CSV (and MCAP through dtr-record
// when it exists), stops everything when the lesson ends, copies the student's files,
// writes the report (tools/report/make_report.py) and prints `run folder: DIR` last.
#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "dtr/common/cli.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/launch/deployment.hpp"
#include "dtr/launch/run_command.hpp"
#include "dtr/launch/supervisor.hpp"
#include "lesson.hpp"
#include "lesson_observer.hpp"
#include "lesson_setup.hpp"
#include "netns_boards.hpp"

namespace fs = std::filesystem;

namespace dtr::launch {
namespace {

int lesson(const LessonOptions& o) {
  const LessonPaths paths = prepare_lesson(o);
  const fs::path& root = paths.root;
  const fs::path& out = paths.out;
  const fs::path& students = paths.students;
  const fs::path& scenario = paths.scenario;
  std::map<std::string, std::string> vars = lesson_variables(o, paths);
  const fs::path deploy = paths.deploy;
  std::unique_ptr<NetnsBoards> boards;
  if (o.boards == "netns") boards = make_netns_boards(o.deploy, o.cut_links, o.domain, root, paths.bin, out, vars);
  else if (!o.cut_links.empty()) throw ConfigError("--cut-link needs --boards netns");
  Deployment d = boards ? boards->deployment() : Deployment::load_file(deploy.string(), vars);
  if (o.port_offset != 0 && !boards) use_own_calibration_port(d, paths, 49151 + o.port_offset);
  if (o.foxglove && !boards && !d.processes.empty()) {
    // The live view: one more process like the recorder (a DDS participant at the
    // recorder's priority; its death does not end the lesson).
    ProcessSpec p;
    p.board = d.processes.front().board;
    p.name = "foxglove";
    p.command = (paths.bin / "dtr-foxglove").string();
    p.args = {"--domain", vars["DOMAIN"], "--qos", vars["QOS"], "--security", vars["SECURITY"], "--port", std::to_string(o.foxglove_port)};
    p.env = d.processes.front().env;
    p.required = false;
    p.stop_timeout_s = 5;
    p.realtime_priority = 20;
    d.processes.insert(d.processes.begin(), std::move(p));
  }

  std::ofstream log(out / "logs" / "lesson.log");
  Terminal term(log);
  if (o.foxglove) {
    term.line("live view: Foxglove -> Open connection -> Foxglove WebSocket ws://127.0.0.1:" +
                  std::to_string(o.foxglove_port) + " (layout: tools/foxglove-layout.json)\n",
              true);
  }
  const double lesson_s = (o.figures + 1) * 3.0 * 60.0 / (3.0 * o.tempo);  // one bar per figure + count-in
  const double timeout = o.timeout_s > 0.0 ? o.timeout_s : 2.0 * lesson_s + 120.0;
  term.line("lesson: " + std::to_string(o.figures) + " figures (~" + mmss(lesson_s) + " of dancing), student " +
                o.student + " (" + o.mode + "), run folder " + out.string() + "\n",
            true);

  // Real time: the lesson's processes have deadlines of 5-100 ms. With SCHED_FIFO (root or
  // RLIMIT_RTPRIO) a busy machine (a compiler on every core) does not stall them; the
  // launcher's own DDS participant too (an ordinary-priority participant holding a shared-
  // memory port would make the real-time ones wait: priority inversion).
  if (o.realtime) {
    sched_param sp{};
    sp.sched_priority = 20;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      term.line("real-time scheduling: SCHED_FIFO (the processes get their deployment priorities)\n", true);
    } else {
      term.line("real-time scheduling not allowed (SCHED_FIFO needs root or RLIMIT_RTPRIO): normal "
                "scheduling, the lesson needs an otherwise idle machine\n", true);
      for (auto& p : d.processes) p.realtime_priority = 0;
    }
  } else {
    for (auto& p : d.processes) p.realtime_priority = 0;
  }

  DdsOptions dds;
  dds.domain = o.domain;
  dds.qos_file = boards ? boards->operator_qos() : vars["QOS"];
  dds.name = identity::kLauncher;
  dds.security = vars["SECURITY"];
  LessonObserver observer(dds, (out / "data").string(), o.figures);
  observer.start();

  SupervisorOptions so;
  so.color = false;
  Supervisor sup(d, so);
  std::atomic<double> admittance_started_at{-1.0};
  const auto t_start = std::chrono::steady_clock::now();
  sup.set_writer([&](bool, const std::string& text) {
    const bool own = text.rfind("[launch]", 0) == 0;
    if (boards) boards->on_output(text);
    if ((own || boards) && text.find("started admittance") != std::string::npos)
      admittance_started_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    term.line(text, own || o.verbose);
  });
  Supervisor::install_signal_handlers(&sup);

  std::atomic<bool> done{false};
  std::atomic<bool> ended_ok{false};
  std::thread watcher([&] {
    const auto t0 = std::chrono::steady_clock::now();
    std::string last;
    double lesson_end_at = -1.0;
    double result_since = -1.0;  // when the lesson's last feedback arrived
    constexpr double kShowResultS = 2.0;
    bool first_reset_done = false;
    unsigned stops_seen = 0;
    double reset_due = -1.0;
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const LessonProgress p = observer.progress();
      // The simulated teacher: a reset once everything is up (start-up leaves stops behind:
      // the F/T before the first joint state...), and after each stop of the robot.
      if (o.operator_reset_s > 0.0) {
        const double up = admittance_started_at.load();
        if (!first_reset_done && up > 0.0 && el - up > 1.5) {
          observer.reset("operator (dtr-launch lesson: everything is up)");
          first_reset_done = true;
          stops_seen = p.stops;
        } else if (first_reset_done && p.stops > stops_seen) {
          stops_seen = p.stops;
          reset_due = el + o.operator_reset_s;
        }
        if (reset_due > 0.0 && el >= reset_due && (!boards || boards->operator_may_reset())) {
          observer.reset("operator (dtr-launch lesson: after a stop)");
          term.line("[launch] the simulated teacher reset a stop: " + p.last_stop + "\n", true);
          reset_due = -1.0;
        }
      }
      char cps[32];
      std::snprintf(cps, sizeof cps, "%+.1f", p.cps);
      const unsigned k = std::min(p.figures_started, o.figures);
      const std::string key = std::to_string(k) + p.colour + std::to_string(p.feedbacks);
      std::string line = "figure " + std::to_string(k) + " of " + std::to_string(o.figures) + " (" + p.figure +
                         ") | CPS " + (p.feedbacks ? std::string(cps) + " " + p.colour : std::string("-")) +
                         " | elapsed " + mmss(el);
      if (p.stops > 0) line += " | stops " + std::to_string(p.stops);
      term.progress(line, key != last);
      last = key;
      if (p.lesson_ended && lesson_end_at < 0.0) lesson_end_at = el;
      // The lesson is over when the controller says so and the coach scored the last figure
      // (or 5 s later at the latest).
      // Then the face shows the session's result (knowledge of results, eq. 11) for a moment,
      // so the video and the last snapshot end on it.
      if (lesson_end_at >= 0.0 && result_since < 0.0 &&
          ((p.last_feedback && p.session_result) || el - lesson_end_at > 5.0)) {
        result_since = el;
      }
      if (result_since >= 0.0 && el - result_since >= kShowResultS) {
        ended_ok = true;
        observer.mark_ending();
        sup.request_stop("the lesson ended");
        return;
      }
      if (el > timeout) {
        sup.request_stop("timeout: the lesson did not end in time");
        return;
      }
    }
  });
  if (boards) boards->start_probe();
  const int rc = sup.run();
  done = true;
  watcher.join();
  observer.stop();
  if (boards) boards->stop_probe();
  term.end_progress();

  const LessonProgress p = observer.progress();
  copy_if_exists(students / (o.student + ".sim.yaml"), out / "students");
  for (const char* f : {"students.db", "students.db-wal", "students.db-shm"})
    copy_if_exists(students / f, out / "students");

  {
    // nlohmann::json: the student's name, the stop reason and the paths are escaped, a NaN
    // CPS is null, whatever they hold.
    const auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
    nlohmann::ordered_json j = {
        {"student", o.student}, {"mode", o.mode}, {"figures_planned", o.figures},
        {"figures_started", p.figures_started}, {"figures_scored", p.feedbacks}, {"lesson_ended", ended_ok.load()},
        {"final_cps", number(p.cps)}, {"colour", p.colour}, {"accuracy", number(p.accuracy)},
        {"stops", p.stops}, {"operator_resets", observer.resets()}, {"stop_reason", sup.stop_reason()},
        {"scenario", scenario.string()}, {"students_dir", students.string()}};
    if (boards) boards->add_summary(j);
    j["exit_status"] = rc;
    std::ofstream s(out / "summary.json");
    s << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  }
  char summary[256];
  std::snprintf(summary, sizeof summary,
                "lesson %s: %u of %u figures scored, CPS %+.1f (%s), accuracy %.2f, %u stop request(s)",
                ended_ok ? "finished" : "did not finish", p.feedbacks, o.figures, p.cps, p.colour.c_str(),
                p.accuracy, p.stops);
  term.line(std::string(summary) + "\n", true);
  if (!p.last_stop.empty()) term.line("last stop request: " + p.last_stop + "\n", true);
  if (boards) {
    for (const auto& l : boards->describe_cuts()) term.line(l + "\n", true);
    boards->remove();
  }

  if (o.report) {
    const fs::path script = root / "tools" / "report" / "make_report.py";
    if (fs::exists(script)) {
      const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      // No shell: --out is a user's path and may hold any character (issue 18).
      const CommandResult r = run_command({python, script.string(), "--run", out.string()},
                                          (out / "logs" / "report.log").string());
      if (!r.error.empty()) term.line("report: " + r.error + "\n", true);
      term.line(r.ok() ? "report: " + (out / "report.md").string() + "\n"
                       : "report: failed (see " + (out / "logs" / "report.log").string() + ")\n",
                true);
    } else {
      term.line("report: " + script.string() + " not found\n", true);
    }
  }
  std::fflush(stdout);
  std::fflush(stderr);
  // As the user gave it (SYSTEM.md section 7: the last line is `run folder: DIR`).
  std::printf("run folder: %s\n", o.out.c_str());
  std::fflush(stdout);
  if (!ended_ok) return rc != 0 ? rc : 2;
  return rc;
}

}  // namespace

int run_lesson(int argc, char** argv) {
  CLI::App app{"dtr-launch lesson: a simulated lesson, every executable its own process over DDS "
               "on loopback; leaves a run folder with a report",
               "dtr-launch lesson"};
  dtr::add_version_flag(app);
  LessonOptions o;
  app.add_option("--figures", o.figures, "Length of the lesson in figures")->capture_default_str();
  app.add_option("--out", o.out, "Run folder")->capture_default_str();
  app.add_option("--student", o.student, "Simulated student (config/students/NAME.yaml)")->capture_default_str();
  app.add_option("--mode", o.mode, "Coach mode: pt (adaptive) or constant (non-PT baseline)")
      ->capture_default_str();
  app.add_option("--scenario", o.scenario,
                 "Scenario file (default config/scenarios/lesson.yaml: the stop test of Fig. 7), "
                 "or none");
  app.add_option("--students-dir", o.students_dir,
                 "Where students persist (default run/students/ under the project)");
  app.add_option("--deploy", o.deploy, "Deployment file (default deploy/sim-lesson.yaml)");
  app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
  app.add_option("--port-offset", o.port_offset,
                 "Added to the emulated devices' ports (two lessons on one machine)")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the simulation")->capture_default_str();
  app.add_option("--tempo", o.tempo, "Bars per minute")->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "Give up after S seconds (default: from the length)");
  app.add_option("--set", o.sets, "Override a deployment variable NAME=VALUE");
  app.add_flag("--foxglove", o.foxglove, "Also start dtr-foxglove, the live view for Foxglove (docs/tools.md)");
  app.add_option("--foxglove-port", o.foxglove_port, "Port of dtr-foxglove")->capture_default_str()->check(CLI::Range(1, 65535));
  app.add_flag("--verbose", o.verbose, "Also show every process's output (always in logs/lesson.log)");
  app.add_flag("!--no-report", o.report, "Do not write the report");
  app.add_flag("!--no-realtime", o.realtime,
               "Do not use SCHED_FIFO for the launcher and the processes (see docs/sim.md)");
  app.add_option("--boards", o.boards,
                 "none: every process on this machine's loopback; netns: the robot's three boards "
                 "(deploy/sim-robot.yaml) in network namespaces joined by a bridge")
      ->check(CLI::IsMember({"none", "netns"}))
      ->capture_default_str();
  app.add_option("--cut-link", o.cut_links,
                 "With --boards netns: take BOARD's link down T s after the first figure event for D s "
                 "(BOARD@T:D, repeatable)");
  app.add_flag("--secure", o.secure,
               "DDS Security: make a PKI in OUT/security (scripts/make-pki.sh) and run every "
               "process with --security (docs/security.md)");
  app.add_option("--operator-reset", o.operator_reset_s,
                 "The simulated teacher resets a stop of the robot this many seconds after it "
                 "(and once when everything is up); 0 = never")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dtr-launch lesson: error: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    return lesson(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr-launch lesson: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace dtr::launch
