#pragma once
// The coach as `dtr-coach run` drives it, minus DDS: decodes CoupleState and FigureEvent
// samples, rejects bad ones with a reason (never scored), feeds the Coach, stores every
// scored practice (one transaction) and fills the AdmittanceGains and CoachFeedback samples
// to publish. Tests drive it with samples directly.
#include <cstdint>
#include <string>

#include <dtr/msg/dtr.h>

#include "dtr/coach/coach.hpp"
#include "dtr/coach/coach_store.hpp"

namespace dtr::coach {

// `dtr-coach run` marks a restart in its input stream with a FigureEvent of this kind (never
// on the wire; the IDL kinds end at LESSON_END): stamp = that of the first couple state not
// received (the last one journaled before the restart + one couple period), header.seq = the
// stamp of the first couple state received after it (as an unsigned number), figure_index =
// the couple period in ns (0: unknown). Released in
// stamp order like any input, it tells the node that the couple states from the first stamp
// up to the second were not received: a figure open at the marker and ending after it, or
// starting inside the gap, is recorded as lost instead of being scored from part of its
// states.
inline constexpr std::uint8_t kRestartGapKind = 0xF0;

struct NodeEventResult {
  bool scored = false;           // true: publish gains and feedback
  bool duplicate = false;        // a figure end already stored (redelivered): nothing done
  bool lost = false;             // a figure end recorded in figure_losses (reason in `rejected`)
  bool session_end = false;      // true: publish feedback (final), the lesson is over
  const char* rejected = nullptr;  // why the event was not used, or a warning (a figure
                                   // start that dropped an open figure); nullptr: fine
  StoreStatus store;             // !ok: the practice (or loss) could not be stored
};

class CoachNode {
 public:
  // Set-up (throws StoreError): opens or creates the student, loads their history, starts
  // a session in `mode`. The student's own baseline gains (if any) override cfg.baseline.
  CoachNode(const CoachConfig& cfg, CoachStore& store, const std::string& student,
            std::int64_t now_ns);

  // What to publish at start (latched): the gains of the history so far and the current
  // CPS/colour (no figure yet: figure FIG_NONE, zone ZONE_NONE).
  void initial_outputs(std::int64_t now_ns, msg::AdmittanceGains& gains,
                       msg::CoachFeedback& feedback) const noexcept;

  // Per couple-state sample; returns nullptr when used or ignored between figures, else
  // the reason it was rejected.
  const char* on_couple_state(const msg::CoupleState& s) noexcept;
  // Per figure event. Fills `gains` and `feedback` when a practice was scored.
  NodeEventResult on_figure_event(const msg::FigureEvent& e, msg::AdmittanceGains& gains,
                                  msg::CoachFeedback& feedback) noexcept;
  // Closes the session (stamps its end).
  StoreStatus finish(std::int64_t now_ns) noexcept;

  const Coach& coach() const noexcept { return coach_; }
  const StudentRecord& student() const noexcept { return student_; }
  std::int64_t session_id() const noexcept { return session_; }
  std::uint64_t rejected_samples() const noexcept { return rejected_samples_; }
  std::uint64_t rejected_events() const noexcept { return rejected_events_; }

 private:
  void fill(std::int64_t stamp_ns, const PracticeResult* r, msg::AdmittanceGains& g,
            msg::CoachFeedback& f) const noexcept;

  CoachStore& store_;
  StudentRecord student_;
  Coach coach_;
  std::int64_t session_ = 0;
  std::string student_id_;  // name, at most 63 characters (the IDL bound)
  std::uint64_t rejected_samples_ = 0;
  std::uint64_t rejected_events_ = 0;
  // Restart gap (kRestartGapKind): open until the next couple state is handled.
  bool gap_open_ = false;
  std::int64_t gap_from_ns_ = 0;    // stamp of the first couple state missed
  std::int64_t gap_to_ns_ = 0;      // stamp of the first one received after the gap
  std::int64_t gap_period_ns_ = 0;  // couple period (0: unknown)
  bool figure_incomplete_ = false;  // the open figure started inside a restart gap
  bool open_across_gap_ = false;    // the open figure was open when a restart gap began
  // Couple states lost on the way (seq gaps of one writer) that belong to the open figure:
  // each missed state's stamp is placed between its neighbours' (the stream is periodic), so
  // a gap across the figure's start counts only the states stamped in [start, end), and the
  // states missed after the last one received before the end are counted at the end.
  bool have_couple_ = false;
  std::uint64_t last_couple_seq_ = 0;
  std::int64_t last_couple_stamp_ns_ = 0;
  std::int64_t couple_period_ns_ = 0;  // from the last two states received in a row (0: unknown)
  std::int64_t figure_start_ns_ = 0;
  eprosima::fastrtps::fixed_string<31> last_couple_source_;
  std::uint64_t figure_missed_ = 0;
  NodeEventResult lose(const msg::FigureEvent& e, const char* reason,
                       const FigureErrorAccumulator& open) noexcept;
};

}  // namespace dtr::coach
