#include "dtr/common/periodic_loop.hpp"

#include <cerrno>
#include <cmath>

namespace dtr {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

PeriodicLoop::PeriodicLoop(double period_s) noexcept
    : period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))) {
  if (period_ns_ <= 0) period_ns_ = 1;
  meter_ = RateMeter(static_cast<double>(period_ns_) * 1e-9);
}

std::int64_t PeriodicLoop::wait_next() noexcept {
  const std::int64_t now = monotonic_ns();
  if (next_ns_ == 0) next_ns_ = now;
  next_ns_ += period_ns_;
  if (next_ns_ < now - period_ns_) {
    // Far behind (a stall): skip the missed cycles instead of bursting.
    next_ns_ = now + period_ns_;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ns_ / 1000000000LL);
  ts.tv_nsec = static_cast<long>(next_ns_ % 1000000000LL);
  while (true) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) break;
    if (rc == EINTR) return monotonic_ns();
    break;
  }
  const std::int64_t wake = monotonic_ns();
  record(next_ns_, wake);
  return wake;
}

void PeriodicLoop::record(std::int64_t deadline_ns, std::int64_t wake_ns) noexcept {
  const double late = static_cast<double>(wake_ns - deadline_ns) * 1e-9;
  if (late > max_late_) max_late_ = late;
  if (wake_ns - deadline_ns > period_ns_) ++overruns_;
  meter_.tick(wake_ns);
}

LoopStatistics PeriodicLoop::statistics() const noexcept {
  LoopStatistics s;
  s.cycles = meter_.ticks();
  s.overruns = overruns_;
  s.max_lateness_s = max_late_;
  if (meter_.periods() > 0) {
    s.mean_period_s = meter_.mean_period_s();
    s.min_period_s = meter_.min_period_s();
    s.max_period_s = meter_.max_period_s();
    s.jitter_rms_s = meter_.jitter_rms_s();
  }
  return s;
}

void PeriodicLoop::reset_statistics() noexcept {
  overruns_ = 0;
  max_late_ = 0.0;
  meter_.reset();
}

}  // namespace dtr
