// The node logic of `dtr-coach run` without DDS: IDL samples in, IDL samples out, history
// in the store; bad input is rejected with a reason and never scored.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>

#include "dtr/coach/coach_node.hpp"
#include "dtr/testing/malloc_counter.hpp"

namespace dtr::coach {
namespace {

class CoachNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dtr-coach-node-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    db_ = std::string(tmpl) + "/coach.sqlite";
  }
  static msg::FigureEvent event(msg::FigureEventKind kind, msg::Figure f, std::int64_t t) {
    msg::FigureEvent e;
    e.header().stamp_ns(t);
    e.kind(kind);
    e.figure(f);
    return e;
  }
  // A couple state whose x error is dx m/s: E = 100 dx / 3 cm/s.
  static msg::CoupleState state(double dx, std::int64_t t) {
    msg::CoupleState s;
    s.header().stamp_ns(t);
    s.figure(msg::FIG_FORWARD);
    std::array<double, 7> xd{}, x{};
    xd[0] = 0.2;
    x[0] = 0.2 - dx;
    s.xd_dot(xd);
    s.x_dot(x);
    return s;
  }
  std::string db_;
  CoachConfig cfg_ = CoachConfig::paper_defaults();
  msg::AdmittanceGains gains_;
  msg::CoachFeedback feedback_;
};

TEST_F(CoachNodeTest, ScoresAFigureAndPublishesGainsAndFeedback) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ana", 1000);
  node.initial_outputs(1000, gains_, feedback_);
  EXPECT_EQ(gains_.student_id(), "ana");
  EXPECT_TRUE(gains_.adaptive());
  EXPECT_DOUBLE_EQ(gains_.kd()[0], 123.75);  // no history: G = 0.5
  EXPECT_EQ(gains_.kd()[3], 0.0);            // upper body not adapted
  EXPECT_EQ(feedback_.online_zone(), msg::ZONE_NONE);
  EXPECT_EQ(feedback_.colour(), msg::ZONE_YELLOW);

  ASSERT_FALSE(node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 2000), gains_,
                                    feedback_).scored);
  // dx = 0.09 m/s -> E = 9/3 = 3 cm/s on every sample: blue at n = 0 (L1 = 3.5).
  for (int k = 0; k < 100; ++k) EXPECT_EQ(node.on_couple_state(state(0.09, 2000 + k)), nullptr);
  const NodeEventResult r =
      node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 3000), gains_, feedback_);
  ASSERT_TRUE(r.scored);
  ASSERT_TRUE(r.store.ok) << r.store.error;
  EXPECT_EQ(r.rejected, nullptr);
  EXPECT_EQ(feedback_.figure(), msg::FIG_FORWARD);
  EXPECT_EQ(feedback_.practice_count(), 0u);
  EXPECT_NEAR(feedback_.error(), 3.0, 1e-9);
  EXPECT_EQ(feedback_.online_zone(), msg::ZONE_BLUE);
  EXPECT_NEAR(feedback_.cps(), 0.6, 1e-12);
  EXPECT_EQ(feedback_.zone_limits()[0], 3.5);
  EXPECT_NEAR(feedback_.learning_gain(), 0.506, 1e-12);
  EXPECT_NEAR(gains_.kd()[0], 123.675, 1e-9);  // worked in coach_core_test
  EXPECT_NEAR(gains_.kd()[2], 93.675, 1e-9);
  EXPECT_NEAR(gains_.kf()[1], 0.98988, 1e-12);
  EXPECT_EQ(gains_.header().stamp_ns(), 3000);
  EXPECT_EQ(store.practice_count(), 1);

  EXPECT_TRUE(node.on_figure_event(event(msg::LESSON_END, msg::FIG_NONE, 4000), gains_,
                                   feedback_).session_end);
  EXPECT_TRUE(feedback_.session_end());
  EXPECT_TRUE(node.finish(5000).ok);
}

TEST_F(CoachNodeTest, BadInputIsRejectedWithAReasonAndNeverScored) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ben", 0);
  // An event for an unknown figure id.
  NodeEventResult r = node.on_figure_event(event(msg::FIGURE_START, 7, 10), gains_, feedback_);
  EXPECT_STREQ(r.rejected, "figure out of range");
  r = node.on_figure_event(event(msg::FIGURE_START, msg::FIG_NONE, 10), gains_, feedback_);
  EXPECT_STREQ(r.rejected, "figure event without a figure");
  r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_CCLF, 11), gains_, feedback_);
  EXPECT_STREQ(r.rejected, "figure end without a figure start");
  // NaN in the couple state during a figure.
  ASSERT_EQ(node.on_figure_event(event(msg::FIGURE_START, msg::FIG_CCLF, 12), gains_, feedback_)
                .rejected, nullptr);
  msg::CoupleState bad = state(0.03, 13);
  auto x = bad.x_dot();
  x[1] = std::nan("");
  bad.x_dot(x);
  EXPECT_STREQ(node.on_couple_state(bad), "x_dot not finite");
  // Only NaN samples: the figure has nothing to score.
  r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_CCLF, 14), gains_, feedback_);
  EXPECT_FALSE(r.scored);
  EXPECT_STREQ(r.rejected, "figure ended without any valid couple state");
  EXPECT_EQ(node.rejected_samples(), 1u);
  EXPECT_EQ(node.rejected_events(), 4u);
  EXPECT_EQ(node.coach().student().practices, 0u);
  EXPECT_EQ(store.practice_count(), 0);
}

TEST_F(CoachNodeTest, ReturningStudentAndOwnBaseline) {
  {
    CoachStore store(db_);
    CoachNode node(cfg_, store, "cy", 0);
    for (int i = 0; i < 5; ++i) {
      node.on_figure_event(event(msg::FIGURE_START, msg::FIG_CCRF, 10 * i), gains_, feedback_);
      node.on_couple_state(state(0.03, 10 * i + 1));
      ASSERT_TRUE(node.on_figure_event(event(msg::FIGURE_END, msg::FIG_CCRF, 10 * i + 2), gains_,
                                       feedback_).store.ok);
    }
    store.set_baseline(node.student().id, Gains{{90.0, 91.0, 55.0}, 0.97});
  }
  CoachStore store(db_);
  CoachConfig constant = cfg_;
  constant.mode = CoachMode::constant;
  CoachNode node(constant, store, "cy", 100);
  EXPECT_EQ(node.coach().student().practices, 5u);
  EXPECT_EQ(node.coach().student().figures[figure_index(Figure::ccrf)].practices, 5u);
  node.initial_outputs(100, gains_, feedback_);
  EXPECT_FALSE(gains_.adaptive());
  EXPECT_EQ(gains_.kd()[1], 91.0);  // the student's own constant gains
  EXPECT_EQ(gains_.kf()[0], 0.97);
  EXPECT_NEAR(feedback_.cps(), 5 * 0.6, 1e-12);  // 5 blue figures (E = 1 cm/s)
}

TEST_F(CoachNodeTest, CoupleStatePathDoesNotAllocate) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "dee", 0);
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_BACKWARD, 0), gains_, feedback_);
  const msg::CoupleState s = state(0.05, 1);
  dtr::testing::MallocCounter counter;
  for (int k = 0; k < 10000; ++k) (void)node.on_couple_state(s);
  EXPECT_EQ(counter.count(), 0u);
}

// Issue 15 item 5: a figure end redelivered (the controller's transient-local history after a
// restart of the coach) is stored once, in the same session or in the next one.
TEST_F(CoachNodeTest, RedeliveredFigureEndIsStoredOnce) {
  CoachStore store(db_);
  auto end = event(msg::FIGURE_END, msg::FIG_FORWARD, 3000);
  end.header().source("dtr-admittance");
  {
    CoachNode node(cfg_, store, "ana", 1000);
    node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 2000), gains_, feedback_);
    for (int k = 0; k < 10; ++k) node.on_couple_state(state(0.09, 2000 + k));
    const NodeEventResult r = node.on_figure_event(end, gains_, feedback_);
    ASSERT_TRUE(r.scored);
    ASSERT_TRUE(r.store.ok) << r.store.error;
    // The same end again, with or without a start: recognised, nothing scored.
    node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 2000), gains_, feedback_);
    for (int k = 0; k < 10; ++k) node.on_couple_state(state(0.09, 2000 + k));
    const NodeEventResult again = node.on_figure_event(end, gains_, feedback_);
    EXPECT_TRUE(again.duplicate);
    EXPECT_FALSE(again.scored);
    EXPECT_FALSE(node.coach().figure_open());
  }
  CoachNode restarted(cfg_, store, "ana", 5000);
  EXPECT_EQ(restarted.student().state.practices, 1u);
  const NodeEventResult r = restarted.on_figure_event(end, gains_, feedback_);
  EXPECT_TRUE(r.duplicate);
  EXPECT_EQ(store.practice_count(), 1);
  EXPECT_TRUE(store.losses().empty());
  // Another writer's end at the same stamp is another figure end.
  auto other = end;
  other.header().source("dtr-admittance-2");
  restarted.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 2000), gains_, feedback_);
  restarted.on_couple_state(state(0.09, 2000));
  EXPECT_TRUE(restarted.on_figure_event(other, gains_, feedback_).scored);
  EXPECT_EQ(store.practice_count(), 2);
  EXPECT_TRUE(store.verify().empty());
}

// A figure end that cannot be scored is recorded in figure_losses with its reason, once.
TEST_F(CoachNodeTest, UnscoredFigureEndIsRecordedAsALossOnce) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ana", 1000);
  auto end = event(msg::FIGURE_END, msg::FIG_CCLF, 3000);
  end.header().source("dtr-admittance");
  end.figure_index(7);
  NodeEventResult r = node.on_figure_event(end, gains_, feedback_);  // no start
  EXPECT_TRUE(r.lost);
  ASSERT_TRUE(r.store.ok) << r.store.error;
  r = node.on_figure_event(end, gains_, feedback_);
  EXPECT_TRUE(r.duplicate);
  const auto losses = store.losses();
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_EQ(losses[0].reason, "figure end without a figure start");
  EXPECT_EQ(losses[0].id.source, "dtr-admittance");
  EXPECT_EQ(losses[0].id.stamp_ns, 3000);
  EXPECT_EQ(losses[0].id.figure_index, 7);
  EXPECT_EQ(losses[0].figure, msg::FIG_CCLF);
  EXPECT_FALSE(losses[0].has_start);
  EXPECT_EQ(store.horizon_ns(), 3000);
}

// The restart-gap marker: a figure open across it, or starting before the first couple
// state received after it, is recorded lost (not scored from part of its states); one that
// starts after it is scored.
TEST_F(CoachNodeTest, FigureAcrossARestartGapIsRecordedIncomplete) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ana", 1000);
  auto marker = [](std::int64_t from, std::int64_t to) {
    msg::FigureEvent m;
    m.kind(kRestartGapKind);
    m.header().stamp_ns(from + 1);
    m.header().seq(static_cast<std::uint64_t>(to));
    return m;
  };
  // Open across the gap.
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 100), gains_, feedback_);
  node.on_couple_state(state(0.09, 100));
  node.on_figure_event(marker(100, 500), gains_, feedback_);
  node.on_couple_state(state(0.09, 500));
  NodeEventResult r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 600), gains_, feedback_);
  EXPECT_TRUE(r.lost);
  EXPECT_FALSE(r.scored);
  // Starting inside the gap (before the first state received after it).
  node.on_figure_event(marker(700, 900), gains_, feedback_);
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 800), gains_, feedback_);
  node.on_couple_state(state(0.09, 900));
  r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 1000), gains_, feedback_);
  EXPECT_TRUE(r.lost);
  // Ending at the stamp of the first state missed: it has all of its own states ([start, end)).
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 1010), gains_, feedback_);
  node.on_couple_state(state(0.09, 1010));
  node.on_figure_event(marker(1019, 1090), gains_, feedback_);  // first missed: 1020
  r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 1020), gains_, feedback_);
  EXPECT_TRUE(r.scored);
  // Starting at the first state after the gap: complete.
  node.on_figure_event(marker(1100, 1300), gains_, feedback_);
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 1300), gains_, feedback_);
  node.on_couple_state(state(0.09, 1300));
  r = node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 1400), gains_, feedback_);
  EXPECT_TRUE(r.scored);
  const auto losses = store.losses();
  ASSERT_EQ(losses.size(), 2u);
  EXPECT_NE(losses[0].reason.find("not running for part of this figure"), std::string::npos);
  EXPECT_TRUE(losses[0].has_start);
  EXPECT_EQ(losses[0].start_ns, 100);
  EXPECT_EQ(losses[0].samples, 2u);
  EXPECT_EQ(store.practice_count(), 2);
}

// A couple state lost on the way while the node runs is not a restart: the figure is scored
// from the states that came, and the practice row says how many were missed.
TEST_F(CoachNodeTest, PracticeRecordsCoupleStatesLostOnTheWay) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ana", 1000);
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 100), gains_, feedback_);
  for (std::uint64_t seq : {1u, 2u, 5u, 6u, 9u}) {
    auto s = state(0.09, 100 + static_cast<std::int64_t>(seq));
    s.header().seq(seq);
    s.header().source("dtr-admittance");
    node.on_couple_state(s);
  }
  // The end at the stamp of the state after the last one (110): none missed at the tail.
  ASSERT_TRUE(node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 110), gains_, feedback_).scored);
  const auto rows = store.practices(node.student().id);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].result.samples, 5u);
  EXPECT_EQ(rows[0].result.missed, 4u);
}

// A loss across a figure's start counts only the states stamped from the start on (the ones
// before it are the idle stream's or the previous figure's), and states missed after the last
// one received before the end are counted at the end (coach_kill once saw 70 of 58 states, and
// another time 39 of 41, under load).
TEST_F(CoachNodeTest, CoupleStatesLostAcrossTheFigureEdgesAreCountedForTheFigureTheyBelongTo) {
  CoachStore store(db_);
  CoachNode node(cfg_, store, "ana", 1000);
  auto send = [&](std::uint64_t seq) {
    auto s = state(0.09, 10 * static_cast<std::int64_t>(seq));  // seq n at stamp 10 n
    s.header().seq(seq);
    s.header().source("dtr-admittance");
    node.on_couple_state(s);
  };
  for (std::uint64_t seq = 1; seq <= 5; ++seq) send(seq);  // idle, before the figure
  // Start at 100 (seq 10's stamp); seq 6..11 lost: 6..9 before the start, 10 and 11 its own.
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 100), gains_, feedback_);
  for (std::uint64_t seq = 12; seq <= 40; ++seq) send(seq);
  // seq 41..44 lost at the tail; the end at 450 (seq 45's stamp): [100, 450) holds 10..44.
  ASSERT_TRUE(node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 450), gains_, feedback_).scored);
  // The next state received after the end: its gap (41..45) is not the closed figure's again,
  // nor the next figure's, which starts after it.
  send(46);
  node.on_figure_event(event(msg::FIGURE_START, msg::FIG_FORWARD, 470), gains_, feedback_);
  for (std::uint64_t seq = 47; seq <= 60; ++seq) send(seq);
  ASSERT_TRUE(node.on_figure_event(event(msg::FIGURE_END, msg::FIG_FORWARD, 610), gains_, feedback_).scored);
  const auto rows = store.practices(node.student().id);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].result.samples, 29u);  // 12..40
  EXPECT_EQ(rows[0].result.missed, 6u);    // 10, 11 and 41..44
  EXPECT_EQ(rows[0].result.samples + rows[0].result.missed, 35u);  // 10..44
  EXPECT_EQ(rows[1].result.samples, 14u);  // 47..60
  EXPECT_EQ(rows[1].result.missed, 0u);
}

}  // namespace
}  // namespace dtr::coach
