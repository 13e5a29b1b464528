#include "dtr/common/health_reporter.hpp"

#include "dtr/common/systemd_notify.hpp"

#include <cstring>

namespace dtr {
namespace {
constexpr std::size_t kWriteBlockMax = 0, kWriteBlockPeriod = 1;
}

HealthReporter::HealthReporter(Participant& participant, const std::string& component,
                               double expected_rate_hz, double period_s)
    : writer_(participant.make_writer<msg::Health>(topics::kHealth)),
      timing_(participant.write_timing()),
      period_ns_(static_cast<std::int64_t>(period_s * 1e9)) {
  sample_.component_name(component.substr(0, 31));
  sample_.expected_rate_hz(expected_rate_hz);
  sample_.state(msg::LC_UNCONFIGURED);
  sample_.counters().reserve(msg::MAX_COUNTERS);
  add_counter("write_block_max_ms");     // slot kWriteBlockMax
  add_counter("write_block_period_ms");  // slot kWriteBlockPeriod
}

std::size_t HealthReporter::add_counter(const std::string& name) {
  if (sample_.counters().size() >= msg::MAX_COUNTERS) {
    throw DdsError("health: more than " + std::to_string(msg::MAX_COUNTERS) + " counters (adding '" + name + "')");
  }
  msg::Counter c;
  c.name(name.substr(0, 31));
  c.value(0.0);
  sample_.counters().push_back(c);
  return sample_.counters().size() - 1;
}

void HealthReporter::set_counter(std::size_t slot, double value) noexcept {
  if (slot < sample_.counters().size()) sample_.counters()[slot].value(value);
}

void HealthReporter::set_last_error(const char* text) noexcept {
  char buf[128];
  std::strncpy(buf, text ? text : "", sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  sample_.last_error(buf);
}

void HealthReporter::maybe_publish(std::int64_t now_ns, bool force) noexcept {
  // Called from the component's loop: its turning feeds the unit's watchdog (rate-limited).
  systemd::watchdog_kick();
  if (!force && now_ns < next_ns_) return;
  next_ns_ = now_ns + period_ns_;
  sample_.header().stamp_ns(now_ns);
  sample_.header().source("");
  sample_.counters()[kWriteBlockMax].value(static_cast<double>(timing_->max_ns.load()) * 1e-6);
  sample_.counters()[kWriteBlockPeriod].value(static_cast<double>(timing_->take_period()) * 1e-6);
  writer_.write(sample_);
}

}  // namespace dtr
