#include "dtr/coach/coach_node.hpp"

#include "dtr/common/message_validation.hpp"

namespace dtr::coach {
namespace {

// IDL Figure (FIG_FORWARD = 1 .. FIG_CCRB = 6) <-> core Figure (0..5).
bool from_msg(msg::Figure f, Figure& out) noexcept {
  if (f < msg::FIG_FORWARD || f > msg::FIG_CCRB) return false;
  out = static_cast<Figure>(f - msg::FIG_FORWARD);
  return true;
}
msg::Figure to_msg(Figure f) noexcept {
  return static_cast<msg::Figure>(msg::FIG_FORWARD + static_cast<int>(f));
}
msg::Zone to_msg(Zone z) noexcept {
  return static_cast<msg::Zone>(msg::ZONE_BLUE + static_cast<int>(z));
}

// Every value read back is checked against this configuration's ranges first (a row out of
// range is refused with a StoreError naming the student, table, column, value and range).
StudentRecord open_checked(CoachStore& store, const CoachConfig& cfg, const std::string& name,
                           std::int64_t now_ns) {
  store.set_limits(StoreLimits::from_config(cfg));
  return store.open_student(name, now_ns);
}

Coach make_coach(const CoachConfig& cfg, const StudentRecord& s) {
  const Gains baseline = s.baseline ? *s.baseline : Gains{cfg.baseline.kd, cfg.baseline.kf};
  return Coach(cfg, cfg.mode, baseline);
}

}  // namespace

CoachNode::CoachNode(const CoachConfig& cfg, CoachStore& store, const std::string& student,
                     std::int64_t now_ns)
    : store_(store),
      student_(open_checked(store, cfg, student, now_ns)),
      coach_(make_coach(cfg, student_)),
      student_id_(student.substr(0, 63)) {
  coach_.load_student(student_.state);
  coach_.begin_session();
  session_ = store_.begin_session(student_.id, now_ns, cfg.mode);
}

void CoachNode::fill(std::int64_t stamp_ns, const PracticeResult* r, msg::AdmittanceGains& g,
                     msg::CoachFeedback& f) const noexcept {
  const Gains gains = r ? r->gains : coach_.current_gains();
  g.header().stamp_ns(stamp_ns);
  g.student_id(student_id_);
  g.adaptive(coach_.mode() == CoachMode::pt);
  std::array<double, 7> kd{};
  std::array<double, 7> kf{};
  // x, y, phi are adapted (eq. 14-15); q1..q4 are not force-guided: 0 = "not set".
  for (std::size_t i = 0; i < kGainAxes; ++i) {
    kd[i] = gains.kd[i];
    kf[i] = gains.kf;
  }
  g.kd(kd);
  g.kf(kf);

  f.header().stamp_ns(stamp_ns);
  f.student_id(student_id_);
  f.cps(coach_.student().cps.cps);
  f.colour(to_msg(coach_.colour()));
  f.accuracy(coach_.accuracy());
  f.learning_gain(coach_.learning_gain().gamma);
  f.session_end(false);
  if (r) {
    f.figure(to_msg(r->figure));
    f.practice_count(r->n);
    f.error(r->error);
    f.online_zone(to_msg(r->zone));
    f.zone_limits(r->limits.upper);
  } else {
    f.figure(msg::FIG_NONE);
    f.practice_count(0);
    f.error(0.0);
    f.online_zone(msg::ZONE_NONE);
    f.zone_limits({0.0, 0.0, 0.0, 0.0});
  }
}

void CoachNode::initial_outputs(std::int64_t now_ns, msg::AdmittanceGains& gains,
                                msg::CoachFeedback& feedback) const noexcept {
  fill(now_ns, nullptr, gains, feedback);
}

const char* CoachNode::on_couple_state(const msg::CoupleState& s) noexcept {
  gap_open_ = false;  // the first couple state after a restart gap: reception goes on from here
  const auto& h = s.header();
  const bool same_writer = have_couple_ && h.source() == last_couple_source_ && h.seq() > last_couple_seq_;
  if (same_writer && h.seq() == last_couple_seq_ + 1 && h.stamp_ns() > last_couple_stamp_ns_) {
    couple_period_ns_ = h.stamp_ns() - last_couple_stamp_ns_;
  }
  if (same_writer && h.seq() > last_couple_seq_ + 1 && coach_.figure_open()) {
    // Missed state k of n sits at last + k (this - last) / (n + 1): those stamped before the
    // figure's start are not its own (the previous figure's tail was counted at its end).
    const std::uint64_t n = h.seq() - last_couple_seq_ - 1;
    const double step = static_cast<double>(h.stamp_ns() - last_couple_stamp_ns_) / static_cast<double>(n + 1);
    std::uint64_t own = 0;
    for (std::uint64_t k = 1; k <= n; ++k) {
      if (static_cast<double>(last_couple_stamp_ns_) + static_cast<double>(k) * step >=
          static_cast<double>(figure_start_ns_)) {
        own = n - k + 1;
        break;
      }
    }
    figure_missed_ += own;
  }
  have_couple_ = true;
  last_couple_seq_ = h.seq();
  last_couple_stamp_ns_ = h.stamp_ns();
  last_couple_source_ = h.source();
  if (const char* e = validate_message(s)) {
    ++rejected_samples_;
    return e;
  }
  const CoachStatus st = coach_.add_sample(s.xd_dot(), s.x_dot());
  if (!accepted(st)) {
    ++rejected_samples_;
    return status_reason(st);
  }
  return nullptr;
}

NodeEventResult CoachNode::lose(const msg::FigureEvent& e, const char* reason,
                                 const FigureErrorAccumulator& open) noexcept {
  NodeEventResult out{};
  ++rejected_events_;
  out.rejected = reason;
  out.lost = true;
  FigureLoss l;
  l.student_id = student_.id;
  l.session_id = session_;
  l.id.source = e.header().source().c_str();
  l.id.stamp_ns = e.header().stamp_ns();
  l.id.figure_index = e.figure_index();
  l.figure = e.figure();
  if (open.open()) {
    l.has_start = true;
    l.start_ns = open.start_ns();
    l.samples = open.count();
  }
  l.reason = reason;
  out.store = store_.record_loss(l, e.header().stamp_ns());
  return out;
}

NodeEventResult CoachNode::on_figure_event(const msg::FigureEvent& e, msg::AdmittanceGains& gains,
                                           msg::CoachFeedback& feedback) noexcept {
  NodeEventResult out{};
  const std::int64_t t = e.header().stamp_ns();
  if (e.kind() == kRestartGapKind) {
    gap_open_ = true;
    gap_from_ns_ = t;
    gap_to_ns_ = static_cast<std::int64_t>(e.header().seq());
    gap_period_ns_ = static_cast<std::int64_t>(e.figure_index());
    if (coach_.figure_open()) open_across_gap_ = true;
    return out;
  }
  const bool end = e.kind() == msg::FIGURE_END;
  if (end && store_.figure_end_known(e.header().source().c_str(), t)) {
    // Redelivered (the controller's history after a restart of the coach): stored already,
    // as a practice or as a loss. Exactly once: nothing is scored again.
    coach_.drop_figure();
    figure_incomplete_ = false;
    open_across_gap_ = false;
    out.duplicate = true;
    return out;
  }
  if (const char* v = validate_message(e)) {
    if (end) {
      const FigureErrorAccumulator open = coach_.open_figure_state();
      coach_.drop_figure();
      return lose(e, v, open);
    }
    ++rejected_events_;
    out.rejected = v;
    return out;
  }
  if (e.kind() == msg::LESSON_END) {
    fill(t, nullptr, gains, feedback);
    feedback.session_end(true);
    out.session_end = true;
    return out;
  }
  if (e.kind() == msg::FIGURE_BEAT) return out;
  Figure f{};
  if (!from_msg(e.figure(), f)) {
    if (end) {
      const FigureErrorAccumulator open = coach_.open_figure_state();
      coach_.drop_figure();
      return lose(e, "figure event for an unknown figure", open);
    }
    ++rejected_events_;
    out.rejected = "figure event for an unknown figure";
    return out;
  }
  if (e.kind() == msg::FIGURE_START) {
    const CoachStatus st = coach_.begin_figure(t, f);
    // A figure that starts while the couple states were not received (before the first one
    // after a restart) cannot be scored from all of them.
    // The last state missed is about one period before the first received; a start after it
    // (within half a period) missed none of its own.
    figure_incomplete_ = gap_open_ && t < gap_to_ns_ - gap_period_ns_ / 2;
    open_across_gap_ = false;
    figure_missed_ = 0;
    figure_start_ns_ = t;
    if (st != CoachStatus::ok) out.rejected = status_reason(st);  // the open one was dropped
    return out;
  }
  const FigureErrorAccumulator open = coach_.open_figure_state();
  // Open when the gap began and ending after its first missed couple state (an end stamped
  // at that state's stamp has all of its own: [start, end)), or started inside the gap.
  const bool incomplete = figure_incomplete_ || (open_across_gap_ && t > gap_from_ns_);
  open_across_gap_ = false;
  if (incomplete && coach_.figure_open()) {
    out = lose(e,
               "incomplete: dtr-coach was not running for part of this figure (couple states "
               "missed across a restart)",
               open);
    coach_.drop_figure();
    figure_incomplete_ = false;
    return out;
  }
  figure_incomplete_ = false;
  PracticeResult r{};
  const CoachStatus st = coach_.end_figure(t, f, r);
  if (st != CoachStatus::ok) {
    // Received and not scored: recorded with the reason, so that every figure end is either
    // a practice or a loss.
    return lose(e, status_reason(st), open);
  }
  out.scored = true;
  // The states after the last one received and before the end (stamped in [start, end)),
  // missed: the next one received comes after this end, so no gap has counted them yet.
  if (have_couple_ && couple_period_ns_ > 0 && last_couple_stamp_ns_ >= figure_start_ns_ &&
      t > last_couple_stamp_ns_) {
    const std::int64_t expected = (t - last_couple_stamp_ns_ + couple_period_ns_ / 2) / couple_period_ns_;
    if (expected > 1) figure_missed_ += static_cast<std::uint64_t>(expected - 1);
  }
  r.missed = figure_missed_;
  figure_missed_ = 0;
  FigureEndId id;
  id.source = e.header().source().c_str();
  id.stamp_ns = t;
  id.figure_index = e.figure_index();
  out.store = store_.record_practice(student_.id, session_, r, coach_.student(), coach_.session(), &id);
  fill(t, &r, gains, feedback);
  return out;
}

StoreStatus CoachNode::finish(std::int64_t now_ns) noexcept {
  return store_.end_session(session_, now_ns);
}

}  // namespace dtr::coach
