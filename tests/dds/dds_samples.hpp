#pragma once
// Deterministic sample contents for the two-process DDS exchange test: fill(T&, i) makes
// sample i of each type, matches(T, i) checks every field of a received sample.
#include <dtr/msg/dtr.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace dtr::testing {

inline double value(std::uint32_t i, int k) { return std::ldexp(static_cast<double>(i), -3) + k * 0.25; }

inline void fill_header(msg::SampleHeader& h, std::uint32_t i) {
  h.stamp_ns(1700000000000000000LL + i);
}

inline void fill(msg::Wrench& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.frame_id("ft_sensor_link");
  for (int k = 0; k < 3; ++k) {
    m.force()[k] = value(i, k);
    m.torque()[k] = -value(i, k);
  }
  m.sensor_status(i % 3 == 0 ? 0u : 0x80000000u);
  m.rdt_sequence(i * 2);
  m.fault(i % 7 == 0);
}
inline bool matches(const msg::Wrench& m, std::uint32_t i) {
  msg::Wrench e;
  fill(e, i);
  return m.frame_id() == e.frame_id() && m.force() == e.force() && m.torque() == e.torque() &&
         m.sensor_status() == e.sensor_status() && m.rdt_sequence() == e.rdt_sequence() &&
         m.fault() == e.fault() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::JointState& m, std::uint32_t i) {
  fill_header(m.header(), i);
  for (int k = 0; k < 7; ++k) {
    m.position()[k] = value(i, k);
    m.velocity()[k] = value(i, k + 7);
    m.effort()[k] = value(i, k + 14);
    m.drive_state()[k] = static_cast<msg::DriveState>((i + k) % 9);
    m.statusword()[k] = static_cast<std::uint16_t>(0x0637 + k);
    m.error_code()[k] = static_cast<std::uint16_t>(i % 2 ? 0x2310 : 0);
  }
}
inline bool matches(const msg::JointState& m, std::uint32_t i) {
  msg::JointState e;
  fill(e, i);
  return m.position() == e.position() && m.velocity() == e.velocity() && m.effort() == e.effort() &&
         m.drive_state() == e.drive_state() && m.statusword() == e.statusword() &&
         m.error_code() == e.error_code() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::JointCommand& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.mode(static_cast<msg::ControlMode>(i % 3));
  for (int k = 0; k < 7; ++k) {
    m.velocity()[k] = value(i, k);
    m.torque()[k] = -value(i, k);
  }
  m.stop(i % 5 == 0);
}
inline bool matches(const msg::JointCommand& m, std::uint32_t i) {
  msg::JointCommand e;
  fill(e, i);
  return m.mode() == e.mode() && m.velocity() == e.velocity() && m.torque() == e.torque() &&
         m.stop() == e.stop() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::LaserScan& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.frame_id("lrf_left_link");
  m.angle_min(-2.35619449f);
  m.angle_increment(0.00436332f);
  m.range_min(0.06f);
  m.range_max(10.0f);
  m.sensor_stamp_ms(i * 25);
  m.ranges().resize(1081);  // full-size scan: the bounded maximum
  for (std::uint32_t k = 0; k < 1081; ++k) m.ranges()[k] = static_cast<float>((i + k) % 1000) * 0.01f;
}
inline bool matches(const msg::LaserScan& m, std::uint32_t i) {
  msg::LaserScan e;
  fill(e, i);
  return m.frame_id() == e.frame_id() && m.angle_min() == e.angle_min() &&
         m.angle_increment() == e.angle_increment() && m.range_min() == e.range_min() &&
         m.range_max() == e.range_max() && m.sensor_stamp_ms() == e.sensor_stamp_ms() &&
         m.ranges() == e.ranges() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill_track(msg::LegTrack& t, std::uint32_t i, int k) {
  t.position({value(i, k), value(i, k + 1)});
  t.velocity({value(i, k + 2), value(i, k + 3)});
  t.covariance({0.01, 0.001, 0.001, 0.02});
  t.confidence(static_cast<double>(i % 11) / 10.0);
  t.visible(i % 4 != 0);
}
inline void fill(msg::LegTracks& m, std::uint32_t i) {
  fill_header(m.header(), i);
  fill_track(m.left(), i, 0);
  fill_track(m.right(), i, 4);
  m.partner_position({value(i, 8), value(i, 9)});
  m.partner_velocity({value(i, 10), value(i, 11)});
  m.confidence(0.5);
}
inline bool same_track(const msg::LegTrack& a, const msg::LegTrack& b) {
  return a.position() == b.position() && a.velocity() == b.velocity() &&
         a.covariance() == b.covariance() && a.confidence() == b.confidence() &&
         a.visible() == b.visible();
}
inline bool matches(const msg::LegTracks& m, std::uint32_t i) {
  msg::LegTracks e;
  fill(e, i);
  return same_track(m.left(), e.left()) && same_track(m.right(), e.right()) &&
         m.partner_position() == e.partner_position() &&
         m.partner_velocity() == e.partner_velocity() && m.confidence() == e.confidence() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::CoupleState& m, std::uint32_t i) {
  fill_header(m.header(), i);
  for (int k = 0; k < 7; ++k) {
    m.xd_dot()[k] = value(i, k);
    m.x_dot()[k] = value(i, k + 1);
    m.kd()[k] = 80.0 + k;
    m.kf()[k] = 1.0 - 0.01 * k;
  }
  for (int k = 0; k < 3; ++k) {
    m.fi()[k] = value(i, k);
    m.fd()[k] = -value(i, k);
  }
  m.figure(static_cast<msg::Figure>(1 + i % 6));
  m.figure_index(i / 10);
  m.phase(static_cast<double>(i % 100) / 100.0);
}
inline bool matches(const msg::CoupleState& m, std::uint32_t i) {
  msg::CoupleState e;
  fill(e, i);
  return m.xd_dot() == e.xd_dot() && m.x_dot() == e.x_dot() && m.fi() == e.fi() &&
         m.fd() == e.fd() && m.kd() == e.kd() && m.kf() == e.kf() && m.figure() == e.figure() &&
         m.figure_index() == e.figure_index() && m.phase() == e.phase() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::FigureEvent& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.kind(static_cast<msg::FigureEventKind>(i % 3));
  m.figure(static_cast<msg::Figure>(1 + i % 6));
  m.figure_index(i);
  m.practice_index(i / 6);
  m.beat(static_cast<std::uint16_t>(1 + i % 3));
  m.bar(static_cast<std::uint16_t>(i % 2));
  m.duration_s(4.0);
}
inline bool matches(const msg::FigureEvent& m, std::uint32_t i) {
  msg::FigureEvent e;
  fill(e, i);
  return m.kind() == e.kind() && m.figure() == e.figure() && m.figure_index() == e.figure_index() &&
         m.practice_index() == e.practice_index() && m.beat() == e.beat() && m.bar() == e.bar() &&
         m.duration_s() == e.duration_s() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::AdmittanceGains& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.student_id("student-" + std::to_string(i % 12));
  for (int k = 0; k < 7; ++k) {
    m.kd()[k] = 80.0 + value(i, k);
    m.kf()[k] = static_cast<double>(i % 100) / 100.0;
  }
  m.adaptive(i % 2 == 0);
}
inline bool matches(const msg::AdmittanceGains& m, std::uint32_t i) {
  msg::AdmittanceGains e;
  fill(e, i);
  return m.student_id() == e.student_id() && m.kd() == e.kd() && m.kf() == e.kf() &&
         m.adaptive() == e.adaptive() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::CoachFeedback& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.student_id("student-" + std::to_string(i % 12));
  m.figure(static_cast<msg::Figure>(1 + i % 6));
  m.practice_count(i);
  m.error(value(i, 1));
  m.online_zone(static_cast<msg::Zone>(1 + i % 5));
  m.zone_limits({3.5, 6.6, 9.5, 12.2});
  m.cps(static_cast<double>(static_cast<int>(i % 101) - 50));
  m.colour(static_cast<msg::Zone>(1 + (i + 2) % 5));
  m.accuracy(static_cast<double>(i % 101) / 100.0);
  m.learning_gain(0.5);
  m.session_end(i == 999);
}
inline bool matches(const msg::CoachFeedback& m, std::uint32_t i) {
  msg::CoachFeedback e;
  fill(e, i);
  return m.student_id() == e.student_id() && m.figure() == e.figure() &&
         m.practice_count() == e.practice_count() && m.error() == e.error() &&
         m.online_zone() == e.online_zone() && m.zone_limits() == e.zone_limits() &&
         m.cps() == e.cps() && m.colour() == e.colour() && m.accuracy() == e.accuracy() &&
         m.learning_gain() == e.learning_gain() && m.session_end() == e.session_end() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::StopRequest& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.command(static_cast<msg::StopCommand>(i % 3));
  m.reason(static_cast<msg::StopReason>(i % 10));
  m.detail("reason number " + std::to_string(i));
}
inline bool matches(const msg::StopRequest& m, std::uint32_t i) {
  msg::StopRequest e;
  fill(e, i);
  return m.command() == e.command() && m.reason() == e.reason() && m.detail() == e.detail() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::Health& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.component_name("admittance");
  m.state(static_cast<msg::LifecycleState>(i % 5));
  m.loop_rate_hz(1000.0 - (i % 10));
  m.expected_rate_hz(1000.0);
  m.deadline_misses(i);
  m.counters().resize(i % 17);
  for (std::uint32_t k = 0; k < m.counters().size(); ++k) {
    m.counters()[k].name("counter_" + std::to_string(k));
    m.counters()[k].value(value(i, static_cast<int>(k)));
  }
  m.last_error(i % 3 ? "" : "stale wrench: 12 ms since the last sample");
}
inline bool matches(const msg::Health& m, std::uint32_t i) {
  msg::Health e;
  fill(e, i);
  if (m.counters().size() != e.counters().size()) return false;
  for (std::size_t k = 0; k < m.counters().size(); ++k) {
    if (m.counters()[k].name() != e.counters()[k].name() ||
        m.counters()[k].value() != e.counters()[k].value())
      return false;
  }
  return m.component_name() == e.component_name() && m.state() == e.state() &&
         m.loop_rate_hz() == e.loop_rate_hz() && m.expected_rate_hz() == e.expected_rate_hz() &&
         m.deadline_misses() == e.deadline_misses() && m.last_error() == e.last_error() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::SimGroundTruth& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.sim_time_s(value(i, 0));
  for (int k = 0; k < 3; ++k) {
    m.robot_pose()[k] = value(i, k);
    m.robot_twist()[k] = value(i, k + 3);
    m.student_pose()[k] = value(i, k + 6);
    m.student_twist()[k] = value(i, k + 9);
    m.contact_force()[k] = -value(i, k);
  }
  for (int k = 0; k < 7; ++k) {
    m.joint_position()[k] = value(i, k + 12);
    m.joint_velocity()[k] = -value(i, k + 12);
  }
  m.left_leg({value(i, 20), value(i, 21)});
  m.right_leg({value(i, 22), value(i, 23)});
  m.figure(static_cast<msg::Figure>(1 + i % 6));
  m.figure_index(i / 6);
}
inline bool matches(const msg::SimGroundTruth& m, std::uint32_t i) {
  msg::SimGroundTruth e;
  fill(e, i);
  return m.sim_time_s() == e.sim_time_s() && m.robot_pose() == e.robot_pose() &&
         m.robot_twist() == e.robot_twist() && m.student_pose() == e.student_pose() &&
         m.student_twist() == e.student_twist() && m.contact_force() == e.contact_force() &&
         m.joint_position() == e.joint_position() && m.joint_velocity() == e.joint_velocity() &&
         m.left_leg() == e.left_leg() && m.right_leg() == e.right_leg() &&
         m.figure() == e.figure() && m.figure_index() == e.figure_index() &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::AdmittanceStepInputs& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.ft_wrench().present(true);
  m.ft_wrench().rejected(i % 5 == 0);
  m.ft_wrench().stamp_ns(1700000000000000000LL + i);
  m.ft_wrench().frame(static_cast<std::int32_t>(i % 9) - 1);
  for (int k = 0; k < 3; ++k) {
    m.ft_wrench().force()[k] = value(i, k);
    m.ft_wrench().torque()[k] = -value(i, k);
  }
  m.ft_wrench().fault(i % 7 == 0);
  m.ft_wrench().status(i);
  m.joints().present(i % 2 == 0);
  m.joints().stamp_ns(1700000000000000000LL - i);
  for (int k = 0; k < 7; ++k) {
    m.joints().position()[k] = value(i, k + 3);
    m.joints().velocity()[k] = -value(i, k + 3);
    m.joints().drive_state()[k] = static_cast<msg::DriveState>((i + k) % 9);
    m.gains().kd()[k] = 100.0 + value(i, k);
    m.gains().kf()[k] = 0.5 + 0.01 * k;
  }
  m.gains().fresh(i % 3 == 0);
  m.legs().fresh(i % 4 == 0);
  m.legs().partner_position({value(i, 1), value(i, 2)});
  m.legs().partner_velocity({-value(i, 1), -value(i, 2)});
  m.legs().confidence(0.5);
  m.stop_count(static_cast<std::uint8_t>(i % 5));
  for (std::uint32_t k = 0; k < 4; ++k) {  // the unused entries empty (the sample is reused)
    const bool used = k < m.stop_count();
    m.stops()[k].source(used ? "source-" + std::to_string(k) : std::string());
    m.stops()[k].command(used ? static_cast<msg::StopCommand>((i + k) % 3) : msg::STOP_CMD_STOP);
    m.stops()[k].reason(used ? static_cast<msg::StopReason>((i + k) % 10) : msg::STOP_NONE);
    m.stops()[k].detail(used ? "stop " + std::to_string(i) : std::string());
  }
  m.stops_lost(i % 11 == 0);
}
inline bool matches(const msg::AdmittanceStepInputs& m, std::uint32_t i) {
  msg::AdmittanceStepInputs e;
  fill(e, i);
  return m.ft_wrench() == e.ft_wrench() && m.joints() == e.joints() && m.gains() == e.gains() && m.legs() == e.legs() &&
         m.stops() == e.stops() && m.stop_count() == e.stop_count() && m.stops_lost() == e.stops_lost() && m.header().stamp_ns() == e.header().stamp_ns();
}

inline void fill(msg::CoachStepInput& m, std::uint32_t i) {
  fill_header(m.header(), i);
  m.kind(static_cast<msg::CoachInputKind>(i % 2));
  fill(m.couple_state(), i);
  fill(m.figure_event(), i);
}
inline bool matches(const msg::CoachStepInput& m, std::uint32_t i) {
  msg::CoachStepInput e;
  fill(e, i);
  return m.kind() == e.kind() && matches(m.couple_state(), i) && matches(m.figure_event(), i) &&
         m.header().stamp_ns() == e.header().stamp_ns();
}

}  // namespace dtr::testing
