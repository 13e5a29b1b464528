#pragma once
// Checks a sample before it is written and after it is read: Fast DDS 2.9 does not check
// sequence/string bounds or the named octet values, and a reader of another vendor drops
// an out-of-bounds sample silently. Also rejects non-finite numbers, which must never
// reach a controller. Returns nullptr when valid, else a static description of the first
// problem (no allocation: usable in a control loop).
#include <dtr/msg/dtr.h>

namespace dtr {

const char* validate_message(const msg::Wrench& m) noexcept;
const char* validate_message(const msg::JointState& m) noexcept;
const char* validate_message(const msg::JointCommand& m) noexcept;
const char* validate_message(const msg::LaserScan& m) noexcept;
const char* validate_message(const msg::LegTracks& m) noexcept;
const char* validate_message(const msg::CoupleState& m) noexcept;
const char* validate_message(const msg::FigureEvent& m) noexcept;
const char* validate_message(const msg::AdmittanceGains& m) noexcept;
const char* validate_message(const msg::CoachFeedback& m) noexcept;
const char* validate_message(const msg::StopRequest& m) noexcept;
const char* validate_message(const msg::Health& m) noexcept;
const char* validate_message(const msg::SimGroundTruth& m) noexcept;
const char* validate_message(const msg::AdmittanceStepInputs& m) noexcept;
const char* validate_message(const msg::CoachStepInput& m) noexcept;

// Names of the octet-coded values, for logs and the monitor ("?" when out of range).
const char* figure_name(msg::Figure f) noexcept;        // "forward", "cclf", ...
const char* zone_name(msg::Zone z) noexcept;            // "blue", ...
const char* stop_reason_name(msg::StopReason r) noexcept;
const char* stop_command_name(msg::StopCommand c) noexcept;  // "stop", "clear_own", "reset", "?"
const char* drive_state_name(msg::DriveState s) noexcept;
const char* lifecycle_state_name(msg::LifecycleState s) noexcept;

}  // namespace dtr
