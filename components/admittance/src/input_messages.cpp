#include "dtr/admittance/input_messages.hpp"

#include <cstdio>

namespace dtr::admittance {

JointInput joint_input(const msg::JointState& m) noexcept {
  JointInput j;
  j.present = true;
  j.stamp_ns = m.header().stamp_ns();
  for (std::size_t i = 0; i < kAxes; ++i) {
    j.position[i] = m.position()[i];
    j.velocity[i] = m.velocity()[i];
    j.drive_state[i] = m.drive_state()[i];
  }
  return j;
}

LegsInput legs_input(const msg::LegTracks& m) noexcept {
  LegsInput l;
  l.fresh = true;
  for (std::size_t i = 0; i < 2; ++i) {
    l.partner_position[i] = m.partner_position()[i];
    l.partner_velocity[i] = m.partner_velocity()[i];
  }
  l.confidence = m.confidence();
  return l;
}

GainsInput gains_input(const msg::AdmittanceGains& m) noexcept {
  GainsInput g;
  g.fresh = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    g.kd[i] = m.kd()[i];
    g.kf[i] = m.kf()[i];
  }
  return g;
}

StopInput stop_input(const msg::StopRequest& m) noexcept {
  StopInput s;
  std::snprintf(s.source.data(), s.source.size(), "%s", m.header().source().c_str());
  s.command = m.command();
  s.reason = m.reason();
  std::snprintf(s.detail.data(), s.detail.size(), "%s", m.detail().c_str());
  return s;
}

void step_inputs_message(const CoreInputs& in, msg::AdmittanceStepInputs& out) noexcept {
  out.header().stamp_ns(in.t_ns);
  msg::StepWrench& w = out.ft_wrench();
  w.present(in.wrench.present);
  w.rejected(in.wrench.rejected);
  w.stamp_ns(in.wrench.stamp_ns);
  w.frame(in.wrench.frame == kNoFrame ? -1 : static_cast<std::int32_t>(in.wrench.frame));
  for (std::size_t i = 0; i < 3; ++i) {
    w.force()[i] = in.wrench.force[i];
    w.torque()[i] = in.wrench.torque[i];
  }
  w.fault(in.wrench.fault);
  w.status(in.wrench.status);
  msg::StepJoints& j = out.joints();
  j.present(in.joints.present);
  j.rejected(in.joints.rejected);
  j.stamp_ns(in.joints.stamp_ns);
  for (std::size_t i = 0; i < kAxes; ++i) {
    j.position()[i] = in.joints.position[i];
    j.velocity()[i] = in.joints.velocity[i];
    j.drive_state()[i] = in.joints.drive_state[i];
    out.gains().kd()[i] = in.gains.kd[i];
    out.gains().kf()[i] = in.gains.kf[i];
  }
  out.gains().fresh(in.gains.fresh);
  msg::StepLegs& l = out.legs();
  l.fresh(in.legs.fresh);
  for (std::size_t i = 0; i < 2; ++i) {
    l.partner_position()[i] = in.legs.partner_position[i];
    l.partner_velocity()[i] = in.legs.partner_velocity[i];
  }
  l.confidence(in.legs.confidence);
  const std::size_t n = in.stop_count < CoreInputs::kMaxStops ? in.stop_count : CoreInputs::kMaxStops;
  out.stop_count(static_cast<std::uint8_t>(n));
  for (std::size_t k = 0; k < CoreInputs::kMaxStops; ++k) {
    msg::StepStop& m = out.stops()[k];
    if (k >= n) {  // unused: empty (a few bytes serialized; assigned, not constructed: a
                   // generated constructor registers the types, which allocates)
      m.source("");
      m.command(msg::STOP_CMD_STOP);
      m.reason(msg::STOP_NONE);
      m.detail("");
      continue;
    }
    const StopInput& s = in.stops[k];
    m.source(s.source.data());
    m.command(s.command);
    m.reason(s.reason);
    m.detail(s.detail.data());
  }
  out.stops_lost(in.stops_lost);
}

bool core_inputs(const msg::AdmittanceStepInputs& m, CoreInputs& in) noexcept {
  if (m.stop_count() > CoreInputs::kMaxStops) return false;
  in.t_ns = m.header().stamp_ns();
  const msg::StepWrench& w = m.ft_wrench();
  in.wrench.present = w.present();
  in.wrench.rejected = w.rejected();
  in.wrench.stamp_ns = w.stamp_ns();
  in.wrench.frame = w.frame() < 0 ? kNoFrame : static_cast<std::size_t>(w.frame());
  for (std::size_t i = 0; i < 3; ++i) {
    in.wrench.force[i] = w.force()[i];
    in.wrench.torque[i] = w.torque()[i];
  }
  in.wrench.fault = w.fault();
  in.wrench.status = w.status();
  const msg::StepJoints& j = m.joints();
  in.joints.present = j.present();
  in.joints.rejected = j.rejected();
  in.joints.stamp_ns = j.stamp_ns();
  for (std::size_t i = 0; i < kAxes; ++i) {
    in.joints.position[i] = j.position()[i];
    in.joints.velocity[i] = j.velocity()[i];
    in.joints.drive_state[i] = j.drive_state()[i];
    in.gains.kd[i] = m.gains().kd()[i];
    in.gains.kf[i] = m.gains().kf()[i];
  }
  in.gains.fresh = m.gains().fresh();
  in.legs.fresh = m.legs().fresh();
  for (std::size_t i = 0; i < 2; ++i) {
    in.legs.partner_position[i] = m.legs().partner_position()[i];
    in.legs.partner_velocity[i] = m.legs().partner_velocity()[i];
  }
  in.legs.confidence = m.legs().confidence();
  in.stop_count = m.stop_count();
  for (std::size_t k = 0; k < in.stop_count; ++k) {
    const msg::StepStop& s = m.stops()[k];
    StopInput& o = in.stops[k];
    o = StopInput{};
    std::snprintf(o.source.data(), o.source.size(), "%s", s.source().c_str());
    o.command = s.command();
    o.reason = s.reason();
    std::snprintf(o.detail.data(), o.detail.size(), "%s", s.detail().c_str());
  }
  in.stops_lost = m.stops_lost();
  return true;
}

}  // namespace dtr::admittance
