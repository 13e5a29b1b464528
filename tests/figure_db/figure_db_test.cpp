// The figure database (config/figures): every figure starts and ends at rest, respects the
// velocity and acceleration limits, and its rise & fall (q1) starts at the change of
// direction; the committed data is what the generator makes from geometry.yaml; the loader
// is strict.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dtr/figure_db/figure_generator.hpp"
#include "dtr/figure_db/min_jerk.hpp"
#include "dtr/figure_db/profile_limits.hpp"
#include "test_support.hpp"

namespace dtr::figure_db {
namespace {

class FigureDb : public ::testing::Test {
 protected:
  FigureDb()
      : model(RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf")),
        db(FigureDatabase::load_directory(std::string(DTR_CONFIG_DIR) + "/figures")),
        geometry(FigureGeometry::load_file(std::string(DTR_CONFIG_DIR) + "/figures/geometry.yaml")) {}
  RobotModel model;
  FigureDatabase db;
  FigureGeometry geometry;
};

TEST_F(FigureDb, SixFiguresAtTheSlowWaltzTempo) {
  EXPECT_EQ(db.reference_tempo_bars_per_min(), 30.0);
  for (const msg::Figure f : kAllFigures) {
    const FigureProfile& p = db.figure(f);
    EXPECT_EQ(p.figure(), f);
    EXPECT_EQ(p.beats(), 3u);
    EXPECT_DOUBLE_EQ(p.duration_s(), 2.0);  // one bar of 3/4 at 30 bars/min
    EXPECT_GE(p.samples().size(), 100u);
  }
}

TEST_F(FigureDb, EveryFigureStartsAndEndsAtRest) {
  for (const FigureProfile& p : db.figures()) {
    const FigureSample& a = p.samples().front();
    const FigureSample& b = p.samples().back();
    for (std::size_t j = 0; j < kAxes; ++j) {
      EXPECT_EQ(a.velocity[j], 0.0) << figure_short_name(p.figure()) << " axis " << j;
      EXPECT_EQ(a.acceleration[j], 0.0);
      EXPECT_EQ(b.velocity[j], 0.0);
      EXPECT_EQ(b.acceleration[j], 0.0);
      EXPECT_EQ(a.position[j], 0.0);
    }
    EXPECT_EQ(b.position[3], 0.0) << "q1 ends down";
    // And nearly at rest around the ends (smooth, not a jump at the second sample).
    const FigureSample& a1 = p.samples()[1];
    EXPECT_LT(std::hypot(a1.velocity[0], a1.velocity[1]), 0.01);
  }
}

TEST_F(FigureDb, EveryFigureRespectsTheDriveLimits) {
  const ProfileLimits lim(model);
  AxisVector ones{};
  ones.fill(1.0);
  for (const FigureProfile& p : db.figures()) {
    EXPECT_EQ(lim.check(p, p.duration_s(), ones, 1.0), "");
    // The generator's own margin: the largest student scale under 80 % of the limits.
    AxisVector k = ones;
    k[0] = k[1] = k[3] = geometry.check_scale;
    EXPECT_EQ(lim.check(p, p.duration_s(), k, geometry.check_fraction), "");
    // Independent check from the stored positions: finite differences of the pose agree
    // with the stored velocities (world frame) and stay within the wheel speed limit.
    const auto& s = p.samples();
    const double h = p.duration_s() / static_cast<double>(s.size() - 1);
    for (std::size_t i = 1; i + 1 < s.size(); ++i) {
      const double vxw = (s[i + 1].position[0] - s[i - 1].position[0]) / (2 * h);
      const double vyw = (s[i + 1].position[1] - s[i - 1].position[1]) / (2 * h);
      const double phi = s[i].position[2];
      const double vbx = std::cos(phi) * vxw + std::sin(phi) * vyw;
      const double vby = -std::sin(phi) * vxw + std::cos(phi) * vyw;
      EXPECT_NEAR(vbx, s[i].velocity[0], 2e-3);
      EXPECT_NEAR(vby, s[i].velocity[1], 2e-3);
      const double vq1 = (s[i + 1].position[3] - s[i - 1].position[3]) / (2 * h);
      EXPECT_NEAR(vq1, s[i].velocity[3], 1e-3);
      const Eigen::Vector3d w = model.base_to_wheels() *
                                Eigen::Vector3d(s[i].velocity[0], s[i].velocity[1], s[i].velocity[2]);
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(w(j)), model.limits()[static_cast<std::size_t>(j)].max_velocity);
      }
      EXPECT_LE(std::abs(s[i].velocity[3]), model.limits()[kQ1].max_velocity);
      EXPECT_LE(std::abs(s[i].acceleration[3]), model.limits()[kQ1].max_acceleration);
      EXPECT_LE(s[i].position[3], model.limits()[kQ1].upper);
      EXPECT_GE(s[i].position[3], 0.0);
    }
  }
}

// The change of direction from the stored poses: where the planar velocity (finite
// differences of x, y) crosses the bisector between the directions of the first and the
// second step of the geometry.
double direction_change_from_positions(const FigureProfile& p, const FigureGeometry& g,
                                       double& rise_start) {
  const auto& s = p.samples();
  const std::size_t n = s.size();
  const double h = p.duration_s() / static_cast<double>(n - 1);
  auto vel = [&](std::size_t i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 >= n ? n - 1 : i + 1;
    return Eigen::Vector2d((s[b].position[0] - s[a].position[0]) / ((b - a) * h),
                           (s[b].position[1] - s[a].position[1]) / ((b - a) * h));
  };
  const auto& steps = g.figures[figure_index(p.figure())].steps;
  const Eigen::Vector2d d1 =
      Eigen::Vector2d(steps[0][0] * g.step_length_m, steps[0][1] * g.side_step_m).normalized();
  const Eigen::Vector2d d2 =
      Eigen::Vector2d(steps[1][0] * g.step_length_m, steps[1][1] * g.side_step_m).normalized();
  // The first step moves along d1.
  EXPECT_GT(vel(n / 10).normalized().dot(d1), 0.999) << figure_short_name(p.figure());
  const Eigen::Vector2d diff = d1 - d2;
  double t_change = -1.0;
  for (std::size_t i = n / 10; i < n * 6 / 10; ++i) {
    if (vel(i).dot(diff) > 0.0 && vel(i + 1).dot(diff) <= 0.0) {
      const double f0 = vel(i).dot(diff), f1 = vel(i + 1).dot(diff);
      t_change = (static_cast<double>(i) + f0 / (f0 - f1)) * h;
      break;
    }
  }
  rise_start = -1.0;
  for (std::size_t i = 1; i < n; ++i) {
    if (s[i].position[3] > 1e-7) {
      rise_start = static_cast<double>(i - 1) * h;
      break;
    }
  }
  return t_change;
}

TEST_F(FigureDb, RiseAndFallStartsAtTheChangeOfDirection) {
  for (const FigureProfile& p : db.figures()) {
    const std::string name = figure_short_name(p.figure());
    double rise = 0.0;
    const double change = direction_change_from_positions(p, geometry, rise);
    ASSERT_GT(change, 0.0) << name << ": no change of direction found";
    const double h = p.duration_s() / static_cast<double>(p.samples().size() - 1);
    // Within two samples (10 ms each) of each other, and the stored phase agrees.
    EXPECT_NEAR(rise, change, 2.0 * h) << name;
    EXPECT_NEAR(p.direction_change_u() * p.duration_s(), change, 2.0 * h) << name;
    // Down (and still) before, up during the middle, down again at the end.
    for (const FigureSample& s : p.samples()) {
      if (s.u * p.duration_s() < change - h) {
        EXPECT_EQ(s.velocity[3], 0.0) << name << " rises before the change of direction";
      }
    }
    const FigureSample& mid = p.samples()[p.samples().size() * 2 / 3];
    EXPECT_NEAR(mid.position[3], geometry.rise_m, 1e-9) << name << " is up on beat 3";
    // The rise starts in the first half of the bar's second beat at the latest ("end of 1").
    EXPECT_GT(change, 0.8 * p.duration_s() / 3.0) << name;
    EXPECT_LT(change, 1.6 * p.duration_s() / 3.0) << name;
  }
}

TEST_F(FigureDb, CommittedDataIsWhatTheGeneratorMakes) {
  const FigureDatabase fresh = FigureGenerator(geometry).generate();
  for (const msg::Figure f : kAllFigures) {
    const auto& a = fresh.figure(f).samples();
    const auto& b = db.figure(f).samples();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (std::size_t j = 0; j < kAxes; ++j) {
        ASSERT_NEAR(a[i].position[j], b[i].position[j], 1e-12) << figure_short_name(f);
        ASSERT_NEAR(a[i].velocity[j], b[i].velocity[j], 1e-12);
        ASSERT_NEAR(a[i].acceleration[j], b[i].acceleration[j], 1e-12);
      }
    }
  }
}

TEST_F(FigureDb, FiguresMoveTheWayTheirNamesSay) {
  auto end = [&](msg::Figure f) { return db.figure(f).samples().back().position; };
  EXPECT_GT(end(msg::FIG_FORWARD)[0], 0.2);
  EXPECT_LT(end(msg::FIG_BACKWARD)[0], -0.2);
  EXPECT_GT(end(msg::FIG_CCLF)[0], 0.2);
  EXPECT_GT(end(msg::FIG_CCRF)[0], 0.2);
  EXPECT_LT(end(msg::FIG_CCLB)[0], -0.2);
  EXPECT_LT(end(msg::FIG_CCRB)[0], -0.2);
  // Forward and backward halves of the box return to the start.
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(end(msg::FIG_FORWARD)[j] + end(msg::FIG_BACKWARD)[j], 0.0, 1e-12);
  }
  EXPECT_LT(end(msg::FIG_CCLF)[1], 0.0);  // LF forward: side step to the right
  EXPECT_GT(end(msg::FIG_CCRF)[1], 0.0);
}

TEST_F(FigureDb, InterpolationIsSmoothBetweenSamples) {
  const FigureProfile& p = db.figure(msg::FIG_CCLF);
  const FigureGenerator gen(geometry);
  const FigureProfile fine = [&] {
    FigureGeometry g = geometry;
    g.samples = 4001;
    return FigureGenerator(g).generate(msg::FIG_CCLF);
  }();
  AxisVector v{}, a{};
  for (int i = 1; i < 4000; i += 7) {
    const FigureSample& ref = fine.samples()[static_cast<std::size_t>(i)];
    p.evaluate(ref.u, v, a);
    for (std::size_t j = 0; j < kAxes; ++j) {
      EXPECT_NEAR(v[j], ref.velocity[j], 2e-4) << "u " << ref.u << " axis " << j;
      EXPECT_NEAR(a[j], ref.acceleration[j], 0.05) << "u " << ref.u << " axis " << j;
    }
  }
  p.evaluate(-1.0, v, a);
  EXPECT_EQ(v[0], 0.0);
  p.evaluate(2.0, v, a);
  EXPECT_EQ(v[0], 0.0);
}

TEST(FigureDbLoader, RejectsBrokenFilesNamingTheLine) {
  const std::string path = std::string(DTR_CONFIG_DIR) + "/figures/forward.csv";
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string good = ss.str();
  double tempo = 0.0;
  EXPECT_NO_THROW(FigureDatabase::parse_csv(good, "f.csv", msg::FIG_FORWARD, tempo));
  // Truncated (last 3 rows gone).
  std::string cut = good;
  for (int k = 0; k < 4; ++k) cut = cut.substr(0, cut.find_last_of('\n', cut.size() - 2) + 1);
  try {
    FigureDatabase::parse_csv(cut, "f.csv", msg::FIG_FORWARD, tempo);
    ADD_FAILURE() << "truncated file accepted";
  } catch (const FigureDatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // A corrupt number on line 20.
  std::string bad = good;
  std::size_t pos = 0;
  for (int l = 1; l < 20; ++l) pos = bad.find('\n', pos) + 1;
  bad.insert(bad.find(',', pos) + 1, "x");
  try {
    FigureDatabase::parse_csv(bad, "f.csv", msg::FIG_FORWARD, tempo);
    ADD_FAILURE() << "corrupt file accepted";
  } catch (const FigureDatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:20:"), std::string::npos) << e.what();
  }
  // The wrong figure for the file name; not a database file at all.
  EXPECT_THROW(FigureDatabase::parse_csv(good, "f.csv", msg::FIG_CCLF, tempo), FigureDatabaseError);
  EXPECT_THROW(FigureDatabase::parse_csv("hello\n", "f.csv", msg::FIG_FORWARD, tempo),
               FigureDatabaseError);
}

TEST(FigureGenerator, RefusesAFigureWithoutAChangeOfDirection) {
  FigureGeometry g = FigureGeometry::load_file(std::string(DTR_CONFIG_DIR) + "/figures/geometry.yaml");
  g.figures[figure_index(msg::FIG_FORWARD)].steps[1] = {1.0, 0.0, 0.0};  // straight on
  EXPECT_THROW(FigureGenerator(g).generate(), FigureDatabaseError);
}

TEST(MinJerk, ShapeAndPeaks) {
  EXPECT_EQ(MinJerk::position(0.0), 0.0);
  EXPECT_EQ(MinJerk::position(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk::position(0.5), 0.5);
  EXPECT_DOUBLE_EQ(MinJerk::velocity(0.5), MinJerk::kPeakVelocity);
  EXPECT_NEAR(MinJerk::acceleration(0.5 - std::sqrt(3.0) / 6.0), MinJerk::kPeakAcceleration, 1e-12);
  EXPECT_EQ(MinJerk::velocity(1.2), 0.0);
  // Derivatives by finite differences.
  for (double t = 0.05; t < 1.0; t += 0.1) {
    EXPECT_NEAR((MinJerk::position(t + 1e-6) - MinJerk::position(t - 1e-6)) / 2e-6, MinJerk::velocity(t), 1e-6);
    EXPECT_NEAR((MinJerk::velocity(t + 1e-6) - MinJerk::velocity(t - 1e-6)) / 2e-6, MinJerk::acceleration(t), 1e-5);
  }
}

}  // namespace
}  // namespace dtr::figure_db
