// dtr-coach: the PT coach. Subcommands:
//   run       the DDS node (one student per session)
//   score     offline scorer: figure,error CSV -> the coach's decisions as CSV
//   students  list / export / check the student database, set baseline gains
//   zones     zone widths and limits against the practice count (paper Fig. 4(b))
//   simulate  CPS of simulated learners (paper Fig. 5)
#include <CLI/CLI.hpp>

#include "coach_commands.hpp"
#include "coach_run.hpp"
#include "dtr/common/cli.hpp"

int main(int argc, char** argv) {
  using namespace dtr::coach;
  CLI::App app{"dtr-coach: progressive-teaching coach of the dance teaching robot", "dtr-coach"};
  app.require_subcommand(1);
  app.fallthrough();  // --config etc. may follow the subcommand
  dtr::CommonOptions common;
  dtr::add_common_options(app, common, "coach.yaml");
  std::string mode;
  std::string db = cli::default_db_path();

  CLI::App* run = app.add_subcommand("run", "Coach one student over DDS until SIGINT/SIGTERM");
  RunOptions run_opts;
  run->add_option("--student", run_opts.student, "Student name (created on first use)")
      ->required();
  run->add_option("--mode", mode, "pt (adaptive gains) or constant (non-PT baseline)")
      ->check(CLI::IsMember({"pt", "constant"}));
  run->add_option("--db", db, "Student database (SQLite)")->capture_default_str();

  CLI::App* score = app.add_subcommand(
      "score", "Score a CSV of figures offline (header figure,error; error in cm/s)");
  cli::ScoreOptions score_opts;
  score->add_option("--errors", score_opts.errors_csv, "CSV file with header figure,error")
      ->required();
  score->add_option("--mode", mode, "pt (adaptive gains) or constant (non-PT baseline)")
      ->check(CLI::IsMember({"pt", "constant"}));

  CLI::App* students = app.add_subcommand("students", "List the students and their progress");
  cli::StudentsOptions st_opts;
  students->add_option("--db", db, "Student database (SQLite)")->capture_default_str();
  students->add_option("--export", st_opts.export_csv, "Write the list as CSV to this file");
  students->add_flag("--check", st_opts.check,
                     "Run PRAGMA integrity_check and the consistency checks");
  auto* sb = students->add_option("--set-baseline", st_opts.set_baseline,
                                  "Set the constant (non-PT) gains of this student");
  students->add_option("--kd", st_opts.kd, "Baseline Kd x,y,phi")->delimiter(',')->needs(sb);
  students->add_option("--kf", st_opts.kf, "Baseline Kf in [0, 1]")->needs(sb);

  CLI::App* zones = app.add_subcommand("zones", "Zone limits against practice count (Fig. 4b)");
  cli::ZonesOptions z_opts;
  zones->add_option("--max-n", z_opts.max_n, "Largest practice count")->capture_default_str();
  zones->add_option("--out", z_opts.out, "CSV file (default: stdout)");

  CLI::App* sim = app.add_subcommand("simulate", "CPS of simulated learners (Fig. 5)");
  cli::SimulateOptions s_opts;
  s_opts.levels = {5.0, 4.5, 4.0, 3.5, 3.0, 2.5};
  sim->add_option("--practices", s_opts.practices, "Practices per learner")
      ->capture_default_str();
  sim->add_option("--levels", s_opts.levels, "Initial mean errors (cm/s), one learner each")
      ->delimiter(',')
      ->capture_default_str();
  sim->add_option("--learning-rate", s_opts.learning_rate,
                  "eta of the learning law for the learning learners")
      ->capture_default_str();
  sim->add_option("--noise", s_opts.noise, "sigma of the log-normal error spread")
      ->capture_default_str();
  sim->add_option("--seed", s_opts.seed, "Seed of the first learner")->capture_default_str();
  sim->add_option("--figures", s_opts.figures,
                  "Figure types the learner cycles through (1: n = practice - 1)")
      ->capture_default_str();
  sim->add_option("--out", s_opts.out, "CSV file (default: stdout)");

  if (const int rc = dtr::parse_command_line(app, argc, argv, common); rc >= 0) return rc;

  if (run->parsed()) {
    run_opts.config = common.config;
    run_opts.mode = mode;
    run_opts.db = db;
    run_opts.domain = common.domain;
    run_opts.qos = common.qos;
    run_opts.security = common.security;
    return run_coach_node(run_opts);
  }
  if (score->parsed()) {
    score_opts.config = common.config;
    score_opts.mode = mode;
    return cli::score(score_opts);
  }
  if (students->parsed()) {
    st_opts.config = common.config;
    st_opts.db = db;
    return cli::students(st_opts);
  }
  if (zones->parsed()) {
    z_opts.config = common.config;
    return cli::zones(z_opts);
  }
  s_opts.config = common.config;
  return cli::simulate(s_opts);
}
