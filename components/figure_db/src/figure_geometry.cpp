#include "dtr/figure_db/figure_geometry.hpp"

#include <cmath>
#include <string>

#include "dtr/common/config.hpp"
#include "dtr/common/config_helpers.hpp"

namespace dtr::figure_db {
FigureGeometry FigureGeometry::load_file(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  FigureGeometry g = from_node(root, directory_of(path));
  root.finish();
  g.validate(path);
  return g;
}

FigureGeometry FigureGeometry::from_node(const ConfigNode& root, const std::string& base_dir) {
  FigureGeometry g;
  g.reference_tempo_bars_per_min = root.get<double>("reference_tempo_bars_per_min");
  g.beats_per_figure = root.get<unsigned>("beats_per_figure");
  g.samples = root.get<unsigned>("samples");
  g.step_length_m = root.get<double>("step_length_m");
  g.side_step_m = root.get<double>("side_step_m");
  g.turn_rad = root.get<double>("turn_rad");
  g.rise_m = root.get<double>("rise_m");
  const ConfigNode timing = root.child("step_beats");
  for (std::size_t k = 0; k < kStepsPerFigure; ++k) {
    const auto v = timing.get_list<double>("step" + std::to_string(k + 1), 2);
    g.step_beats[k] = {v[0], v[1]};
  }
  g.rise_end_beat = root.get<double>("rise_end_beat");
  const auto fall = root.get_list<double>("fall_beats", 2);
  g.fall_beats = {fall[0], fall[1]};
  const ConfigNode check = root.child("check");
  g.check_urdf = resolve_beside(base_dir, check.get<std::string>("urdf"));
  g.check_scale = check.get<double>("scale");
  g.check_fraction = check.get<double>("fraction");
  const ConfigNode figs = root.child("figures");
  for (const msg::Figure f : kAllFigures) {
    const ConfigNode one = figs.child(figure_short_name(f));
    for (std::size_t k = 0; k < kStepsPerFigure; ++k) {
      const auto v = one.get_list<double>("step" + std::to_string(k + 1), 3);
      g.figures[figure_index(f)].steps[k] = {v[0], v[1], v[2]};
    }
  }
  return g;
}

void FigureGeometry::validate(const std::string& source) const {
  const ConfigValidator c(source);
  c.in_range("reference_tempo_bars_per_min", reference_tempo_bars_per_min, 10.0, 80.0);
  c.in_range("beats_per_figure", beats_per_figure, 3, 12);
  c.require(beats_per_figure % 3 == 0, "beats_per_figure", std::to_string(beats_per_figure),
            "a multiple of 3 (whole bars of 3/4)");
  c.in_range("samples", samples, 11, 20001);
  c.in_interval("step_length_m", step_length_m, 0.0, true, 1.0, false);
  c.in_interval("side_step_m", side_step_m, 0.0, true, 1.0, false);
  c.in_range("turn_rad", turn_rad, 0.0, 1.5707963267948966);
  c.in_interval("rise_m", rise_m, 0.0, true, 0.1, false);
  const double end = static_cast<double>(beats_per_figure);
  for (std::size_t k = 0; k < kStepsPerFigure; ++k) {
    const std::string key = "step_beats.step" + std::to_string(k + 1);
    c.in_range(key + "[0]", step_beats[k][0], 0.0, end);
    c.in_range(key + "[1]", step_beats[k][1], 0.0, end);
    c.require(step_beats[k][1] - step_beats[k][0] >= 0.25, key,
              std::to_string(step_beats[k][0]) + ".." + std::to_string(step_beats[k][1]),
              "end at least 0.25 beat after start");
  }
  c.require(step_beats[0][0] == 0.0, "step_beats.step1[0]", std::to_string(step_beats[0][0]),
            "0 (the figure starts with its first step)");
  c.require(step_beats[kStepsPerFigure - 1][1] == end, "step_beats.step3[1]",
            std::to_string(step_beats[kStepsPerFigure - 1][1]),
            "beats_per_figure (the figure ends with its last step)");
  c.require(step_beats[1][0] < step_beats[0][1], "step_beats.step2[0]",
            std::to_string(step_beats[1][0]),
            "before the end of step 1 (the change of direction is in their overlap)");
  c.in_range("rise_end_beat", rise_end_beat, 0.0, end);
  c.in_range("fall_beats[0]", fall_beats[0], rise_end_beat, end);
  c.in_range("fall_beats[1]", fall_beats[1], fall_beats[0] + 0.25, end);
  c.require(fall_beats[1] == end, "fall_beats[1]", std::to_string(fall_beats[1]),
            "beats_per_figure (the figure ends down, at rest)");
  c.in_range("check.scale", check_scale, 1.0, 2.0);
  c.in_interval("check.fraction", check_fraction, 0.0, true, 1.0, false);
  for (const msg::Figure f : kAllFigures) {
    for (std::size_t k = 0; k < kStepsPerFigure; ++k) {
      const std::string key =
          std::string("figures.") + figure_short_name(f) + ".step" + std::to_string(k + 1);
      for (std::size_t a = 0; a < 3; ++a) {
        c.in_range(key + "[" + std::to_string(a) + "]", figures[figure_index(f)].steps[k][a],
                   -3.0, 3.0);
      }
    }
  }
}

}  // namespace dtr::figure_db
