#pragma once
// Publishes a component's Health on dtr/health at a fixed period: lifecycle state, loop
// rate against the expected one, deadline misses, up to MAX_COUNTERS (24) named counters and
// the last error. Counters are set from the loop thread (no allocation after set-up: the
// counter slots are registered at configure time). The first two counters of every reporter
// are the participant's write() durations (WriteTiming, dds.hpp): write_block_max_ms (the
// longest since start) and write_block_period_ms (the longest since the previous report).
#include <array>
#include <cstdint>
#include <string>

#include "dtr/common/dds.hpp"

namespace dtr {

class HealthReporter {
 public:
  HealthReporter(Participant& participant, const std::string& component, double expected_rate_hz,
                 double period_s = 0.5);
  // Registers a counter at set-up; returns its slot. Throws past msg::MAX_COUNTERS (24) counters.
  std::size_t add_counter(const std::string& name);
  void set_counter(std::size_t slot, double value) noexcept;
  void set_state(msg::LifecycleState state) noexcept { sample_.state(state); }
  void set_loop_rate(double hz) noexcept { sample_.loop_rate_hz(hz); }
  void set_deadline_misses(std::uint64_t n) noexcept { sample_.deadline_misses(n); }
  // Keeps the first 127 characters.
  void set_last_error(const char* text) noexcept;
  // Publishes when `now_ns` has passed the next report time (or `force`).
  void maybe_publish(std::int64_t now_ns, bool force = false) noexcept;
  const msg::Health& sample() const noexcept { return sample_; }

 private:
  Writer<msg::Health> writer_;
  std::shared_ptr<WriteTiming> timing_;
  msg::Health sample_;
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
};

}  // namespace dtr
