#include "dtr/admittance/admittance_core.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "dtr/figure_db/profile_limits.hpp"

namespace dtr::admittance {
namespace {

Axes axis_field(const std::array<AxisConfig, kAxes>& a, double AxisConfig::*field) {
  Axes out{};
  for (std::size_t i = 0; i < kAxes; ++i) out[i] = a[i].*field;
  return out;
}

bool all_finite(const Axes& a) noexcept {
  for (const double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

template <std::size_t N>
bool all_finite(const std::array<double, N>& a) noexcept {
  for (const double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

template <std::size_t N>
int first_non_finite(const std::array<double, N>& a) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(a[i])) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

const char* core_state_name(CoreState s) noexcept {
  switch (s) {
    case CoreState::waiting: return "waiting";
    case CoreState::running: return "running";
    case CoreState::holding: return "holding";
    case CoreState::stopping: return "stopping";
    case CoreState::stopped: return "stopped";
  }
  return "?";
}

AdmittanceCore::AdmittanceCore(const AdmittanceConfig& cfg, const RobotModel& model,
                               const figure_db::FigureDatabase& figures,
                               const LessonPlan& lesson, const std::string& own_source)
    : cfg_(cfg),
      model_(std::make_unique<RobotModel>(model)),
      figures_(figures),
      kin_(*model_),
      odometry_(kin_),
      wrench_(*model_, cfg.wrench_sign),
      gains_(axis_field(cfg.axes, &AxisConfig::kd), axis_field(cfg.axes, &AxisConfig::kf),
             cfg.gain_rate.kd_per_s, cfg.gain_rate.kf_per_s),
      limiter_(*model_, kin_, cfg.safety.position_margin_m, cfg.safety.position_margin_rad),
      mg_(figures_, lesson),
      safety_(cfg),
      stops_(own_source.c_str(), cfg.safety.auto_clear_s > 0.0 ? cfg.safety.auto_clear_s : -1.0),
      ramp_(axis_field(cfg.axes, &AxisConfig::stop_deceleration)),
      estimator_(cfg.stability),
      guard_(cfg.stability),
      torque_(*model_, kin_) {
  // The lesson must fit the drives at its tempo and k_s.
  const figure_db::ProfileLimits lim(*model_);
  const double beat_s = lesson.bar_s() / 3.0;
  for (const msg::Figure f : lesson.figures) {
    const figure_db::FigureProfile& p = figures_.figure(f);
    const std::string e = lim.check(p, p.beats() * beat_s, lesson.k_s(), 1.0);
    if (!e.empty()) {
      throw std::invalid_argument(e + " (lesson tempo " + std::to_string(lesson.tempo_bars_per_min) +
                                  " bars/min, student step_length " +
                                  std::to_string(lesson.step_length) + ", height " +
                                  std::to_string(lesson.height) + ")");
    }
  }
  std::snprintf(own_source_.data(), own_source_.size(), "%s", own_source.c_str());
  for (std::size_t i = 0; i < kAxes; ++i) mask_kd_[i] = cfg.axes[i].gains_from_message ? 1.0 : 0.0;
  md_ = filled(1.0);
  partner_mass_ = Axes{};
  partner_mass_[kX] = cfg.stability.partner_mass_kg;
  partner_mass_[kY] = cfg.stability.partner_mass_kg;
  partner_mass_[kPhi] = cfg.stability.partner_inertia_kgm2;
  update_inertia();
}

void AdmittanceCore::remember_xd(std::int64_t t, const Axes& xd) noexcept {
  xd_hist_head_ = (xd_hist_head_ + 1) % kXdHistory;
  xd_hist_t_[xd_hist_head_] = t;
  xd_hist_[xd_hist_head_] = xd;
  if (xd_hist_n_ < kXdHistory) ++xd_hist_n_;
}

Axes AdmittanceCore::xd_at(std::int64_t t) const noexcept {
  // Newest step at or before t; older than the history: its oldest entry.
  std::size_t k = xd_hist_head_;
  for (std::size_t n = 0; n < xd_hist_n_; ++n) {
    if (xd_hist_t_[k] <= t) return xd_hist_[k];
    if (n + 1 == xd_hist_n_) break;
    k = (k + kXdHistory - 1) % kXdHistory;
  }
  return xd_hist_n_ > 0 ? xd_hist_[k] : Axes{};
}

void AdmittanceCore::update_inertia() noexcept {
  bool same = md_valid_;
  for (std::size_t i = kAxisQ1; i < kAxes && same; ++i) same = q_[i] == md_q_[i];
  if (same) return;
  JointPositions q{};
  for (std::size_t i = kAxisQ1; i < kAxes; ++i) q[i] = q_[i];
  const std::array<double, 7> m = model_->motion_space_inertia_diagonal(q);
  for (std::size_t i = 0; i < kAxes; ++i) md_[i] = m[i];
  md_q_ = q;
  md_valid_ = true;
}

bool AdmittanceCore::check_inputs(const CoreInputs& in, msg::StopReason& reason,
                                  std::array<char, 128>& detail) noexcept {
  const std::int64_t t = in.t_ns;
  const WrenchInput& w = in.wrench;
  const JointInput& j = in.joints;
  const double wto = cfg_.safety.wrench_timeout_s;
  const double jto = cfg_.safety.joint_state_timeout_s;
  auto say = [&](msg::StopReason r, const char* fmt, auto... args) {
    reason = r;
    std::snprintf(detail.data(), detail.size(), fmt, args...);
    return false;
  };
  if (w.rejected) {
    return say(msg::STOP_INVALID_INPUT,
               "dtr/ft/wrench: a sample failed validation (non-finite or out of range)");
  }
  if (j.rejected) {
    return say(msg::STOP_INVALID_INPUT,
               "dtr/joints/state: a sample failed validation (non-finite or out of range)");
  }
  if (!w.present) return say(msg::STOP_STALE_INPUT, "dtr/ft/wrench: no sample received");
  if (!j.present) return say(msg::STOP_STALE_INPUT, "dtr/joints/state: no sample received");
  const double wage = static_cast<double>(t - w.stamp_ns) * 1e-9;
  if (wage > wto || wage < -wto) {
    return say(msg::STOP_STALE_INPUT, "dtr/ft/wrench: sample %.1f ms old (deadline %.1f ms)",
               wage * 1e3, wto * 1e3);
  }
  const double jage = static_cast<double>(t - j.stamp_ns) * 1e-9;
  if (jage > jto || jage < -jto) {
    return say(msg::STOP_STALE_INPUT, "dtr/joints/state: sample %.1f ms old (deadline %.1f ms)",
               jage * 1e3, jto * 1e3);
  }
  if (int i = first_non_finite(w.force); i >= 0) {
    return say(msg::STOP_INVALID_INPUT, "dtr/ft/wrench: force[%d] is not finite", i);
  }
  if (int i = first_non_finite(w.torque); i >= 0) {
    return say(msg::STOP_INVALID_INPUT, "dtr/ft/wrench: torque[%d] is not finite", i);
  }
  if (w.fault) {
    // Status 0: the sensor reported healthy and the F/T reader itself flagged the sample (its
    // stream timeout, an implausible record); its own StopRequest names the cause.
    if (w.status == 0) {
      return say(msg::STOP_INVALID_INPUT,
                 "dtr/ft/wrench: flagged faulty by dtr-ft-sensor (sensor status healthy: see its stop request)");
    }
    return say(msg::STOP_INVALID_INPUT,
               "dtr/ft/wrench: flagged faulty by the sensor (status 0x%08" PRIx32 ")", w.status);
  }
  if (w.frame >= model_->frames().size()) {
    return say(msg::STOP_INVALID_INPUT, "dtr/ft/wrench: frame_id is not a frame of the URDF");
  }
  if (int i = first_non_finite(j.position); i >= 0) {
    return say(msg::STOP_INVALID_INPUT, "dtr/joints/state: position[%d] is not finite", i);
  }
  if (int i = first_non_finite(j.velocity); i >= 0) {
    return say(msg::STOP_INVALID_INPUT, "dtr/joints/state: velocity[%d] is not finite", i);
  }
  return true;
}

void AdmittanceCore::decide_gains(const GainsInput& g, CoreOutputs& out) noexcept {
  out.gains_decided = true;
  Axes kd = gains_.target_kd();
  Axes kf = gains_.target_kf();
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (mask_kd_[i] == 0.0) continue;
    if (!std::isfinite(g.kd[i]) || !(g.kd[i] > 0.0) || !std::isfinite(g.kf[i]) ||
        g.kf[i] < 0.0 || g.kf[i] > 1.0) {
      std::snprintf(out.gains_reason.data(), out.gains_reason.size(),
                    "gains refused: axis %s kd %g / kf %g outside kd > 0, kf in [0, 1]",
                    kAxisNames[i], g.kd[i], g.kf[i]);
      out.gains_accepted = false;
      ++counters_.gains_refused;
      return;
    }
    kd[i] = g.kd[i];
    kf[i] = g.kf[i];
  }
  if (cfg_.stability.enabled) {
    const auto kh = estimator_.kh();
    const auto dh = estimator_.dh();
    const StabilityVerdict next = guard_.check(md_, kd, kf, kh, dh);
    if (!next.stable) {
      const StabilityVerdict now =
          guard_.check(md_, gains_.target_kd(), gains_.target_kf(), kh, dh);
      // Refuse gains that leave the stable region; never block a move toward it.
      if (now.stable || next.max_real >= now.max_real) {
        const std::size_t a = next.axis;
        std::snprintf(out.gains_reason.data(), out.gains_reason.size(),
                      "gains refused: axis %s with Kd %g, Kf %g would be unstable: pole "
                      "%.4g%+.4gi 1/s %s (partner Kh %g, Dh %g %s, %s %g; need Re < %g)",
                      kAxisNames[a], kd[a], kf[a], next.pole.real(), next.pole.imag(),
                      next.saturated ? "beyond the Fd range" : "inside the Fd range", next.kh,
                      next.dh, estimator_.converged(a) ? "estimated" : "prior",
                      a == kPhi ? "inertia" : "mass", next.mh, -guard_.min_decay_rate());
        out.gains_accepted = false;
        ++counters_.gains_refused;
        return;
      }
    }
    std::snprintf(out.gains_reason.data(), out.gains_reason.size(),
                  "gains accepted: least stable pole %.4g%+.4gi 1/s on %s", next.pole.real(),
                  next.pole.imag(), kAxisNames[next.axis]);
  } else {
    std::snprintf(out.gains_reason.data(), out.gains_reason.size(),
                  "gains accepted (stability guard disabled)");
  }
  gains_.set_target(kd, kf);
  out.gains_accepted = true;
  ++counters_.gains_accepted;
}

void AdmittanceCore::step(const CoreInputs& in, CoreOutputs& out) noexcept {
  out.events.clear();
  out.publish_stop = false;
  out.gains_decided = false;
  out.gains_accepted = false;
  out.gains_reason[0] = '\0';
  out.limit_flags = 0;
  ++counters_.steps;

  // 1. time
  std::int64_t t = in.t_ns;
  double dt = 0.0;
  if (first_step_) {
    first_step_ = false;
    t_prev_ = t;
  } else if (t < t_prev_) {
    ++counters_.time_backwards;
    t = t_prev_;
  } else {
    dt = static_cast<double>(t - t_prev_) * 1e-9;
    if (dt > cfg_.max_dt_s) {
      dt = cfg_.max_dt_s;
      ++counters_.dt_clamped;
    }
    t_prev_ = t;
  }
  out.dt = dt;

  // 2. stop requests (the StopLatch ignores our own), input checks
  for (std::size_t i = 0; i < std::min(in.stop_count, CoreInputs::kMaxStops); ++i) {
    const StopInput& s = in.stops[i];
    stops_.on_request(s.source.data(), s.command, s.reason, s.detail.data(), t);
  }
  if (in.stops_lost &&
      stops_.raise_event(msg::STOP_INTERNAL, "stop requests lost on the way (more were pending than the "
                                             "input scheduler holds)", t)) {
    ++counters_.own_stops;
  }
  msg::StopReason cause = msg::STOP_NONE;
  std::array<char, 128> detail{};
  const bool inputs_ok = check_inputs(in, cause, detail);
  bool cause_present = false;
  if (!inputs_ok && started_) {
    cause_present = true;
    if (stops_.raise(cause, detail.data(), t)) ++counters_.own_stops;
  }

  // 3. joints: q, measured X', odometry, Md
  const JointInput& j = in.joints;
  const bool joints_ok = j.present && all_finite(j.position) && all_finite(j.velocity);
  if (joints_ok) {
    for (std::size_t i = 0; i < kAxes; ++i) q_[i] = j.position[i];
    x_dot_ = kin_.from_drives(j.velocity);
    odometry_.update(j.position);
    update_inertia();
  }
  bool drives_ok = true;
  if (cfg_.safety.require_drives_enabled) {
    for (const auto s : j.drive_state) drives_ok = drives_ok && s == msg::DRIVE_OPERATION_ENABLED;
  }

  // 4. Fi and Fd. Not before the lesson starts: what a controller that is still waiting has
  // received depends on when its readers matched (a recording started earlier has more), and
  // nothing uses the force then.
  if (inputs_ok && started_) {
    const Axes raw = wrench_.map(in.wrench.frame, in.wrench.force, in.wrench.torque, q_);
    for (std::size_t i = 0; i < kAxes; ++i) fi_[i] = cfg_.axes[i].interaction ? raw[i] : 0.0;
    if (!all_finite(fi_)) fi_ = Axes{};
  }
  // Fd (cfg_.fd_mode): the clamp of Fi here; the setpoint once Xd'' is known (step 7).
  Axes fd{};
  if (cfg_.fd_mode == FdMode::clamp) {
    for (std::size_t i = 0; i < kAxes; ++i) {
      fd[i] = AdmittanceLaw::guidance_force(fi_[i], cfg_.axes[i].fd_min, cfg_.axes[i].fd_max);
    }
  }

  // 5. gains (guarded, rate-limited), partner estimate
  if (in.gains.fresh) decide_gains(in.gains, out);
  gains_.step(dt);
  if (in.legs.fresh && started_) {  // the partner is engaged once the lesson runs
    const auto before = estimator_.ignored();
    estimator_.update(in.legs.partner_position, in.legs.partner_velocity, in.legs.confidence, fi_);
    if (estimator_.ignored() == before) ++counters_.legs_used;
  }

  // 6. partner safety
  safety_.step(dt, fi_);
  if (safety_.hard_limit() && started_) {
    cause_present = true;
    const std::size_t a = safety_.worst_axis();
    std::snprintf(detail.data(), detail.size(),
                  "Fi_%s = %.1f %s beyond the hard limit %.1f (%.3g x the Fd range end)",
                  kAxisNames[a], safety_.worst_force(), a == kPhi ? "N m" : "N",
                  safety_.hard_limit_value(), cfg_.safety.hard_limit_factor);
    if (stops_.raise(msg::STOP_FORCE_LIMIT, detail.data(), t)) ++counters_.own_stops;
  }
  if (started_) stops_.set_cause(cause_present, t);
  if (stops_.take_own_released()) {
    out.publish_stop = true;
    out.stop_command = msg::STOP_CMD_CLEAR_OWN;
    out.stop_reason = stops_.own_reason();
    std::snprintf(out.stop_detail.data(), out.stop_detail.size(), "cleared: %.110s",
                  stops_.own_detail());
  }
  if (!started_ && inputs_ok && drives_ok && !stops_.active()) {
    started_ = true;
    mg_.start();
  }
  const bool stop = stops_.active();
  const bool halted = stop || !started_ || !drives_ok;
  if (halted) safety_.freeze();

  // 7. motion generator, mu_s
  Axes xd{}, xdd{};
  mg_.step(dt, safety_.scale(), safety_.scale_rate(), xd, xdd, out.events);
  const Axes mu = halted ? Axes{} : limiter_.position_gate(xd, q_);
  for (std::size_t i = 0; i < kAxes; ++i) {
    xd[i] *= mu[i];
    xdd[i] *= mu[i];
  }
  if (cfg_.fd_mode == FdMode::setpoint) {
    for (std::size_t i = 0; i < kAxes; ++i) {
      fd[i] = cfg_.axes[i].interaction
                  ? AdmittanceLaw::setpoint_force(partner_mass_[i], xdd[i], cfg_.axes[i].fd_min,
                                                  cfg_.axes[i].fd_max)
                  : 0.0;
    }
  }
  remember_xd(t, xd);

  // 8. command
  Axes cmd{};
  bool at_rest = false;
  const bool torque_mode = cfg_.mode == ControlMode::torque && !halted;
  if (halted) {
    if (!ramping_) {
      ramp_.begin(torque_mode ? x_dot_ : prev_cmd_, t);
      ramping_ = true;
    }
    cmd = ramp_.at(t);
    at_rest = ramp_.done(t);
  } else {
    ramping_ = false;
    if (torque_mode) {
      cmd = x_dot_;
    } else {
      cmd = law_.step(dt, md_, gains_.kd(), gains_.kf(), fd, fi_, xd);
    }
  }
  if (!torque_mode) {
    // Anti-windup against the saturations only (speed, joint braking room) and the stop ramp:
    // the law continues from that command. The drive-acceleration limit is a rate limit on
    // the way to the drives and is not fed back: e of eq. 1 is a stable first-order state
    // (Kd > 0) that cannot wind up, and feeding a rate-limited command back into it turned
    // every fast fall of Xd' (the partner-safety time scaling cutting the figure's speed)
    // into a deviation along the figure's direction, which then decayed only with Md/Kd:
    // with the partner stopped and the speed factor chattering near zero the robot pushed
    // on into the partner beyond the force limit instead of yielding (docs/admittance.md).
    cmd = limiter_.limit_speed(cmd, q_, out.limit_flags);
    if (halted) {
      cmd = limiter_.limit_acceleration(cmd, prev_cmd_, dt, out.limit_flags);
      law_.set_command(cmd, xd);
    } else {
      law_.set_command(cmd, xd);
      cmd = limiter_.limit_acceleration(cmd, prev_cmd_, dt, out.limit_flags);
    }
    if (out.limit_flags != 0) ++counters_.limited_steps;
  } else {
    law_.set_command(cmd, xd);
  }
  prev_cmd_ = cmd;

  if (torque_mode) {
    const Axes f = torque_.force(q_, xdd, xd, x_dot_, gains_.kd(), gains_.kf(), fd, fi_);
    out.mode = msg::MODE_TORQUE;
    out.drive_torque = torque_.drive_efforts(f);
    out.drive_velocity = Axes{};
  } else {
    out.mode = msg::MODE_VELOCITY;
    out.drive_velocity = kin_.to_drives(cmd);
    out.drive_torque = Axes{};
  }

  if (!started_) {
    state_ = CoreState::waiting;
  } else if (stop) {
    state_ = at_rest ? CoreState::stopped : CoreState::stopping;
  } else if (!drives_ok) {
    state_ = CoreState::holding;
  } else {
    state_ = CoreState::running;
  }
  out.state = state_;
  // Only the controller's own stop flags the command. A stop of another component (the servo,
  // the F/T reader, the operator) is on dtr/safety/stop already; echoing it in the command
  // would keep the servo from ever re-enabling (it waits for commands without the flag) while
  // this controller waits for the servo to withdraw its stop.
  out.stop_flag = stops_.own_active() && at_rest;

  // Own stop raised this step: publish it.
  if (counters_.own_stops > published_stops_) {
    published_stops_ = counters_.own_stops;
    out.publish_stop = true;
    out.stop_command = msg::STOP_CMD_STOP;
    out.stop_reason = stops_.own_reason();
    std::snprintf(out.stop_detail.data(), out.stop_detail.size(), "%s", stops_.own_detail());
  }

  out.xd_dot = xd;
  // E of eq. 5 from values of one instant: X' is the joint state's (its stamp, 20 ms and more
  // before this step on DDS), so the couple state pairs it with Xd' of that time.
  out.xd_dot_at_x = started_ && j.present ? xd_at(j.stamp_ns) : Axes{};
  out.xc_dot = torque_mode ? x_dot_ : cmd;
  out.x_dot = started_ ? x_dot_ : Axes{};  // as Fi: not before the lesson starts
  out.fi = fi_;
  out.fd = fd;
  out.kd = gains_.kd();
  out.kf = gains_.kf();
  out.figure = mg_.figure();
  out.figure_index = mg_.figure_index();
  out.phase = std::clamp(mg_.phase(), 0.0, 1.0);
  out.time_scale = safety_.scale();
  out.force_ratio = safety_.ratio();
  out.odometry = odometry_.pose();
}

}  // namespace dtr::admittance
