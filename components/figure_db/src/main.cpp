// dtr-figure-db: generates the Waltz figure database (config/figures/*.csv) from the step
// geometry (config/figures/geometry.yaml) and checks committed data against it.
//   dtr-figure-db generate [--config GEOMETRY.yaml] [--out DIR]
//   dtr-figure-db check    [--config GEOMETRY.yaml] [--dir DIR]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "dtr/common/cli.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/config_helpers.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/figure_db/figure_generator.hpp"
#include "dtr/figure_db/profile_limits.hpp"

namespace {

using namespace dtr::figure_db;

AxisVector check_scale(const FigureGeometry& g) {
  AxisVector k{};
  k.fill(1.0);
  k[0] = k[1] = k[3] = g.check_scale;  // step length (x, y) and height (q1)
  return k;
}

void print_summary(const FigureDatabase& db, const dtr::RobotModel& model, double duration) {
  const ProfileLimits lim(model);
  AxisVector ones{};
  ones.fill(1.0);
  std::printf("%-9s %8s %8s %9s %10s %11s %10s %10s %9s\n", "figure", "dx_m", "dy_m",
              "dphi_deg", "v_max_m/s", "a_max_m/s2", "wheel_rad/s", "wheel_r/s2", "q1_max_m");
  for (const FigureProfile& p : db.figures()) {
    const auto pk = lim.peaks(p, duration, ones);
    double vmax = 0.0, amax = 0.0;
    for (const FigureSample& s : p.samples()) {
      vmax = std::max(vmax, std::hypot(s.velocity[0], s.velocity[1]));
      amax = std::max(amax, std::hypot(s.acceleration[0], s.acceleration[1]));
    }
    const double wv =
        std::max({pk.drive_velocity[0], pk.drive_velocity[1], pk.drive_velocity[2]});
    const double wa = std::max(
        {pk.drive_acceleration[0], pk.drive_acceleration[1], pk.drive_acceleration[2]});
    const auto& end = p.samples().back().position;
    std::printf("%-9s %8.3f %8.3f %9.2f %10.3f %11.3f %10.3f %10.3f %9.4f\n",
                figure_short_name(p.figure()), end[0], end[1], end[2] * 180.0 / M_PI, vmax,
                amax, wv, wa, pk.position_max[3]);
  }
}

// Number of differences (printed) between the generated and the stored database.
int compare(const FigureDatabase& want, const FigureDatabase& have, const std::string& dir) {
  int bad = 0;
  auto close = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
  };
  if (!close(want.reference_tempo_bars_per_min(), have.reference_tempo_bars_per_min())) {
    std::fprintf(stderr, "dtr-figure-db: %s: reference tempo differs\n", dir.c_str());
    ++bad;
  }
  for (const auto f : kAllFigures) {
    const FigureProfile& a = want.figure(f);
    const FigureProfile& b = have.figure(f);
    const std::string file = dir + "/" + figure_short_name(f) + ".csv";
    if (a.samples().size() != b.samples().size() || !close(a.duration_s(), b.duration_s()) ||
        a.beats() != b.beats() || !close(a.direction_change_u(), b.direction_change_u())) {
      std::fprintf(stderr, "dtr-figure-db: %s: metadata differs from the geometry\n",
                   file.c_str());
      ++bad;
      continue;
    }
    for (std::size_t i = 0; i < a.samples().size(); ++i) {
      const FigureSample& x = a.samples()[i];
      const FigureSample& y = b.samples()[i];
      bool same = true;
      for (std::size_t j = 0; j < kAxes; ++j) {
        same = same && close(x.position[j], y.position[j]) &&
               close(x.velocity[j], y.velocity[j]) && close(x.acceleration[j], y.acceleration[j]);
      }
      if (!same) {
        std::fprintf(stderr, "dtr-figure-db: %s: sample %zu (line %zu) differs from the geometry\n",
                     file.c_str(), i, i + 9);
        ++bad;
        break;
      }
    }
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dtr-figure-db: generate and check the Waltz figure database (config/figures)",
               "dtr-figure-db"};
  app.require_subcommand(1);
  app.fallthrough();
  dtr::CommonOptions common;
  dtr::add_common_options(app, common, "figures/geometry.yaml");
  std::string out_dir;
  CLI::App* gen = app.add_subcommand(
      "generate", "Generate the six figures from the geometry (--config) into --out");
  gen->add_option("--out", out_dir, "Output directory (default: the geometry file's directory)");
  std::string check_dir;
  CLI::App* chk = app.add_subcommand(
      "check", "Regenerate in memory and compare with the stored figures; check the limits");
  chk->add_option("--dir", check_dir, "Directory of the stored figures (default: the geometry "
                                      "file's directory)");
  if (const int rc = dtr::parse_command_line(app, argc, argv, common); rc >= 0) return rc;

  try {
    const FigureGeometry g = FigureGeometry::load_file(common.config);
    const dtr::RobotModel model = dtr::RobotModel::load(g.check_urdf);
    const FigureDatabase db = FigureGenerator(g).generate();
    const std::string limits =
        ProfileLimits(model).check(db, g.duration_s(), check_scale(g), g.check_fraction);
    if (!limits.empty()) {
      std::fprintf(stderr, "dtr-figure-db: error: %s (k_s %.3g, check.fraction in %s)\n",
                   limits.c_str(), g.check_scale, common.config.c_str());
      return 1;
    }
    if (gen->parsed()) {
      const std::string dir = out_dir.empty() ? dtr::directory_of(common.config) : out_dir;
      const auto slash = common.config.find_last_of('/');
      const std::string note =
          "(generated by `dtr-figure-db generate` from " +
          (slash == std::string::npos ? common.config : common.config.substr(slash + 1)) +
          "; do not edit)";
      db.write_directory(dir, note);
      print_summary(db, model, g.duration_s());
      std::printf("wrote 6 figures to %s (%.4g s each at %.4g bars/min, %u samples)\n",
                  dir.c_str(), g.duration_s(), g.reference_tempo_bars_per_min, g.samples);
      return 0;
    }
    const std::string dir = check_dir.empty() ? dtr::directory_of(common.config) : check_dir;
    const FigureDatabase stored = FigureDatabase::load_directory(dir);
    const int bad = compare(db, stored, dir);
    if (bad != 0) {
      std::fprintf(stderr,
                   "dtr-figure-db: error: %d figure file(s) in %s differ from %s; run "
                   "`dtr-figure-db generate`\n",
                   bad, dir.c_str(), common.config.c_str());
      return 1;
    }
    print_summary(stored, model, g.duration_s());
    std::printf("ok: the 6 figures in %s match %s and respect the limits\n", dir.c_str(),
                common.config.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr-figure-db: error: %s\n", e.what());
    return 1;
  }
}
