#pragma once
// The one measure of a loop's (or a stream's) rate for the health topic and the benchmarks:
// tick() at every iteration, with its time.
//
//  - the rate over a window: ticks in the window / its length. A window closes by itself
//    once it has lasted `window_s` (> 0), or when close_window() is called (at each health
//    report); hz() is the rate of the last closed window.
//  - the periods between ticks since the start: mean, min, max, RMS of the deviation from
//    the nominal period (the jitter) and its largest magnitude; mean_hz() = 1 / mean period.
//
// Fixed size, no allocation, noexcept; it never reads a clock (the caller passes the time).
#include <cstdint>

namespace dtr {

class RateMeter {
 public:
  // `nominal_period_s`: the deviation of each period is taken from it (0: from 0).
  explicit RateMeter(double nominal_period_s = 0.0, double window_s = 0.0) noexcept;

  // The window starts now (otherwise at the first tick).
  void start(std::int64_t now_ns) noexcept;
  // One iteration at `now_ns`.
  void tick(std::int64_t now_ns) noexcept;
  // Ends the window now: hz() = its ticks / its length when it has a length (else hz() is
  // kept). Returns its length in seconds (0 when none); the next window starts now.
  double close_window(std::int64_t now_ns) noexcept;
  // Seconds since the window started (0 before it started).
  double window_elapsed_s(std::int64_t now_ns) const noexcept;
  // Forgets everything (ticks, periods, windows).
  void reset() noexcept;

  // ---- the windows ----
  double hz() const noexcept { return hz_; }
  double last_window_s() const noexcept { return last_window_s_; }
  std::uint64_t window_ticks() const noexcept { return window_ticks_; }

  // ---- since the start ----
  std::uint64_t ticks() const noexcept { return ticks_; }
  std::uint64_t periods() const noexcept { return periods_; }
  double mean_period_s() const noexcept { return periods_ > 0 ? sum_period_ / static_cast<double>(periods_) : 0.0; }
  double mean_hz() const noexcept;
  double min_period_s() const noexcept { return min_period_; }
  double max_period_s() const noexcept { return max_period_; }
  double jitter_rms_s() const noexcept;
  double max_abs_jitter_s() const noexcept { return max_abs_dev_; }
  double nominal_period_s() const noexcept { return nominal_period_s_; }

 private:
  double nominal_period_s_;
  std::int64_t window_ns_;
  // windows
  bool started_ = false;
  std::int64_t window_start_ns_ = 0;
  std::uint64_t window_ticks_ = 0;
  double hz_ = 0.0;
  double last_window_s_ = 0.0;
  // periods
  bool have_last_ = false;
  std::int64_t last_ns_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t periods_ = 0;
  double sum_period_ = 0.0;
  double sum_sq_dev_ = 0.0;
  double min_period_ = 0.0;
  double max_period_ = 0.0;
  double max_abs_dev_ = 0.0;
};

}  // namespace dtr
