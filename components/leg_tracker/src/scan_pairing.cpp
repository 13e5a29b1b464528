#include "dtr/leg_tracker/scan_pairing.hpp"

#include <algorithm>

namespace dtr::leg_tracker {

ScanPairing::ScanPairing(std::size_t sensors, double pairing_timeout_s, double rate_hz)
    : sensors_(sensors),
      pairing_ns_(static_cast<std::int64_t>(pairing_timeout_s * 1e9)),
      idle_step_ns_(static_cast<std::int64_t>(1.5e9 / rate_hz)) {}

void ScanPairing::start(std::int64_t mono_ns) noexcept {
  for (Sensor& s : sensors_) s.pending = false;
  last_step_ns_ = mono_ns;
}

void ScanPairing::on_scan(std::size_t sensor, std::int64_t mono_ns) noexcept {
  Sensor& s = sensors_[sensor];
  if (!s.pending) s.since_ns = mono_ns;
  s.pending = true;
}

bool ScanPairing::due(std::int64_t mono_ns, const std::uint8_t* streaming) const noexcept {
  bool any = false, all = true;
  std::int64_t oldest = mono_ns;
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const Sensor& s = sensors_[i];
    if (s.pending) {
      any = true;
      oldest = std::min(oldest, s.since_ns);
    } else if (streaming[i] != 0) {
      all = false;
    }
  }
  return (any && (all || mono_ns - oldest >= pairing_ns_)) ||
         (!any && mono_ns - last_step_ns_ >= idle_step_ns_);
}

std::int64_t ScanPairing::deadline() const noexcept {
  std::int64_t t = last_step_ns_ + idle_step_ns_;
  for (const Sensor& s : sensors_) {
    if (s.pending) t = std::min(t, s.since_ns + pairing_ns_);
  }
  return t;
}

void ScanPairing::stepped(std::int64_t mono_ns) noexcept {
  for (Sensor& s : sensors_) s.pending = false;
  last_step_ns_ = mono_ns;
}

std::int64_t ScanPairing::step_time(const ScanInput* inputs, std::size_t count,
                                    std::int64_t wall_ns) noexcept {
  if (count == 0) return wall_ns;
  std::int64_t time_ns = 0;
  for (std::size_t i = 0; i < count; ++i) time_ns = std::max(time_ns, scan_mid_time_ns(inputs[i]));
  return time_ns;
}

}  // namespace dtr::leg_tracker
