// `dtr-coach run`: the DDS shell. Subscribes dtr/couple/state and dtr/lesson/figure, and
// publishes dtr/coach/gains and dtr/coach/feedback (reliable, transient local: a restarted
// face or controller gets the latest at once). All decisions are in CoachNode / Coach.
#include "coach_run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "coach_commands.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/coach/coach_input_order.hpp"
#include "dtr/coach/coach_journal.hpp"
#include "dtr/coach/coach_node.hpp"
#include "dtr/common/cli.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/topics.hpp"

namespace dtr::coach {
namespace {

// mkdir -p of the database's folder (the default lives under ~/.local/state/dtr).
void make_parent_dirs(const std::string& path) {
  for (std::size_t p = path.find('/', 1); p != std::string::npos; p = path.find('/', p + 1)) {
    ::mkdir(path.substr(0, p).c_str(), 0755);  // errors show when SQLite opens the file
  }
}

class CoachComponent : public Component {
 public:
  explicit CoachComponent(const RunOptions& o) : o_(o) {}
  const char* name() const noexcept override { return "coach"; }

  void configure() override {
    cfg_ = cli::load_config(o_.config, o_.mode);
    make_parent_dirs(o_.db);
    store_ = std::make_unique<CoachStore>(o_.db);
    node_ = std::make_unique<CoachNode>(cfg_, *store_, o_.student, wall_time_ns());
    journal_ = std::make_unique<CoachJournal>(*store_, node_->student().id);
    horizon_ns_ = store_->horizon_ns();
    recovered_ = journal_->load();
    const auto& s = node_->student();
    spdlog::info("student '{}' ({} practices, CPS {:.2f}), session {}, mode {}, database {}",
                 s.name, s.state.practices, s.state.cps.cps, node_->session_id(),
                 mode_name(cfg_.mode), o_.db);
  }

  void activate() override {
    CommonOptions common;
    common.domain = o_.domain;
    common.qos = o_.qos;
    common.security = o_.security;
    participant_ = std::make_unique<Participant>(common.dds(identity::kCoach));
    couple_ = participant_->make_reader<msg::CoupleState>(topics::kCoupleState);
    figures_ = participant_->make_reader<msg::FigureEvent>(topics::kFigureEvent);
    gains_w_ = participant_->make_writer<msg::AdmittanceGains>(topics::kGains);
    feedback_w_ = participant_->make_writer<msg::CoachFeedback>(topics::kFeedback);
    inputs_w_ = participant_->make_writer<msg::CoachStepInput>(topics::kCoachInputs);
    health_.emplace(*participant_, identity::kCoach, 0.0);
    // The health counters on dtr/health (names relied on by tools, the fault matrix, docs).
    using C = HealthCounter<CoachComponent>;
    static const C kHealthCounters[] = {
        {"practices_scored",
         [](const CoachComponent& c) noexcept { return static_cast<double>(c.node_->coach().session().scored); }},
        {"rejected_samples", [](const CoachComponent& c) noexcept { return static_cast<double>(c.node_->rejected_samples()); }},
        {"rejected_events", [](const CoachComponent& c) noexcept { return static_cast<double>(c.node_->rejected_events()); }},
        {"cps", [](const CoachComponent& c) noexcept { return static_cast<double>(c.node_->coach().student().cps.cps); }},
        {"couple_states_missed", [](const CoachComponent& c) noexcept { return static_cast<double>(c.couple_missed_); }},
        {"events_late", [](const CoachComponent& c) noexcept { return static_cast<double>(c.order_.late_events()); }},
        {"events_redelivered", [](const CoachComponent& c) noexcept { return static_cast<double>(c.redelivered_); }},
    };
    health_counters_ = HealthCounters<CoachComponent>(kHealthCounters);
    health_counters_.register_on(*health_);
    // Latched: the controller starts with this student's gains, the face with their CPS.
    node_->initial_outputs(wall_time_ns(), gains_, feedback_);
    // Starting: the events reader gets the controller's history (reliable) after the couple
    // reader gets live states (best effort); until it has matched for kStartSettleNs, inputs
    // are held for kStartWindowNs of stamps, so that a figure end or start delivered late by
    // the matching still comes before the couple states after it.
    default_window_ns_ = order_.window();
    order_.set_window(kStartWindowNs);
    recover();
    activated_ns_ = monotonic_ns();
    publish(true, true);
  }

  int run() override {
    ReadLoop loop;
    // Samples are taken from the DataReaders directly (not Reader::take, which drops an
    // invalid sample silently) so that CoachNode validates each one and says why.
    // Both topics go through `order_`, which releases them in stamp order, so which states
    // score a figure follows from the stamps, not from how the two topics interleaved.
    loop.on_data(couple_, [this] {
      eprosima::fastdds::dds::SampleInfo info;
      while (!loop_stop_ && couple_.raw()->take_next_sample(&couple_in_, &info) ==
                                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (restart_check_) check_restart_gap(couple_in_);
        const std::int64_t j0 = monotonic_ns();
        if (!journaled(journal_->add(couple_in_))) break;
        slow("journaling a couple state", j0);
        count_missed(couple_in_.header().seq());
        while (!order_.push(couple_in_, monotonic_ns())) handle_next(true);  // full: the oldest first
        while (!loop_stop_ && handle_next(false)) {
        }
      }
    });
    loop.on_data(figures_, [this] {
      eprosima::fastdds::dds::SampleInfo info;
      while (!loop_stop_ && figures_.raw()->take_next_sample(&event_in_, &info) ==
                                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (!fresh_event(event_in_)) continue;
        if (!journaled(journal_->add(event_in_))) break;
        remember(event_in_);
        while (!order_.push(event_in_, monotonic_ns())) handle_next(true);
      }
    });
    loop.run(std::chrono::milliseconds(200),
             [this] { return !StopSignal::requested() && !loop_stop_; },
             [this] { report(); });
    // Stopping: the events still held are scored with the couple states that came (nothing
    // learned is lost).
    if (!failed_) flush_held();
    if (failed_) return 1;
    return 0;
  }

  void deactivate() noexcept override {
    if (node_) {
      const StoreStatus s = node_->finish(wall_time_ns());
      if (!s.ok) spdlog::error("{}", s.error);
    }
    if (health_) {
      health_->set_state(msg::LC_FINALIZED);
      health_->maybe_publish(wall_time_ns(), true);
    }
  }

 private:
  // Rebuilds what the node had before it was killed: every input journaled since the last
  // stored figure end, handled again in the order it was taken (a figure end among them that
  // was stored already is recognised by its identity and not scored twice).
  void recover() {
    std::size_t couples = 0, events = 0;
    for (const CoachJournal::Entry& e : recovered_) {
      if (e.kind == CoachJournal::kCoupleState) {
        ++couples;
        const auto& h = e.couple.header();
        // The couple period, from the last two journaled states of one writer.
        if (have_ref_ && h.source() == ref_.source() && h.seq() > ref_.seq() && h.stamp_ns() > ref_.stamp_ns()) {
          ref_period_ns_ = (h.stamp_ns() - ref_.stamp_ns()) / static_cast<std::int64_t>(h.seq() - ref_.seq());
        }
        ref_ = h;
        have_ref_ = true;
        while (!order_.push(e.couple, monotonic_ns())) handle_next(true);
      } else {
        ++events;
        remember(e.event);
        const bool marker = e.event.kind() == kRestartGapKind;
        while (!(marker ? order_.push_sorted(e.event, monotonic_ns())
                        : order_.push(e.event, monotonic_ns()))) {
          handle_next(true);
        }
      }
      while (!loop_stop_ && handle_next(false)) {
      }
    }
    if (!recovered_.empty()) {
      spdlog::info("recovered {} couple state(s) and {} figure event(s) from the inbox; figure {}",
                   couples, events, node_->coach().figure_open() ? "open" : "none open");
    }
    recovered_.clear();
    recovered_.shrink_to_fit();
  }

  // The first couple state after a (re)start: were couple states missed since the last one
  // journaled? If so, a marker goes into the stream at the last journaled stamp, so that a
  // figure open across the gap (or starting in it) is recorded lost, not scored from part.
  void check_restart_gap(const msg::CoupleState& c) {
    const auto& h = c.header();
    if (have_ref_ && h.seq() == ref_.seq() + 1 && h.source() == ref_.source()) {
      restart_check_ = false;  // nothing missed
      return;
    }
    if (!have_ref_ && !have_first_ && h.seq() == 1) {
      restart_check_ = false;  // the writer's first state (seq starts at 1): none came before
      return;
    }
    if (!have_ref_ && !have_first_) {
      // Nothing journaled: the couple period comes from the first two states received (the
      // marker then says which figure starts could have missed some of them).
      first_ = h;
      have_first_ = true;
      return;
    }
    restart_check_ = false;
    std::int64_t period = ref_period_ns_;
    std::int64_t to = h.stamp_ns();
    if (!have_ref_) {
      to = first_.stamp_ns();
      period = (h.source() == first_.source() && h.seq() > first_.seq() && h.stamp_ns() > first_.stamp_ns())
                   ? (h.stamp_ns() - first_.stamp_ns()) / static_cast<std::int64_t>(h.seq() - first_.seq())
                   : 0;
    }
    msg::FigureEvent m;
    m.kind(kRestartGapKind);
    m.header().stamp_ns(first_missed_ns());
    m.header().seq(static_cast<std::uint64_t>(to));
    m.figure_index(static_cast<std::uint32_t>(std::clamp<std::int64_t>(period, 0, 4'000'000'000)));
    m.header().source("dtr-coach:restart-gap");
    push_marker(m);
    if (have_ref_) {
      spdlog::info("restart: couple states from seq {} to {} not received (the coach was not running)",
                   ref_.seq() + 1, h.seq() == 0 ? 0 : h.seq() - 1);
    }
  }

  // Flushing without a couple state since the restart: whether states were missed is unknown,
  // so any figure open at the last journaled state or starting after it counts as incomplete.
  void flush_held() {
    if (restart_check_ && order_.held() > 0) {
      restart_check_ = false;
      msg::FigureEvent m;
      m.kind(kRestartGapKind);
      m.header().stamp_ns(first_missed_ns());
      m.header().seq(static_cast<std::uint64_t>(have_first_ ? first_.stamp_ns()
                                                            : std::numeric_limits<std::int64_t>::max()));
      m.header().source("dtr-coach:restart-gap");
      push_marker(m);
    }
    while (!loop_stop_ && handle_next(true)) {
    }
  }

  // Stamp of the first couple state after the last journaled one (its period later), or the
  // earliest stamp there is when nothing was journaled.
  std::int64_t first_missed_ns() const {
    if (!have_ref_) return std::numeric_limits<std::int64_t>::min() + 1;
    return ref_.stamp_ns() + std::max<std::int64_t>(1, ref_period_ns_);
  }

  void push_marker(const msg::FigureEvent& m) {
    if (!journaled(journal_->add(m))) return;
    while (!order_.push_sorted(m, monotonic_ns())) handle_next(true);
  }

  // A figure event taken from DDS: false for a beat (not used), for one stamped before the
  // last stored figure end (the controller's history redelivered to a restarted coach) and
  // for one taken already (journaled before a restart).
  bool fresh_event(const msg::FigureEvent& e) {
    if (e.kind() == msg::FIGURE_BEAT) return false;
    if (e.header().stamp_ns() < horizon_ns_) {
      ++redelivered_;
      return false;
    }
    for (const auto& k : recent_) {
      if (k.valid && k.seq == e.header().seq() && k.stamp_ns == e.header().stamp_ns() &&
          k.kind == e.kind() && k.source == e.header().source()) {
        ++redelivered_;
        return false;
      }
    }
    return true;
  }
  void remember(const msg::FigureEvent& e) {
    EventKey& k = recent_[next_key_++ % recent_.size()];
    k.valid = true;
    k.seq = e.header().seq();
    k.stamp_ns = e.header().stamp_ns();
    k.kind = e.kind();
    k.source = e.header().source();
  }

  // The node is one thread: a slow disk (an fsync of the practice transaction) holds the
  // couple states back in the DDS reader, whose history (64) then overflows. Say so.
  void slow(const char* what, std::int64_t since) {
    const std::int64_t ms = (monotonic_ns() - since) / 1'000'000;
    if (ms >= 100) spdlog::warn("{} took {} ms (the disk is slow; couple states may be lost)", what, ms);
  }

  bool journaled(const StoreStatus& s) {
    if (s.ok) return true;
    // Coaching on without the journal would lose inputs on a crash: stop, loudly.
    std::fprintf(stderr, "dtr-coach: error: %s\n", s.error.c_str());
    failed_ = true;
    loop_stop_ = true;
    return false;
  }

  // Inputs no longer needed to rebuild the node: everything stamped before the open figure's
  // start (none open: before the newest input handled).
  void prune() {
    const std::int64_t p = node_->coach().figure_open() ? node_->coach().open_figure_state().start_ns()
                                                        : order_.last_released();
    if (p == std::numeric_limits<std::int64_t>::min() || p <= pruned_at_) return;
    pruned_at_ = p;
    const StoreStatus s = store_->prune_inbox(node_->student().id, p);
    if (!s.ok) spdlog::warn("{}", s.error);
  }

  void handle_event(bool& stop) {
    const std::int64_t e0 = monotonic_ns();
    const NodeEventResult r = node_->on_figure_event(figure_sample_, gains_, feedback_);
    slow(r.scored ? "storing a practice" : "handling a figure event", e0);
    if (r.duplicate) {
      spdlog::info("figure end stamped {} redelivered: stored already, not scored again",
                   figure_sample_.header().stamp_ns());
    }
    if (r.lost) {
      spdlog::warn("figure end stamped {} ({}) not scored, recorded in figure_losses: {}",
                   figure_sample_.header().stamp_ns(), figure_sample_.figure_index(), r.rejected);
      if (!r.store.ok) {
        std::fprintf(stderr, "dtr-coach: error: %s\n", r.store.error.c_str());
        failed_ = true;
        stop = true;
      }
    } else if (r.rejected) {
      last_rejection(r.rejected);
    }
    if (r.scored) {
      const auto& f = feedback_;
      spdlog::info("practice {}: {} n {} error {:.3f} -> {} CPS {:.2f} ({}) Kd {:.2f} {:.2f} {:.2f} "
                   "Kf {:.4f} accuracy {:.3f}",
                   node_->coach().student().practices, dtr::figure_name(figure_sample_.figure()),
                   f.practice_count(), f.error(), zone_name(static_cast<Zone>(f.online_zone() - 1)),
                   f.cps(), zone_name(static_cast<Zone>(f.colour() - 1)), gains_.kd()[0],
                   gains_.kd()[1], gains_.kd()[2], gains_.kf()[0], f.accuracy());
      publish(true, true);
      if (!r.store.ok) {
        // Coaching on without a record would lose the student's history: stop, loudly.
        std::fprintf(stderr, "dtr-coach: error: %s\n", r.store.error.c_str());
        failed_ = true;
        stop = true;
      }
    }
    if (r.session_end) {
      spdlog::info("lesson end: accuracy {:.3f}, CPS {:.2f}", feedback_.accuracy(),
                   feedback_.cps());
      publish(false, true);
    }
  }

  void publish(bool gains, bool feedback) {
    if (gains) {
      if (const char* e = gains_w_.write(gains_)) spdlog::error("dtr/coach/gains: {}", e);
    }
    if (feedback) {
      if (const char* e = feedback_w_.write(feedback_)) spdlog::error("dtr/coach/feedback: {}", e);
    }
  }

  // Transient local alone is not enough: a reader that matches while a sample is being
  // written (both sides starting together) can miss it (measured with Fast DDS 2.9 on the
  // loopback profile: about 1 start in 4). So when a new reader matches, the latest gains
  // and feedback are written again, 250 ms later (time for the reader side to match too).
  void republish_for_new_readers() {
    const std::size_t matched = gains_w_.matched() + feedback_w_.matched();
    const std::int64_t now = wall_time_ns();
    if (matched > last_matched_) republish_at_ns_ = now + 250'000'000;
    last_matched_ = matched;
    if (republish_at_ns_ != 0 && now >= republish_at_ns_) {
      republish_at_ns_ = 0;
      publish(true, true);
    }
  }

  // Couple state comes at up to 1 kHz: log the first rejection of a kind, then every 1000th.
  void sample_rejected(const char* why) {
    if (why != last_sample_reason_ || node_->rejected_samples() % 1000 == 0) {
      spdlog::warn("couple state rejected (not scored, {} so far): {}",
                   node_->rejected_samples(), why);
      last_sample_reason_ = why;
    }
    if (health_) health_->set_last_error(why);
  }

  void last_rejection(const char* why) {
    spdlog::warn("input rejected (not scored): {}", why);
    if (health_) health_->set_last_error(why);
  }

  // The next input `order_` releases (any held one with `flush`); false: none. Each one the
  // node handles goes out on dtr/coach/inputs first (dtr-replay --regression feeds the
  // coach core exactly these, in this order).
  bool handle_next(bool flush) {
    switch (order_.next(couple_sample_, figure_sample_, flush)) {
      case CoachInputOrder::Kind::couple_state:
        input_msg_.kind(msg::COACH_INPUT_COUPLE);
        input_msg_.couple_state(couple_sample_);
        write_input();
        if (const char* why = node_->on_couple_state(couple_sample_)) sample_rejected(why);
        return true;
      case CoachInputOrder::Kind::figure_event:
        input_msg_.kind(msg::COACH_INPUT_EVENT);
        input_msg_.figure_event(figure_sample_);
        write_input();
        handle_event(loop_stop_);
        return true;
      case CoachInputOrder::Kind::none:
        break;
    }
    return false;
  }

  void write_input() {
    input_msg_.header().stamp_ns(wall_time_ns());
    if (const char* e = inputs_w_.write(input_msg_)) {
      spdlog::warn("dtr/coach/inputs: {}", e);
      if (health_) health_->set_last_error(e);
    }
  }

  // A couple state's seq counts the controller's decimated steps: a gap is a sample this
  // reader lost (best effort) that a recorder may have, so a replay would score it.
  void count_missed(std::uint64_t seq) {
    if (last_couple_seq_ != 0 && seq > last_couple_seq_ + 1) {
      couple_missed_ += seq - last_couple_seq_ - 1;
      spdlog::warn("couple states seq {}..{} lost on the way ({} so far)", last_couple_seq_ + 1,
                   seq - 1, couple_missed_);
    }
    last_couple_seq_ = seq;
  }

  void report() {
    republish_for_new_readers();
    // No couple state has reached a held event's stamp for a while (the controller stopped
    // publishing): score it with what came.
    // After a (re)start the couple states come once DDS has matched (up to seconds on a busy
    // machine): the inputs rebuilt from the inbox wait for the first one (it tells whether
    // states were missed) up to kRestartHoldNs, not only kHoldTimeoutNs.
    const std::int64_t now = monotonic_ns();
    if (starting_) {
      if (figures_.matched() == 0) {
        events_matched_ns_ = 0;
      } else if (events_matched_ns_ == 0) {
        events_matched_ns_ = now;
      }
      if ((events_matched_ns_ != 0 && now - events_matched_ns_ > kStartSettleNs) ||
          now - activated_ns_ > kRestartHoldNs) {
        starting_ = false;
        order_.set_window(default_window_ns_);
        while (!loop_stop_ && handle_next(false)) {
        }
      }
    }
    if (order_.waited(now) > CoachInputOrder::kHoldTimeoutNs &&
        (!(restart_check_ || starting_) || now - activated_ns_ > kRestartHoldNs)) {
      spdlog::info("couple states stopped: handling the {} held input(s)", order_.held());
      flush_held();
    }
    prune();
    if (!health_) return;
    health_->set_state(msg::LC_ACTIVE);
    health_counters_.publish(*health_, *this);
    health_->maybe_publish(wall_time_ns());
  }

  RunOptions o_;
  CoachConfig cfg_{};
  std::unique_ptr<CoachStore> store_;
  std::unique_ptr<CoachNode> node_;
  std::unique_ptr<CoachJournal> journal_;
  std::vector<CoachJournal::Entry> recovered_;
  std::int64_t horizon_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t pruned_at_ = std::numeric_limits<std::int64_t>::min();
  static constexpr std::int64_t kRestartHoldNs = 5'000'000'000;
  static constexpr std::int64_t kStartWindowNs = 1'000'000'000;
  static constexpr std::int64_t kStartSettleNs = 500'000'000;
  std::int64_t default_window_ns_ = 0;
  std::int64_t events_matched_ns_ = 0;
  bool starting_ = true;
  std::int64_t activated_ns_ = 0;
  bool restart_check_ = true;
  bool have_ref_ = false;
  std::int64_t ref_period_ns_ = 0;
  bool have_first_ = false;   // nothing journaled: the first couple state received
  msg::SampleHeader first_;
  msg::SampleHeader ref_;
  struct EventKey {
    bool valid = false;
    std::uint64_t seq = 0;
    std::int64_t stamp_ns = 0;
    std::uint8_t kind = 0;
    eprosima::fastrtps::fixed_string<31> source;
  };
  std::array<EventKey, 64> recent_{};
  std::size_t next_key_ = 0;
  std::uint64_t redelivered_ = 0;
  std::unique_ptr<Participant> participant_;
  Reader<msg::CoupleState> couple_;
  Reader<msg::FigureEvent> figures_;
  Writer<msg::AdmittanceGains> gains_w_;
  Writer<msg::CoachFeedback> feedback_w_;
  Writer<msg::CoachStepInput> inputs_w_;
  msg::CoachStepInput input_msg_;
  std::optional<HealthReporter> health_;
  HealthCounters<CoachComponent> health_counters_;
  CoachInputOrder order_;
  std::uint64_t last_couple_seq_ = 0;
  std::uint64_t couple_missed_ = 0;
  msg::CoupleState couple_in_;
  msg::CoupleState couple_sample_;
  msg::FigureEvent event_in_;
  msg::FigureEvent figure_sample_;
  msg::AdmittanceGains gains_;
  msg::CoachFeedback feedback_;
  const char* last_sample_reason_ = nullptr;
  std::size_t last_matched_ = 0;
  std::int64_t republish_at_ns_ = 0;
  bool loop_stop_ = false;
  bool failed_ = false;
};

}  // namespace

int run_coach_node(const RunOptions& options) {
  CoachComponent c(options);
  return run_component(c);
}

}  // namespace dtr::coach
