#pragma once
// The measurements of `dtr-launch faults` (faults.cpp, docs/fault-matrix.md) as pure functions:
// at rest, the partner's force in the robot's frame, the time to rest, and the samples a
// recording lacks. No DDS, no clock (tests/launch fault_measure_test).
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dtr::launch {

// (topic, header.source) -> (stamp time, header.seq) of every sample received.
using SeqLog = std::map<std::pair<std::string, std::string>, std::vector<std::pair<double, std::uint64_t>>>;
// (topic, header.source) -> header.seq of the recorded samples in the window, in file order.
using RecordedSeqs = std::map<std::pair<std::string, std::string>, std::vector<std::uint64_t>>;

namespace measure {

constexpr double kRestLinear = 0.01;                 // m/s
constexpr double kRestAngular = 3.14159265358979323846 / 180.0;  // 1 deg/s in rad/s
constexpr double kRestHoldS = 0.2;                   // at rest for this long

// |v| < 1 cm/s and < 1 deg/s on every axis: base vx, vy, wz and q1 (m/s), q2..q4 (rad/s);
// the wheels (joint_velocity[0..2]) are the base's twist.
inline bool at_rest(const std::array<double, 3>& twist, const std::array<double, 7>& jv) noexcept {
  return std::fabs(twist[0]) < kRestLinear && std::fabs(twist[1]) < kRestLinear &&
         std::fabs(twist[2]) < kRestAngular && std::fabs(jv[3]) < kRestLinear &&
         std::fabs(jv[4]) < kRestAngular && std::fabs(jv[5]) < kRestAngular && std::fabs(jv[6]) < kRestAngular;
}

// A world-frame planar wrench (x, y, moment z) in the frame of a robot heading phi.
inline std::array<double, 3> to_base_frame(const std::array<double, 3>& w, double phi) noexcept {
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * w[0] + s * w[1], -s * w[0] + c * w[1], w[2]};
}

// The first t[i] in [t_from, t_to] from which every sample for kRestHoldS is at rest (and the
// series goes on past the hold), minus t_from; NaN when there is none.
inline double time_to_rest(const std::vector<double>& t, const std::vector<bool>& rest, double t_from,
                           double t_to) noexcept {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_from || t[i] > t_to) continue;
    std::size_t j = i;
    bool ok = true;
    for (; j < t.size() && t[j] - t[i] < kRestHoldS; ++j)
      if (!rest[j]) {
        ok = false;
        break;
      }
    if (ok && j < t.size()) return t[i] - t_from;
  }
  return NAN;
}

// What a recording lacks: `lost` were stamped while a recorder ran (the recording should
// have them: a recorder that drops or overwrites samples, or a crash that loses what it had
// received), `not_recorded` were stamped while no recorder ran (between a killed recorder and
// its restart: nobody could record them; reported, not a loss of the recording).
struct MissingSamples {
  long lost = 0;
  long not_recorded = 0;
};
// [from, to) in the observer's clock (s): no recorder ran.
using DownWindows = std::vector<std::pair<double, double>>;

// Samples stamped in [t_from, t_to] that the recording (one entry per file of its set, in
// order: dtr/mcap/recording_set.hpp) lacks: per topic and writer, those the launcher received
// plus those inside a file's own sequence gaps (a sequence going back is a restarted writer,
// not a gap; a gap across two files is the recorder's restart, covered by what the launcher
// received), minus those recorded in any file. A sample the launcher received stamped inside
// a down window counts as not recorded. `why` gets one entry per writer with losses (the first
// five sequence numbers).
inline MissingSamples missing_samples(const SeqLog& seen, const std::vector<RecordedSeqs>& files, double t_from,
                                      double t_to, const DownWindows& down, std::string& why) {
  using Key = std::pair<std::string, std::string>;
  std::set<Key> keys;
  for (const auto& kv : seen) keys.insert(kv.first);
  for (const auto& f : files)
    for (const auto& kv : f) keys.insert(kv.first);
  auto is_down = [&](double t) {
    for (const auto& [a, b] : down)
      if (t >= a && t < b) return true;
    return false;
  };
  MissingSamples m;
  for (const Key& k : keys) {
    std::set<std::uint64_t> expected, have, down_seqs;
    if (auto it = seen.find(k); it != seen.end())
      for (const auto& [t, seq] : it->second)
        if (t >= t_from && t <= t_to) {
          expected.insert(seq);
          if (is_down(t)) down_seqs.insert(seq);
        }
    for (const auto& f : files) {
      if (auto it = f.find(k); it != f.end()) {
        const auto& v = it->second;
        for (std::size_t i = 0; i < v.size(); ++i) {
          have.insert(v[i]);
          if (i > 0 && v[i] > v[i - 1] + 1 && v[i] - v[i - 1] < 100000)
            for (std::uint64_t s = v[i - 1] + 1; s < v[i]; ++s) expected.insert(s);
        }
      }
    }
    long here = 0;
    std::string which;
    for (std::uint64_t s : expected) {
      if (have.count(s) != 0) continue;
      if (down_seqs.count(s) != 0) {
        ++m.not_recorded;
        continue;
      }
      if (++here <= 5) which += (which.empty() ? "" : " ") + std::to_string(s);
    }
    if (here > 0)
      why += (why.empty() ? "lost: " : ", ") + k.first + " from " + k.second + " " + std::to_string(here) +
             " (seq " + which + (here > 5 ? " ..." : "") + ")";
    m.lost += here;
  }
  return m;
}

// One file, no down window (as before recorder restarts were told apart).
inline long missing_samples(const SeqLog& seen, const RecordedSeqs& recorded, double t_from, double t_to,
                            std::string& why) {
  return missing_samples(seen, std::vector<RecordedSeqs>{recorded}, t_from, t_to, DownWindows{}, why).lost;
}

// When no recorder ran, from the recorder's kill at t_kill (NaN: it was not killed) to the
// first sample stamped in a later file of the set (first_stamp[i]: the earliest stamp of
// file i; NaN for an empty file); to +inf when no later file has one.
inline DownWindows recorder_down(double t_kill, const std::vector<double>& first_stamp) {
  DownWindows d;
  if (std::isnan(t_kill)) return d;
  double until = INFINITY;
  for (double t : first_stamp)
    if (!std::isnan(t) && t > t_kill && t < until) until = t;
  d.emplace_back(t_kill, until);
  return d;
}

// Practices the coach lost: figure ends seen on DDS that are neither a practice nor a figure
// loss it recorded (an end it received and did not store). A recorded loss (e.g.
// "incomplete": the coach was down for part of the figure and never received its couple
// states) is stored exactly once with its reason (issue 15 item 5) and counted apart.
inline long practices_lost(long figure_ends, long practices, long recorded_losses) noexcept {
  const long d = figure_ends - practices - recorded_losses;
  return d > 0 ? d : 0;
}

// What a first-order loop (time constant T) can still be doing when its quick-stop reference
// reaches zero: at most A T (the tracking bound below) and at most the largest |reference|
// during the ramp (a lag never overshoots its reference's range), which is the axis' speed
// at the onset (ref_max).
inline double lag_residual(double time_constant_s, double max_ref_rate, double ref_max) noexcept {
  return std::fmin(max_ref_rate * time_constant_s, std::fabs(ref_max));
}

// The settling term of the stop budget (docs/fault-matrix.md "Budgets"): the largest time,
// over the axes the rest test looks at, that a drive's velocity loop needs after the quick-stop
// ramps to get below the rest threshold. v: joint velocities at the onset (wheels rad/s, q1
// m/s, q2..q4 rad/s), d: quick-stop decelerations, t: velocity-loop time constants,
// t_base: the base's (the simulated base follows its twist reference, W times the wheels'
// references, with one lag), w: wheel speeds -> base twist (RobotModel::wheels_to_base).
inline double settling_after_quick_stop(const std::array<double, 7>& v, const std::array<double, 7>& d,
                                        const std::array<double, 7>& t, double t_base,
                                        const std::array<std::array<double, 3>, 3>& w) noexcept;

// Settling of a first-order velocity loop (time constant T, s) whose reference falls at most
// A (units/s^2): its tracking error |r - v| stays <= A T (from a start tracking no faster
// reference), so when the reference reaches zero |v| <= A T, and it is below eps
// T ln(A T / eps) later. 0 when A T <= eps.
inline double lag_settling_s(double time_constant_s, double max_ref_rate, double eps) noexcept {
  const double residual = max_ref_rate * time_constant_s;
  if (!(time_constant_s > 0.0) || !(residual > eps)) return 0.0;
  return time_constant_s * std::log(residual / eps);
}

inline double settling_after_quick_stop(const std::array<double, 7>& v, const std::array<double, 7>& d,
                                        const std::array<double, 7>& t, double t_base,
                                        const std::array<std::array<double, 3>, 3>& w) noexcept {
  double worst = 0.0;
  for (std::size_t a = 0; a < 3; ++a) {  // vx, vy, wz
    double rate = 0.0, ref = 0.0;
    for (std::size_t j = 0; j < 3; ++j) {
      rate += std::fabs(w[a][j]) * d[j];
      ref += std::fabs(w[a][j]) * std::fabs(v[j]);  // each wheel's reference falls from |v_j| to 0
    }
    const double eps = a < 2 ? kRestLinear : kRestAngular;
    const double res = lag_residual(t_base, rate, ref);
    if (res > eps) worst = std::fmax(worst, t_base * std::log(res / eps));
  }
  for (std::size_t i = 3; i < 7; ++i) {
    const double eps = i == 3 ? kRestLinear : kRestAngular;
    const double res = lag_residual(t[i], d[i], v[i]);
    if (res > eps) worst = std::fmax(worst, t[i] * std::log(res / eps));
  }
  return worst;
}

}  // namespace measure
}  // namespace dtr::launch
