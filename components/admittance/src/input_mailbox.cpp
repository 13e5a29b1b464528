#include "dtr/admittance/input_mailbox.hpp"

namespace dtr::admittance {

void InputMailbox::put_joints(const JointInput& j) noexcept {
  if (have_joints_) ++counters_.replaced;
  joints_ = j;
  have_joints_ = true;
}

void InputMailbox::put_legs(const LegsInput& l) noexcept {
  if (have_legs_) ++counters_.replaced;
  legs_ = l;
  have_legs_ = true;
}

void InputMailbox::put_gains(std::int64_t stamp_ns, const GainsInput& g) noexcept {
  if (have_gains_stamp_ && stamp_ns == last_gains_stamp_) {
    ++counters_.repeated;
    return;
  }
  have_gains_stamp_ = true;
  last_gains_stamp_ = stamp_ns;
  if (have_gains_) ++counters_.replaced;
  gains_ = g;
  have_gains_ = true;
}

void InputMailbox::put_stop(const StopInput& s) noexcept {
  if (stop_count_ == kStopCapacity) {
    ++counters_.overflow;
    return;
  }
  stops_[(stop_head_ + stop_count_) % kStopCapacity] = s;
  ++stop_count_;
}

void InputMailbox::take(CoreInputs& in) noexcept {
  if (have_joints_) {
    const bool rejected = in.joints.rejected;
    in.joints = joints_;
    in.joints.present = true;
    in.joints.rejected = rejected;
    have_joints_ = false;
  }
  in.legs.fresh = have_legs_;
  if (have_legs_) {
    in.legs = legs_;
    in.legs.fresh = true;
    have_legs_ = false;
  }
  in.gains.fresh = have_gains_;
  if (have_gains_) {
    in.gains = gains_;
    in.gains.fresh = true;
    have_gains_ = false;
  }
  in.stop_count = 0;
  while (stop_count_ > 0 && in.stop_count < CoreInputs::kMaxStops) {
    in.stops[in.stop_count++] = stops_[stop_head_];
    stop_head_ = (stop_head_ + 1) % kStopCapacity;
    --stop_count_;
  }
  in.stops_lost = counters_.overflow != overflow_taken_;
  overflow_taken_ = counters_.overflow;
}

}  // namespace dtr::admittance
