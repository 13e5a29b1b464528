#pragma once
// A component's health counters as one table, declared once: {name, value getter}. The
// table is registered on the reporter at configure (one call; the slots are consecutive)
// and published from the loop in one call that reads every value from its source (the node,
// its core's counters...): no allocation, no exception.
//
//   static constexpr HealthCounter<MyNode> kHealth[] = {
//       {"steps", [](const MyNode& n) noexcept { return static_cast<double>(n.steps_); }},
//       ...};
//   counters_ = HealthCounters<MyNode>(kHealth);
//   counters_.register_on(*health_);        // configure
//   counters_.publish(*health_, *this);     // every cycle or report
//
// `Reporter` is HealthReporter (health_reporter.hpp) or anything with add_counter(name) ->
// slot and set_counter(slot, value) noexcept: this header needs no DDS.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace dtr {

template <typename Source>
struct HealthCounter {
  const char* name;
  double (*value)(const Source&) noexcept;
};

template <typename Source>
class HealthCounters {
 public:
  HealthCounters() = default;
  template <std::size_t N>
  explicit HealthCounters(const HealthCounter<Source> (&table)[N]) noexcept : table_(table), size_(N) {}

  // Registers every name (after `prefix`: one table for each of several sensors), in the
  // table's order. Throws what the reporter throws (past its counter cap), or
  // std::logic_error when the slots it returns are not consecutive.
  template <typename Reporter>
  void register_on(Reporter& reporter, const std::string& prefix = {}) {
    for (std::size_t i = 0; i < size_; ++i) {
      const std::size_t slot = reporter.add_counter(prefix + table_[i].name);
      if (i == 0) first_ = slot;
      if (slot != first_ + i) {
        throw std::logic_error("health counter '" + prefix + table_[i].name +
                               "': registered between other counters of its table");
      }
    }
    registered_ = true;
  }
  // Sets every counter of the table from `source` (nothing before register_on()).
  template <typename Reporter>
  void publish(Reporter& reporter, const Source& source) const noexcept {
    if (!registered_) return;
    for (std::size_t i = 0; i < size_; ++i) reporter.set_counter(first_ + i, table_[i].value(source));
  }

  std::size_t size() const noexcept { return size_; }
  const char* name(std::size_t i) const noexcept { return table_[i].name; }
  std::size_t first_slot() const noexcept { return first_; }

 private:
  const HealthCounter<Source>* table_ = nullptr;
  std::size_t size_ = 0;
  std::size_t first_ = 0;
  bool registered_ = false;
};

}  // namespace dtr
