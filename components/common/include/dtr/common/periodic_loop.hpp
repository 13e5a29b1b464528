#pragma once
// A fixed-rate loop on CLOCK_MONOTONIC with absolute deadlines (no drift), keeping period
// and jitter statistics for the health topic and the benchmarks (its wake-ups measured by a
// RateMeter, rate_meter.hpp, as every loop's rate is). wait_next() never
// allocates; an overrun (a cycle longer than the period) is counted and the schedule
// skips ahead rather than bursting to catch up.
#include <cstdint>
#include <ctime>

#include "dtr/common/rate_meter.hpp"

namespace dtr {

struct LoopStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;    // wake-ups later than one full period after the deadline
  double mean_period_s = 0.0;
  double min_period_s = 0.0;
  double max_period_s = 0.0;
  double jitter_rms_s = 0.0;     // RMS of (actual period - nominal period)
  double max_lateness_s = 0.0;   // latest wake-up after its deadline
};

class PeriodicLoop {
 public:
  explicit PeriodicLoop(double period_s) noexcept;
  // Sleeps until the next deadline; returns the wake-up time in ns (monotonic). Returns
  // early (with the current time) if interrupted by a signal.
  std::int64_t wait_next() noexcept;
  double period_s() const noexcept { return period_ns_ * 1e-9; }
  LoopStatistics statistics() const noexcept;
  void reset_statistics() noexcept;
  // The wake-ups' periods and rate since the start (or reset_statistics()).
  const RateMeter& meter() const noexcept { return meter_; }

  // Feeds one observed wake-up (exposed so the statistics can be tested with synthetic
  // times, without sleeping).
  void record(std::int64_t deadline_ns, std::int64_t wake_ns) noexcept;

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t overruns_ = 0;
  double max_late_ = 0.0;
  RateMeter meter_;
};

std::int64_t monotonic_ns() noexcept;

}  // namespace dtr
