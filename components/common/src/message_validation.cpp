#include "dtr/common/message_validation.hpp"

#include <cmath>

namespace dtr {
namespace {

template <typename Array>
bool all_finite(const Array& a) noexcept {
  for (const auto v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

const char* check_header(const msg::SampleHeader& h) noexcept {
  if (h.source().size() > 31) return "header.source longer than 31 characters";
  if (h.stamp_ns() < 0) return "header.stamp_ns negative";
  return nullptr;
}

#define DTR_CHECK(cond, text) \
  do {                        \
    if (!(cond)) return text; \
  } while (0)
#define DTR_CHECK_HEADER(m)                                \
  do {                                                     \
    if (const char* e = check_header((m).header())) return e; \
  } while (0)

bool figure_ok(msg::Figure f) noexcept { return f <= msg::FIG_CCRB; }
bool zone_ok(msg::Zone z) noexcept { return z <= msg::ZONE_GREY; }

const char* check_track(const msg::LegTrack& t) noexcept {
  DTR_CHECK(all_finite(t.position()), "leg position not finite");
  DTR_CHECK(all_finite(t.velocity()), "leg velocity not finite");
  DTR_CHECK(all_finite(t.covariance()), "leg covariance not finite");
  DTR_CHECK(std::isfinite(t.confidence()) && t.confidence() >= 0 && t.confidence() <= 1,
            "leg confidence outside [0, 1]");
  return nullptr;
}

}  // namespace

const char* validate_message(const msg::Wrench& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.frame_id().size() <= 31, "frame_id longer than 31 characters");
  // A faulted wrench may carry garbage numbers: the flag is what readers act on, but the
  // numbers must still be finite so no reader ever computes with NaN.
  DTR_CHECK(all_finite(m.force()), "force not finite");
  DTR_CHECK(all_finite(m.torque()), "torque not finite");
  return nullptr;
}

const char* validate_message(const msg::JointState& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(all_finite(m.position()), "position not finite");
  DTR_CHECK(all_finite(m.velocity()), "velocity not finite");
  DTR_CHECK(all_finite(m.effort()), "effort not finite");
  for (const auto s : m.drive_state()) DTR_CHECK(s <= msg::DRIVE_OFFLINE, "drive_state out of range");
  return nullptr;
}

const char* validate_message(const msg::JointCommand& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.mode() <= msg::MODE_POSITION, "mode out of range");
  DTR_CHECK(all_finite(m.velocity()), "velocity not finite");
  DTR_CHECK(all_finite(m.torque()), "torque not finite");
  return nullptr;
}

const char* validate_message(const msg::LaserScan& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.frame_id().size() <= 31, "frame_id longer than 31 characters");
  DTR_CHECK(m.ranges().size() <= msg::MAX_SCAN_POINTS, "more than 1081 ranges");
  DTR_CHECK(std::isfinite(m.angle_min()) && std::isfinite(m.angle_increment()),
            "scan angles not finite");
  DTR_CHECK(std::isfinite(m.range_min()) && std::isfinite(m.range_max()) &&
                m.range_min() <= m.range_max(),
            "range_min/range_max invalid");
  // Ranges may be NaN: that is how an invalid return is marked.
  return nullptr;
}

const char* validate_message(const msg::LegTracks& m) noexcept {
  DTR_CHECK_HEADER(m);
  if (const char* e = check_track(m.left())) return e;
  if (const char* e = check_track(m.right())) return e;
  DTR_CHECK(all_finite(m.partner_position()), "partner_position not finite");
  DTR_CHECK(all_finite(m.partner_velocity()), "partner_velocity not finite");
  DTR_CHECK(std::isfinite(m.confidence()) && m.confidence() >= 0 && m.confidence() <= 1,
            "confidence outside [0, 1]");
  return nullptr;
}

const char* validate_message(const msg::CoupleState& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(all_finite(m.xd_dot()), "xd_dot not finite");
  DTR_CHECK(all_finite(m.x_dot()), "x_dot not finite");
  DTR_CHECK(all_finite(m.fi()), "fi not finite");
  DTR_CHECK(all_finite(m.fd()), "fd not finite");
  DTR_CHECK(all_finite(m.kd()), "kd not finite");
  DTR_CHECK(all_finite(m.kf()), "kf not finite");
  DTR_CHECK(figure_ok(m.figure()), "figure out of range");
  DTR_CHECK(std::isfinite(m.phase()) && m.phase() >= 0 && m.phase() <= 1, "phase outside [0, 1]");
  return nullptr;
}

const char* validate_message(const msg::FigureEvent& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.kind() <= msg::LESSON_END, "kind out of range");
  DTR_CHECK(figure_ok(m.figure()), "figure out of range");
  DTR_CHECK(m.kind() == msg::LESSON_END || m.figure() != msg::FIG_NONE,
            "figure event without a figure");
  DTR_CHECK(m.beat() <= 3, "beat outside 0..3");
  DTR_CHECK(std::isfinite(m.duration_s()) && m.duration_s() >= 0, "duration_s invalid");
  return nullptr;
}

const char* validate_message(const msg::AdmittanceGains& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.student_id().size() <= 63, "student_id longer than 63 characters");
  for (const auto v : m.kd()) DTR_CHECK(std::isfinite(v) && v >= 0, "kd negative or not finite");
  for (const auto v : m.kf()) DTR_CHECK(std::isfinite(v) && v >= 0 && v <= 1, "kf outside [0, 1]");
  return nullptr;
}

const char* validate_message(const msg::CoachFeedback& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.student_id().size() <= 63, "student_id longer than 63 characters");
  DTR_CHECK(figure_ok(m.figure()), "figure out of range");
  DTR_CHECK(zone_ok(m.online_zone()), "online_zone out of range");
  DTR_CHECK(zone_ok(m.colour()), "colour out of range");
  DTR_CHECK(std::isfinite(m.error()) && m.error() >= 0, "error negative or not finite");
  DTR_CHECK(all_finite(m.zone_limits()), "zone_limits not finite");
  DTR_CHECK(std::isfinite(m.cps()), "cps not finite");
  DTR_CHECK(std::isfinite(m.accuracy()) && m.accuracy() >= 0 && m.accuracy() <= 1,
            "accuracy outside [0, 1]");
  DTR_CHECK(std::isfinite(m.learning_gain()), "learning_gain not finite");
  return nullptr;
}

const char* validate_message(const msg::StopRequest& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.command() <= msg::STOP_CMD_RESET, "command out of range");
  DTR_CHECK(m.reason() <= msg::STOP_INTERNAL, "reason out of range");
  DTR_CHECK(m.detail().size() <= 127, "detail longer than 127 characters");
  return nullptr;
}

const char* validate_message(const msg::Health& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(m.component_name().size() <= 31, "component_name longer than 31 characters");
  DTR_CHECK(m.state() <= msg::LC_ERROR, "state out of range");
  DTR_CHECK(m.counters().size() <= msg::MAX_COUNTERS, "more than MAX_COUNTERS counters");
  for (const auto& c : m.counters()) {
    DTR_CHECK(c.name().size() <= 31, "counter name longer than 31 characters");
    DTR_CHECK(std::isfinite(c.value()), "counter value not finite");
  }
  DTR_CHECK(std::isfinite(m.loop_rate_hz()) && std::isfinite(m.expected_rate_hz()),
            "rates not finite");
  DTR_CHECK(m.last_error().size() <= 127, "last_error longer than 127 characters");
  return nullptr;
}

const char* validate_message(const msg::SimGroundTruth& m) noexcept {
  DTR_CHECK_HEADER(m);
  DTR_CHECK(std::isfinite(m.sim_time_s()), "sim_time_s not finite");
  DTR_CHECK(all_finite(m.robot_pose()) && all_finite(m.robot_twist()), "robot pose/twist not finite");
  DTR_CHECK(all_finite(m.joint_position()) && all_finite(m.joint_velocity()), "joints not finite");
  DTR_CHECK(all_finite(m.student_pose()) && all_finite(m.student_twist()),
            "student pose/twist not finite");
  DTR_CHECK(all_finite(m.left_leg()) && all_finite(m.right_leg()), "legs not finite");
  DTR_CHECK(all_finite(m.contact_force()), "contact_force not finite");
  DTR_CHECK(figure_ok(m.figure()), "figure out of range");
  return nullptr;
}

const char* validate_message(const msg::AdmittanceStepInputs& m) noexcept {
  DTR_CHECK_HEADER(m);
  const msg::StepWrench& w = m.ft_wrench();
  DTR_CHECK(all_finite(w.force()) && all_finite(w.torque()), "wrench not finite");
  DTR_CHECK(w.frame() >= -1, "wrench.frame below -1");
  const msg::StepJoints& j = m.joints();
  DTR_CHECK(all_finite(j.position()) && all_finite(j.velocity()), "joints not finite");
  for (const auto s : j.drive_state()) DTR_CHECK(s <= msg::DRIVE_OFFLINE, "joints.drive_state out of range");
  DTR_CHECK(all_finite(m.gains().kd()) && all_finite(m.gains().kf()), "gains not finite");
  const msg::StepLegs& l = m.legs();
  DTR_CHECK(all_finite(l.partner_position()) && all_finite(l.partner_velocity()) && std::isfinite(l.confidence()),
            "legs not finite");
  DTR_CHECK(m.stop_count() <= 4, "stop_count above 4");
  for (const msg::StepStop& s : m.stops()) {
    DTR_CHECK(s.command() <= msg::STOP_CMD_RESET, "stops: command out of range");
    DTR_CHECK(s.reason() <= msg::STOP_INTERNAL, "stops: reason out of range");
  }
  return nullptr;
}

const char* validate_message(const msg::CoachStepInput& m) noexcept {
  DTR_CHECK_HEADER(m);
  if (m.kind() == msg::COACH_INPUT_COUPLE) return validate_message(m.couple_state());
  DTR_CHECK(m.kind() == msg::COACH_INPUT_EVENT, "kind out of range");
  return validate_message(m.figure_event());
}

const char* figure_name(msg::Figure f) noexcept {
  static const char* const names[] = {"none", "forward", "backward", "cclf",
                                      "cclb", "ccrf",    "ccrb"};
  return f <= msg::FIG_CCRB ? names[f] : "?";
}

const char* zone_name(msg::Zone z) noexcept {
  static const char* const names[] = {"none", "blue", "green", "yellow", "orange", "grey"};
  return z <= msg::ZONE_GREY ? names[z] : "?";
}

const char* stop_reason_name(msg::StopReason r) noexcept {
  static const char* const names[] = {"none",         "operator",    "force_limit",
                                      "sensor_fault", "stale_input", "drive_fault",
                                      "bus_fault",    "invalid_input", "peer_lost",
                                      "internal"};
  return r <= msg::STOP_INTERNAL ? names[r] : "?";
}

const char* stop_command_name(msg::StopCommand c) noexcept {
  static const char* const names[] = {"stop", "clear_own", "reset"};
  return c <= msg::STOP_CMD_RESET ? names[c] : "?";
}

const char* drive_state_name(msg::DriveState s) noexcept {
  static const char* const names[] = {"not_ready",         "switch_on_disabled",
                                      "ready_to_switch_on", "switched_on",
                                      "operation_enabled", "quick_stop_active",
                                      "fault_reaction_active", "fault", "offline"};
  return s <= msg::DRIVE_OFFLINE ? names[s] : "?";
}

const char* lifecycle_state_name(msg::LifecycleState s) noexcept {
  static const char* const names[] = {"unconfigured", "inactive", "active", "finalized",
                                      "error"};
  return s <= msg::LC_ERROR ? names[s] : "?";
}

}  // namespace dtr
