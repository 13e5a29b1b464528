#include "dtr/common/rate_meter.hpp"

#include <cmath>

namespace dtr {

RateMeter::RateMeter(double nominal_period_s, double window_s) noexcept
    : nominal_period_s_(nominal_period_s), window_ns_(window_s > 0.0 ? static_cast<std::int64_t>(window_s * 1e9) : 0) {}

void RateMeter::start(std::int64_t now_ns) noexcept {
  started_ = true;
  window_start_ns_ = now_ns;
  window_ticks_ = 0;
}

void RateMeter::tick(std::int64_t now_ns) noexcept {
  ++ticks_;
  if (have_last_) {
    const double p = static_cast<double>(now_ns - last_ns_) * 1e-9;
    const double dev = p - nominal_period_s_;
    if (periods_ == 0 || p < min_period_) min_period_ = p;
    if (periods_ == 0 || p > max_period_) max_period_ = p;
    if (std::fabs(dev) > max_abs_dev_) max_abs_dev_ = std::fabs(dev);
    ++periods_;
    sum_period_ += p;
    sum_sq_dev_ += dev * dev;
  }
  have_last_ = true;
  last_ns_ = now_ns;
  if (!started_) start(now_ns);
  ++window_ticks_;
  if (window_ns_ > 0 && now_ns - window_start_ns_ >= window_ns_) close_window(now_ns);
}

double RateMeter::close_window(std::int64_t now_ns) noexcept {
  const std::int64_t dt = now_ns - window_start_ns_;
  double length = 0.0;
  if (started_ && dt > 0) {
    hz_ = static_cast<double>(window_ticks_) * 1e9 / static_cast<double>(dt);
    length = static_cast<double>(dt) * 1e-9;
    last_window_s_ = length;
  }
  start(now_ns);
  return length;
}

double RateMeter::window_elapsed_s(std::int64_t now_ns) const noexcept {
  return started_ ? static_cast<double>(now_ns - window_start_ns_) * 1e-9 : 0.0;
}

void RateMeter::reset() noexcept { *this = RateMeter(nominal_period_s_, static_cast<double>(window_ns_) * 1e-9); }

double RateMeter::mean_hz() const noexcept {
  const double p = mean_period_s();
  return p > 0.0 ? 1.0 / p : 0.0;
}

double RateMeter::jitter_rms_s() const noexcept {
  return periods_ > 0 ? std::sqrt(sum_sq_dev_ / static_cast<double>(periods_)) : 0.0;
}

}  // namespace dtr
