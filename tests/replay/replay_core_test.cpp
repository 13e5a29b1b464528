// dtr-replay's core: the replay clock, the configuration, and the regression runner (with
// a stand-in core and with the coach's CoachNode): identical outputs pass, the first
// difference is named with its time, topic and field, start-up outputs are skipped,
// missing and extra outputs are reported, a truncated recording is compared up to its end.
#include <gtest/gtest.h>

#include "dtr/tools/sample_header.hpp"

#include <cstdio>
#include <fstream>

#include "dtr/coach/coach_config.hpp"
#include "dtr/coach/coach_node.hpp"
#include "dtr/coach/coach_store.hpp"
#include "dtr/common/config.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/replay/coach_regression_core.hpp"
#include "dtr/replay/regression_runner.hpp"
#include "dtr/replay/replay_clock.hpp"
#include "dtr/replay/replay_config.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/type_registry.hpp"
#include "tool_test_support.hpp"

namespace dtr::replay {
namespace {

using tools::TypeRegistry;

TEST(ReplayClock, PacesByRateAndPlacesLoopsBackToBack) {
  ReplayClock real(1.0);
  real.start(1000, 5000);
  EXPECT_EQ(real.due_ns(5000), 1000);
  EXPECT_EQ(real.due_ns(6000), 2000);
  ReplayClock fast(4.0);
  fast.start(0, 0);
  EXPECT_EQ(fast.due_ns(4000), 1000);
  fast.next_loop(8000, 0);
  EXPECT_EQ(fast.due_ns(0), 2000);  // second pass starts after the first one's 2 us
  ReplayClock max(0.0);
  max.start(77, 0);
  EXPECT_FALSE(max.paced());
  EXPECT_EQ(max.due_ns(1000000), 77);
  ReplayClock half(0.5);
  half.start(0, 100);
  EXPECT_EQ(half.due_ns(50), 0);  // before the start: due at once
  EXPECT_EQ(half.due_ns(600), 1000);
}

TEST(ReplayConfig, ShippedFileLoadsAndBadValuesAreNamed) {
  const ReplayConfig c = ReplayConfig::load_file(std::string(DTR_CONFIG_DIR) + "/replay.yaml");
  ASSERT_EQ(c.regression.cores.size(), 2u);
  EXPECT_EQ(c.regression.cores[0], "coach");
  EXPECT_EQ(c.regression.cores[1], "admittance");
  auto yaml = [](const std::string& cores, const std::string& student) {
    return "wait_for_readers_s: 1\nlinger_s: 1\nloop_gap_s: 0\nregression:\n  cores: [" + cores +
           "]\n  ignore_fields: []\n  coach_config: \"\"\n  coach_mode: \"\"\n  student: " + student +
           "\n  admittance_config: \"\"\n  admittance_lesson: \"\"\n";
  };
  EXPECT_NO_THROW(ReplayConfig::from_node(ConfigNode::from_string(yaml("coach, admittance", "x"), "<t>")));
  try {
    ReplayConfig::from_node(ConfigNode::from_string(yaml("face", "x"), "<t>"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("regression.cores"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("face"), std::string::npos) << e.what();
  }
  try {
    ReplayConfig::from_node(ConfigNode::from_string(yaml("admittance", "\"\""), "<t>"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("regression.student"), std::string::npos) << e.what();
  }
}

// A recording of samples with their schemas and channels.
class Recorder {
 public:
  explicit Recorder(const std::string& path) {
    mcap::WriterOptions o;
    o.chunk_size = 2048;
    w_.open(path, o);
  }
  template <typename T>
  void add(const char* topic, const T& sample, std::uint64_t log_time) {
    const tools::TypeInfo* t = TypeRegistry::instance().by_topic(topic);
    auto it = ch_.find(topic);
    if (it == ch_.end()) {
      it = ch_.emplace(topic, w_.add_channel(w_.add_schema(t->name, "omgidl", t->schema), topic, "cdr", {})).first;
    }
    std::vector<std::uint8_t> b;
    ASSERT_TRUE(tools::serialize_payload(sample, b));
    ASSERT_TRUE(w_.write_message(it->second, 0, log_time, log_time, b.data(), b.size()));
  }
  void close() { ASSERT_TRUE(w_.close()); }

 private:
  mcap::McapWriter w_;
  std::map<std::string, std::uint16_t> ch_;
};

// Stand-in core: every FIGURE_END on dtr/lesson/figure produces one CoachFeedback whose
// cps is 1.5 x the figure index.
class FakeCore : public RegressionCore {
 public:
  const char* name() const noexcept override { return "fake"; }
  const std::vector<std::string>& input_topics() const noexcept override { return in_; }
  const std::vector<std::string>& output_topics() const noexcept override { return out_; }
  void feed(const std::string&, std::uint64_t, const std::uint8_t* d, std::size_t n,
            std::vector<CoreOutput>& out) override {
    msg::FigureEvent e;
    ASSERT_TRUE(tools::deserialize_payload(d, n, e));
    if (e.kind() != msg::FIGURE_END) return;
    CoreOutput o;
    o.topic = "dtr/coach/feedback";
    ASSERT_TRUE(tools::serialize_payload(feedback(e.figure_index(), e.header().stamp_ns()), o.payload));
    out.push_back(std::move(o));
  }
  bool startup_output(const std::string&, const tools::Value& v) const override {
    return v.find("figure")->as_uint() == msg::FIG_NONE;
  }
  static msg::CoachFeedback feedback(std::uint32_t index, std::int64_t stamp) {
    msg::CoachFeedback f;
    f.header().stamp_ns(stamp);
    f.header().seq(index + 100);  // bookkeeping: ignored by the comparison
    f.header().source("the-node");
    f.figure(msg::FIG_FORWARD);
    f.cps(1.5 * index);
    f.accuracy(0.5);
    return f;
  }

 private:
  std::vector<std::string> in_{"dtr/lesson/figure"};
  std::vector<std::string> out_{"dtr/coach/feedback"};
};

msg::FigureEvent end_event(std::uint32_t index, std::int64_t stamp) {
  msg::FigureEvent e;
  e.header().stamp_ns(stamp);
  e.kind(msg::FIGURE_END);
  e.figure(msg::FIG_FORWARD);
  e.figure_index(index);
  return e;
}

// Writes a lesson of `n` figure ends with the fake core's outputs; `edit` may change them.
std::string lesson(const std::string& dir, int n, const std::function<void(int, msg::CoachFeedback&, bool&)>& edit,
                   bool startup = true) {
  const std::string path = dir + "/l" + std::to_string(std::rand()) + ".mcap";
  Recorder r(path);
  const std::uint64_t t0 = 1000000000000ull;
  if (startup) {
    msg::CoachFeedback s = FakeCore::feedback(0, 1);
    s.figure(msg::FIG_NONE);
    r.add("dtr/coach/feedback", s, t0);
  }
  for (int k = 0; k < n; ++k) {
    const std::uint64_t t = t0 + static_cast<std::uint64_t>(k + 1) * 1000000000ull;
    r.add("dtr/lesson/figure", end_event(static_cast<std::uint32_t>(k), static_cast<std::int64_t>(t)), t);
    msg::CoachFeedback f = FakeCore::feedback(static_cast<std::uint32_t>(k), static_cast<std::int64_t>(t));
    f.header().seq(static_cast<std::uint64_t>(k) + 1);
    f.header().source("coach");
    bool keep = true;
    edit(k, f, keep);
    if (keep) r.add("dtr/coach/feedback", f, t + 2000000);
  }
  r.close();
  return path;
}

RegressionResult run_fake(const std::string& path) {
  mcap::McapReader reader;
  reader.open(path);
  std::vector<std::unique_ptr<RegressionCore>> cores;
  cores.push_back(std::make_unique<FakeCore>());
  RegressionRunner runner(std::move(cores), {"header.seq", "header.source", "student_id"});
  return runner.run(reader);
}

// A core like the admittance adapter: holds its outputs back until the end (finish), owns
// only the samples of one source, may never run, may give up (problem).
class HoldingCore : public FakeCore {
 public:
  explicit HoldingCore(bool give_up_at_2 = false) : give_up_(give_up_at_2) {}
  void feed(const std::string& t, std::uint64_t l, const std::uint8_t* d, std::size_t n,
            std::vector<CoreOutput>& out) override {
    std::vector<CoreOutput> now;
    FakeCore::feed(t, l, d, n, now);
    for (auto& o : now) held_.push_back(std::move(o));
    if (give_up_ && held_.size() == 2) problem_ = "gave up at the second figure";
    ran_ = true;
    (void)out;
  }
  void finish(std::vector<CoreOutput>& out) override {
    for (auto& o : held_) out.push_back(std::move(o));
    held_.clear();
  }
  bool own_output(const std::string&, const std::uint8_t* d, std::size_t n) const override {
    tools::SampleHeaderView h;
    return tools::read_sample_header(d, n, h) && h.source == "coach";
  }
  bool ran() const noexcept override { return ran_; }
  const std::string& problem() const noexcept override { return problem_; }

 private:
  bool give_up_;
  bool ran_ = false;
  std::vector<CoreOutput> held_;
  std::string problem_;
};

RegressionResult run_holding(const std::string& path, bool give_up = false) {
  mcap::McapReader reader;
  reader.open(path);
  std::vector<std::unique_ptr<RegressionCore>> cores;
  cores.push_back(std::make_unique<HoldingCore>(give_up));
  RegressionRunner runner(std::move(cores), {"header.seq", "header.source", "student_id"});
  return runner.run(reader);
}

TEST(RegressionRunner, OtherWritersHeldBackOutputsCoresThatNeverRanAndProblems) {
  const std::string dir = testing::temp_dir("regr-hold");
  // Outputs held back to the end are compared then; another writer's samples are not outputs.
  const std::string l = lesson(dir, 4, [](int k, msg::CoachFeedback& f, bool&) {
    if (k == 1) f.header().source("someone-else");
  });
  RegressionResult r = run_holding(l);
  EXPECT_FALSE(r.identical);  // figure 1's output is now missing from the recording
  EXPECT_NE(r.difference.find("output #2 of core fake: field header.stamp_ns"), std::string::npos) << r.difference;
  EXPECT_EQ(r.skipped_other, 2u);  // the start-up feedback (source the-node) and figure 1's
  const std::string ok = lesson(dir, 4, [](int, msg::CoachFeedback&, bool&) {});
  r = run_holding(ok);
  EXPECT_TRUE(r.identical) << r.difference;
  EXPECT_EQ(r.compared, 4u);
  // A core given nothing to run on: its recorded outputs are noted, not a difference.
  {
    Recorder rec(dir + "/only-outputs.mcap");
    msg::CoachFeedback f = FakeCore::feedback(3, 5);
    f.header().source("coach");
    rec.add("dtr/coach/feedback", f, 1000);
    rec.close();
  }
  r = run_holding(dir + "/only-outputs.mcap");
  EXPECT_TRUE(r.identical) << r.difference;
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("1 recorded output(s) on dtr/coach/feedback not compared"), std::string::npos)
      << r.notes[0];
  // A core that cannot replay the recording stops the run with its reason.
  r = run_holding(ok, true);
  EXPECT_FALSE(r.identical);
  EXPECT_NE(r.difference.find("core fake cannot replay this recording: gave up at the second figure"),
            std::string::npos)
      << r.difference;
}

TEST(RegressionRunner, IdenticalOutputsPass) {
  const std::string dir = testing::temp_dir("regr");
  const RegressionResult r = run_fake(lesson(dir, 5, [](int, msg::CoachFeedback&, bool&) {}));
  EXPECT_TRUE(r.identical) << r.difference;
  EXPECT_EQ(r.compared, 5u);
  EXPECT_EQ(r.inputs, 5u);
  EXPECT_EQ(r.skipped_startup, 1u);
  EXPECT_NEAR(r.recording_s, 5.002, 1e-9);
}

TEST(RegressionRunner, TheFirstDifferenceNamesTimeTopicOutputAndField) {
  const std::string dir = testing::temp_dir("regr");
  const RegressionResult r = run_fake(lesson(dir, 5, [](int k, msg::CoachFeedback& f, bool&) {
    if (k >= 2) f.cps(f.cps() + 0.25);
  }));
  EXPECT_FALSE(r.identical);
  EXPECT_EQ(r.compared, 2u);
  EXPECT_NE(r.difference.find("t=3.002000 s"), std::string::npos) << r.difference;
  EXPECT_NE(r.difference.find("dtr/coach/feedback"), std::string::npos) << r.difference;
  EXPECT_NE(r.difference.find("output #3"), std::string::npos) << r.difference;
  EXPECT_NE(r.difference.find("field cps: recorded 3.25, replayed 3"), std::string::npos) << r.difference;
}

TEST(RegressionRunner, MissingAndExtraOutputsAreDifferences) {
  const std::string dir = testing::temp_dir("regr");
  RegressionResult r = run_fake(lesson(dir, 4, [](int k, msg::CoachFeedback&, bool& keep) { keep = k != 3; }));
  EXPECT_FALSE(r.identical);
  EXPECT_NE(r.difference.find("produced 1 output(s) on dtr/coach/feedback that the recording does not have"),
            std::string::npos) << r.difference;
  // A recording whose first output is not a start-up one and that the core cannot produce.
  const std::string path = dir + "/extra.mcap";
  {
    Recorder rec(path);
    rec.add("dtr/coach/feedback", FakeCore::feedback(9, 5), 100);
    rec.close();
  }
  r = run_fake(path);
  EXPECT_FALSE(r.identical);
  EXPECT_NE(r.difference.find("the recording has 1 more output(s) on dtr/coach/feedback"), std::string::npos)
      << r.difference;
}

TEST(RegressionRunner, ATruncatedRecordingIsComparedUpToItsEnd) {
  const std::string dir = testing::temp_dir("regr");
  const std::string full = lesson(dir, 40, [](int, msg::CoachFeedback&, bool&) {});
  std::string bytes = testing::read_file(full);
  const std::string cut = dir + "/cut.mcap";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  const RegressionResult r = run_fake(cut);
  EXPECT_TRUE(r.identical) << r.difference;
  EXPECT_GT(r.compared, 5u);
  EXPECT_NE(r.file_problem.find("truncated"), std::string::npos) << r.file_problem;
}

// The coach's node logic: a recording made from CoachNode's own outputs, with its inputs on
// dtr/coach/inputs in the order it handled them, replays identically, and a changed gain is
// found.
TEST(CoachRegressionCore, ReproducesTheNodesOutputsAndFindsAChangedGain) {
  const std::string dir = testing::temp_dir("regr-coach");
  const coach::CoachConfig cfg = coach::CoachConfig::paper_defaults();
  auto make = [&](bool tamper) -> std::string {
    const std::string path = dir + (tamper ? "/t.mcap" : "/c.mcap");
    coach::CoachStore store(dir + (tamper ? "/t.sqlite" : "/c.sqlite"));
    coach::CoachNode node(cfg, store, "ana", 0);
    Recorder rec(path);
    msg::AdmittanceGains g;
    msg::CoachFeedback f;
    node.initial_outputs(5, g, f);
    rec.add("dtr/coach/gains", g, 10);
    rec.add("dtr/coach/feedback", f, 11);
    // Stamps and log times 10 ms apart (couple states at 100 Hz). The live coach answers a
    // figure end once the couple states are 100 ms past it (CoachInputOrder), so its gains
    // and feedback are recorded after 11 more states.
    constexpr std::uint64_t kStep = 10'000'000;
    std::uint64_t t = 100 * kStep;
    std::uint64_t seq = 0;
    msg::CoachStepInput in;
    in.header().source("coach");
    auto record_input = [&](std::uint64_t at) {
      in.header().seq(++seq);
      in.header().stamp_ns(static_cast<std::int64_t>(at));
      rec.add("dtr/coach/inputs", in, at);
    };
    auto couple = [&](double err) {
      msg::CoupleState s;
      s.header().stamp_ns(static_cast<std::int64_t>(t));
      std::array<double, 7> xd{}, x{};
      xd[0] = 0.2;
      x[0] = 0.2 - err;
      s.xd_dot(xd);
      s.x_dot(x);
      rec.add("dtr/couple/state", s, t);
      in.kind(msg::COACH_INPUT_COUPLE);
      in.couple_state(s);
      record_input(t);
      t += kStep;
      return s;
    };
    for (int k = 0; k < 4; ++k) {
      msg::FigureEvent e;
      e.kind(msg::FIGURE_START);
      e.figure(static_cast<msg::Figure>(msg::FIG_FORWARD + k));
      e.header().stamp_ns(static_cast<std::int64_t>(t));
      rec.add("dtr/lesson/figure", e, t);
      in.kind(msg::COACH_INPUT_EVENT);
      in.figure_event(e);
      record_input(t);
      node.on_figure_event(e, g, f);
      for (int i = 0; i < 30; ++i) EXPECT_EQ(node.on_couple_state(couple(0.01 * (k + 1) + 0.001 * i)), nullptr);
      e.kind(msg::FIGURE_END);
      e.header().stamp_ns(static_cast<std::int64_t>(t));
      rec.add("dtr/lesson/figure", e, t);
      in.kind(msg::COACH_INPUT_EVENT);
      in.figure_event(e);
      record_input(t);
      EXPECT_TRUE(node.on_figure_event(e, g, f).scored);
      for (int i = 0; i < 11; ++i) EXPECT_EQ(node.on_couple_state(couple(0.0)), nullptr);  // between figures
      if (tamper && k == 2) {
        auto kd = g.kd();
        kd[1] += 1e-9;
        g.kd(kd);
      }
      rec.add("dtr/coach/gains", g, t);
      rec.add("dtr/coach/feedback", f, t);
    }
    rec.close();
    return path;
  };
  auto run = [&](const std::string& path) {
    mcap::McapReader reader;
    reader.open(path);
    std::vector<std::unique_ptr<RegressionCore>> cores;
    cores.push_back(std::make_unique<CoachRegressionCore>(cfg, "replay"));
    RegressionRunner runner(std::move(cores), {"header.seq", "header.source", "student_id"});
    return runner.run(reader);
  };
  const RegressionResult same = run(make(false));
  EXPECT_TRUE(same.identical) << same.difference;
  EXPECT_EQ(same.compared, 8u);  // 4 figures x (gains, feedback)
  EXPECT_EQ(same.skipped_startup, 2u);
  const RegressionResult changed = run(make(true));
  EXPECT_FALSE(changed.identical);
  EXPECT_NE(changed.difference.find("dtr/coach/gains"), std::string::npos) << changed.difference;
  EXPECT_NE(changed.difference.find("field kd[1]"), std::string::npos) << changed.difference;
}

}  // namespace
}  // namespace dtr::replay
