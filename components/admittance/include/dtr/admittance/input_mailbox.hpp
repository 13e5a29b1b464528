#pragma once
// The controller's inputs between two steps: each takes effect at the first step after it
// arrived (the freshest joint state, leg track and gains; every stop request, in arrival
// order). What a step used is what dtr-admittance publishes on dtr/admittance/inputs
// (step_inputs_message(), input_messages.hpp), so dtr-replay --regression feeds the core
// exactly that, late or lost samples included (docs/admittance.md "When inputs take
// effect"). Fixed capacity, no allocation: every member is noexcept.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dtr/admittance/core_io.hpp"

namespace dtr::admittance {

class InputMailbox {
 public:
  static constexpr std::size_t kStopCapacity = 32;  // stop requests waiting for a step
  struct Counters {
    std::uint64_t replaced = 0;    // joint states, legs, gains overwritten by a newer one before a step
    std::uint64_t repeated = 0;    // gains with the stamp of the previous gains (a republish): ignored
    std::uint64_t overflow = 0;    // stop requests dropped: kStopCapacity were waiting (never expected)
  };

  void put_joints(const JointInput& j) noexcept;
  void put_legs(const LegsInput& l) noexcept;
  // `stamp_ns`: the gains' header stamp (the coach writes its latest gains again, same stamp,
  // when a reader matches: not a new input).
  void put_gains(std::int64_t stamp_ns, const GainsInput& g) noexcept;
  void put_stop(const StopInput& s) noexcept;

  // What arrived since the last take into `in`: the newest joint state (in.joints keeps the
  // previous one otherwise; its `rejected` flag is left alone), legs and gains (fresh = one
  // came), up to CoreInputs::kMaxStops stop requests oldest first (the rest wait for the
  // next step); in.stops_lost when a stop request was dropped since the last take (the core
  // then stops: fail safe).
  void take(CoreInputs& in) noexcept;

  const Counters& counters() const noexcept { return counters_; }
  std::size_t stops_waiting() const noexcept { return stop_count_; }

 private:
  bool have_joints_ = false, have_legs_ = false, have_gains_ = false;
  JointInput joints_{};
  LegsInput legs_{};
  GainsInput gains_{};
  bool have_gains_stamp_ = false;
  std::int64_t last_gains_stamp_ = 0;
  std::array<StopInput, kStopCapacity> stops_{};
  std::size_t stop_head_ = 0, stop_count_ = 0;
  std::uint64_t overflow_taken_ = 0;
  Counters counters_;
};

}  // namespace dtr::admittance
