#pragma once
// When dtr-leg-tracker steps its tracker: the two lasers are not synchronised, so a step
// waits until every streaming sensor delivered a scan, or until the first pending scan has
// waited pairing_timeout_s (a sensor late or down), and steps at 1.5 scan periods without
// any scan so the estimate keeps flowing. No clock of its own (times are monotonic ns passed
// in), no DDS; noexcept and allocation-free after construction.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dtr/leg_tracker/scan_input.hpp"

namespace dtr::leg_tracker {

class ScanPairing {
 public:
  // `rate_hz` the scan rate (> 0), `pairing_timeout_s` >= 0.
  ScanPairing(std::size_t sensors, double pairing_timeout_s, double rate_hz);

  // The loop starts at `mono_ns` (the idle step counts from there); nothing pending.
  void start(std::int64_t mono_ns) noexcept;
  // A scan of `sensor` arrived at `mono_ns`; it is pending from the first scan since the
  // last step (a newer scan of the same sensor replaces it, keeping the wait).
  void on_scan(std::size_t sensor, std::int64_t mono_ns) noexcept;
  bool pending(std::size_t sensor) const noexcept { return sensors_[sensor].pending; }
  // Whether to step at `mono_ns`; `streaming[i]` is whether sensor i is streaming (a sensor
  // not streaming is not waited for).
  bool due(std::int64_t mono_ns, const std::uint8_t* streaming) const noexcept;
  // The earliest time due() can become true without a new scan (the pairing timeout of
  // the oldest pending scan, the idle step).
  std::int64_t deadline() const noexcept;
  // A step was taken at `mono_ns`: nothing pending.
  void stepped(std::int64_t mono_ns) noexcept;

  // The time to step the tracker to: the latest mid-scan time of `inputs`, `wall_ns`
  // (host time) when there are none.
  static std::int64_t step_time(const ScanInput* inputs, std::size_t count,
                                std::int64_t wall_ns) noexcept;

  std::int64_t pairing_ns() const noexcept { return pairing_ns_; }
  std::int64_t idle_step_ns() const noexcept { return idle_step_ns_; }

 private:
  struct Sensor {
    bool pending = false;
    std::int64_t since_ns = 0;
  };
  std::vector<Sensor> sensors_;
  std::int64_t pairing_ns_;
  std::int64_t idle_step_ns_;
  std::int64_t last_step_ns_ = 0;
};

}  // namespace dtr::leg_tracker
