// dtr-replay as a process: the golden lesson through the coach core is identical and a
// tampered copy is not (time, topic, field named); a live lesson (dtr-coach run fed over
// DDS, recorded by dtr-record) replays identically through the core; record -> replay ->
// record gives the same messages; a truncated file is replayed up to its last good record.
#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <functional>
#include <map>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/sample_header.hpp"
#include "tool_test_support.hpp"

namespace dtr::testing {
namespace {

const std::string kGolden = std::string(DTR_SOURCE_DIR) + "/tests/replay/golden/coach_lesson.mcap";

std::vector<std::string> replay(const std::vector<std::string>& extra) {
  std::vector<std::string> a{bin("dtr-replay")};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Copies `in` to `out`, passing every message through `edit` (which may change its bytes).
void rewrite(const std::string& in, const std::string& out,
             const std::function<void(const std::string&, std::vector<std::uint8_t>&, int)>& edit) {
  mcap::McapReader r;
  r.open(in);
  mcap::McapWriter w;
  w.open(out, mcap::WriterOptions{});
  std::map<std::uint16_t, std::uint16_t> ids;
  std::map<std::string, int> n;
  // Attachments are collected while reading (they live at the start of the file).
  r.read([](const mcap::MessageView&) { return false; });
  for (const auto& a : r.attachments()) w.add_attachment(a.name, a.media_type, a.log_time, a.create_time, a.data);
  r.read([&](const mcap::MessageView& m) {
    if (!ids.count(m.channel->id)) {
      const auto& s = r.schemas().at(m.channel->schema_id);
      ids[m.channel->id] = w.add_channel(w.add_schema(s.name, s.encoding, s.data), m.channel->topic,
                                         m.channel->message_encoding, m.channel->metadata);
    }
    std::vector<std::uint8_t> b(m.data, m.data + m.size);
    edit(m.channel->topic, b, n[m.channel->topic]++);
    w.write_message(ids[m.channel->id], m.sequence, m.log_time, m.publish_time, b.data(), b.size());
    return true;
  });
  ASSERT_TRUE(w.close());
}

TEST(ReplayGolden, TheGoldenLessonThroughTheCoachCoreIsIdentical) {
  ASSERT_TRUE(file_exists(kGolden)) << kGolden << " (tests/replay/golden/make_golden.sh makes it)";
  const std::string dir = temp_dir("golden");
  std::string out, err;
  ASSERT_EQ(run(replay({kGolden, "--regression"}), dir, 60, &out, &err), 0) << out << err;
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/coach/feedback 7"), std::string::npos) << out;  // 6 figures + lesson end
  EXPECT_NE(out.find("dtr/coach/gains 6"), std::string::npos) << out;
}

// A recording in two files, as a restarted (or splitting) dtr-record leaves it: the golden's
// first half in set.mcap, the rest in set_001.mcap, each with the attachments. dtr-replay
// set.mcap reads both: the regression reproduces every output of the whole lesson (with only
// the first file it would compare fewer), --info names both files.
TEST(ReplayGolden, ARecordingOfSeveralFilesIsReadAsOne) {
  ASSERT_TRUE(file_exists(kGolden));
  const std::string dir = temp_dir("golden-set");
  mcap::McapReader r;
  r.open(kGolden);
  std::uint64_t total = 0;
  r.read([&](const mcap::MessageView&) {
    ++total;
    return true;
  });
  ASSERT_GT(total, 100u);
  mcap::McapWriter w[2];
  std::map<std::uint16_t, std::uint16_t> ids[2];
  for (int k = 0; k < 2; ++k) {
    w[k].open(dir + (k == 0 ? "/set.mcap" : "/set_001.mcap"), mcap::WriterOptions{});
    for (const auto& a : r.attachments()) w[k].add_attachment(a.name, a.media_type, a.log_time, a.create_time, a.data);
  }
  std::uint64_t n = 0;
  r.read([&](const mcap::MessageView& m) {
    const int k = n++ < total / 2 ? 0 : 1;
    if (!ids[k].count(m.channel->id)) {
      const auto& sc = r.schemas().at(m.channel->schema_id);
      ids[k][m.channel->id] = w[k].add_channel(w[k].add_schema(sc.name, sc.encoding, sc.data), m.channel->topic,
                                               m.channel->message_encoding, m.channel->metadata);
    }
    w[k].write_message(ids[k][m.channel->id], m.sequence, m.log_time, m.publish_time, m.data, m.size);
    return true;
  });
  ASSERT_TRUE(w[0].close());
  ASSERT_TRUE(w[1].close());
  std::string out, err;
  ASSERT_EQ(run(replay({dir + "/set.mcap", "--regression"}), dir, 60, &out, &err), 0) << out << err;
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/coach/feedback 7"), std::string::npos) << out;  // all of them: both files
  EXPECT_NE(out.find("dtr/coach/gains 6"), std::string::npos) << out;
  EXPECT_NE(err.find("is a recording of 2 files"), std::string::npos) << err;
  std::string iout, ierr;
  EXPECT_EQ(run(replay({dir + "/set.mcap", "--info"}), dir, 30, &iout, &ierr), 0) << iout << ierr;
  EXPECT_NE(iout.find("2 files"), std::string::npos) << iout;
  EXPECT_NE(iout.find(dir + "/set_001.mcap"), std::string::npos) << iout;
  // One file of the set by its own name: that file alone (fewer outputs than the lesson's).
  std::string oout, oerr;
  run(replay({dir + "/set_001.mcap", "--regression"}), dir, 60, &oout, &oerr);
  EXPECT_EQ(oerr.find("is a recording of"), std::string::npos) << oerr;
  EXPECT_EQ(oout.find("dtr/coach/feedback 7"), std::string::npos) << oout;
  // A name with no file at all: exit 2 naming it.
  std::string nout, nerr;
  EXPECT_EQ(run(replay({dir + "/none.mcap", "--info"}), dir, 30, &nout, &nerr), 2) << nout << nerr;
  EXPECT_NE(nerr.find(dir + "/none.mcap: no such file"), std::string::npos) << nerr;
}

TEST(ReplayGolden, ATamperedRecordingFailsNamingTimeTopicAndField) {
  const std::string dir = temp_dir("golden-bad");
  const std::string bad = dir + "/bad.mcap";
  int feedback_seen = 0;
  rewrite(kGolden, bad, [&](const std::string& topic, std::vector<std::uint8_t>& b, int) {
    if (topic != "dtr/coach/feedback") return;
    msg::CoachFeedback f;
    ASSERT_TRUE(tools::deserialize_payload(b.data(), b.size(), f));
    if (f.figure() == msg::FIG_NONE) return;  // start-up output
    if (++feedback_seen == 4) {
      f.accuracy(f.accuracy() * 0.5);
      ASSERT_TRUE(tools::serialize_payload(f, b));
    }
  });
  std::string out, err;
  EXPECT_EQ(run(replay({bad, "--regression"}), dir, 60, &out, &err), 1) << out << err;
  EXPECT_NE(out.find("regression: DIFFERENT: first difference at t="), std::string::npos) << out;
  EXPECT_NE(out.find("on dtr/coach/feedback, output #4 of core coach: field accuracy: recorded"), std::string::npos)
      << out;
}

const std::string kAdmittanceGolden = std::string(DTR_SOURCE_DIR) + "/tests/replay/golden/admittance_lesson.mcap";
// A step of the golden lesson's first figure (its Fi counts once the lesson runs).
constexpr int kInFirstFigure = 9000;

// The simulated lesson (dtr-launch lesson, every component a process) through the admittance
// and coach cores: every recorded output of both is reproduced exactly.
TEST(ReplayGolden, TheSimulatedLessonThroughTheAdmittanceAndCoachCoresIsIdentical) {
  ASSERT_TRUE(file_exists(kAdmittanceGolden)) << kAdmittanceGolden << " (tests/replay/golden/make_admittance_golden.sh)";
  const std::string dir = temp_dir("golden-adm");
  std::string out, err;
  ASSERT_EQ(run(replay({kAdmittanceGolden, "--regression"}), dir, 120, &out, &err), 0) << out << err;
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/joints/command 12731"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/couple/state 1273"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/lesson/figure 6"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/coach/gains 1"), std::string::npos) << out;
  EXPECT_NE(err.find("lesson " + kAdmittanceGolden + " (attachment lesson.yaml)"), std::string::npos) << err;
  // The admittance core alone.
  ASSERT_EQ(run(replay({kAdmittanceGolden, "--regression", "--cores", "admittance"}), dir, 120, &out, &err), 0)
      << out << err;
  EXPECT_EQ(out.find("dtr/coach/gains"), std::string::npos) << out;
}

// Rewrites the n-th (1-based) sample of `topic` written by the admittance controller.
template <typename T>
void tamper(const std::string& in, const std::string& out, const std::string& topic, int n,
            const std::function<void(T&)>& edit) {
  int seen = 0;
  rewrite(in, out, [&](const std::string& t, std::vector<std::uint8_t>& b, int) {
    if (t != topic) return;
    T m;
    ASSERT_TRUE(tools::deserialize_payload(b.data(), b.size(), m));
    if (m.header().source() != "admittance" || ++seen != n) return;
    edit(m);
    ASSERT_TRUE(tools::serialize_payload(m, b));
  });
}

// (The changes sit early in the lesson, but in the first figure: the run stops at the first
// difference, which keeps this test short under the sanitizers.)
TEST(ReplayGolden, AChangedAdmittanceOutputIsReportedWithTimeTopicAndField) {
  const std::string dir = temp_dir("golden-adm-bad");
  std::string out, err;
  const std::string bad_cmd = dir + "/bad_command.mcap";
  tamper<msg::JointCommand>(kAdmittanceGolden, bad_cmd, "dtr/joints/command", 3500,
                            [](msg::JointCommand& c) { c.velocity()[2] = std::nextafter(c.velocity()[2], 1e9); });
  EXPECT_EQ(run(replay({bad_cmd, "--regression"}), dir, 120, &out, &err), 1) << out << err;
  EXPECT_NE(out.find("regression: DIFFERENT: first difference at t="), std::string::npos) << out;
  // (Outputs are matched by seq: the recorded commands before the recording's first step
  // inputs are not counted, so the output number is the tampered one's minus those.)
  EXPECT_NE(out.find("on dtr/joints/command, output #"), std::string::npos) << out;
  EXPECT_NE(out.find(" of core admittance: field velocity[2]: recorded"), std::string::npos) << out;
  // --keep-going: the whole recording is compared; one changed command is one difference
  // (the core's outputs do not depend on the recorded commands, only on the inputs).
  EXPECT_EQ(run(replay({bad_cmd, "--regression", "--keep-going"}), dir, 120, &out, &err), 1) << out << err;
  EXPECT_NE(out.find("of core admittance: field velocity[2]"), std::string::npos) << out;
  EXPECT_NE(out.find(" output(s) identical before it; 1 of "), std::string::npos) << out;

  const std::string bad_couple = dir + "/bad_couple.mcap";
  tamper<msg::CoupleState>(kAdmittanceGolden, bad_couple, "dtr/couple/state", 360,
                           [](msg::CoupleState& c) { c.phase(c.phase() + 1e-9); });
  EXPECT_EQ(run(replay({bad_couple, "--regression", "--cores", "admittance"}), dir, 120, &out, &err), 1)
      << out << err;
  EXPECT_NE(out.find("on dtr/couple/state, output #"), std::string::npos) << out;
  EXPECT_NE(out.find(" of core admittance: field phase: recorded"), std::string::npos) << out;

  // A changed input: the wrench one step used (its recorded inputs), and the step's command
  // differs.
  const std::string bad_wrench = dir + "/bad_wrench.mcap";
  tamper<msg::AdmittanceStepInputs>(kAdmittanceGolden, bad_wrench, "dtr/admittance/inputs", kInFirstFigure,
                                    [](msg::AdmittanceStepInputs& in) { in.ft_wrench().force()[0] += 5.0; });
  EXPECT_EQ(run(replay({bad_wrench, "--regression", "--cores", "admittance"}), dir, 120, &out, &err), 1)
      << out << err;
  EXPECT_NE(out.find("on dtr/joints/command, output #"), std::string::npos) << out;
  EXPECT_NE(out.find("field velocity["), std::string::npos) << out;
}

// Copies the golden lesson without the samples number [first, last) of `topic` (1-based,
// recording order).
void drop(const std::string& out, const std::string& topic, int first, int last) {
  mcap::McapReader r;
  r.open(kAdmittanceGolden);
  mcap::McapWriter w;
  w.open(out, mcap::WriterOptions{});
  std::map<std::uint16_t, std::uint16_t> ids;
  // Attachments are collected while reading (they live at the start of the file).
  r.read([](const mcap::MessageView&) { return false; });
  ASSERT_FALSE(r.attachments().empty());
  for (const auto& a : r.attachments()) w.add_attachment(a.name, a.media_type, a.log_time, a.create_time, a.data);
  int n = 0;
  r.read([&](const mcap::MessageView& m) {
    if (m.channel->topic == topic && ++n >= first && n < last) return true;
    if (!ids.count(m.channel->id)) {
      const auto& s = r.schemas().at(m.channel->schema_id);
      ids[m.channel->id] = w.add_channel(w.add_schema(s.name, s.encoding, s.data), m.channel->topic,
                                         m.channel->message_encoding, m.channel->metadata);
    }
    w.write_message(ids[m.channel->id], m.sequence, m.log_time, m.publish_time, m.data, m.size);
    return true;
  });
  ASSERT_TRUE(w.close());
}

TEST(ReplayGolden, OutputsTheRecorderLostAreSkippedAndLostInputsAreNamed) {
  const std::string dir = temp_dir("golden-adm-lost");
  std::string out, err;
  // Three commands lost by the recorder: the replay has them (it steps on the inputs) and
  // skips them, matching the others by seq.
  drop(dir + "/lost.mcap", "dtr/joints/command", 3000, 3003);
  ASSERT_EQ(run(replay({dir + "/lost.mcap", "--regression", "--cores", "admittance"}), dir, 120, &out, &err), 0)
      << out << err;
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  EXPECT_NE(err.find("dtr/joints/command: 3 replayed output(s) the recording lacks"), std::string::npos) << err;
  // Three steps' inputs lost: the core cannot go on from there and says so.
  drop(dir + "/lost2.mcap", "dtr/admittance/inputs", 3000, 3003);
  EXPECT_EQ(run(replay({dir + "/lost2.mcap", "--regression", "--cores", "admittance"}), dir, 120, &out, &err), 1)
      << out << err;
  EXPECT_NE(out.find("core admittance cannot replay this recording: the recording lost the inputs of step(s) "),
            std::string::npos)
      << out;
}

TEST(ReplayGolden, InfoDescribesTheRecording) {
  const std::string dir = temp_dir("golden-info");
  std::string out, err;
  ASSERT_EQ(run(replay({kGolden, "--info"}), dir, 60, &out, &err), 0) << err;
  EXPECT_NE(out.find("complete (summary, CRCs checked)"), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/couple/state"), std::string::npos) << out;
  EXPECT_NE(out.find("attachment:  coach.yaml"), std::string::npos) << out;
}

TEST(ReplayLive, ALessonRecordedFromTheRunningCoachReplaysIdentically) {
  if (!file_exists(bin("dtr-coach"))) GTEST_SKIP() << "dtr-coach is not built in this tree";
  const int domain = test_domain(11);
  const std::string dir = temp_dir("live");
  const std::string qos = loopback_qos();
  const std::string file = dir + "/lesson.mcap";
  Child rec;
  ASSERT_TRUE(rec.start({bin("dtr-record"), "--domain", std::to_string(domain), "--qos", qos, "-o", file,
                         "--topics", "dtr/couple/state,dtr/lesson/figure,dtr/coach/*", "--log-level", "warn",
                         "--attach", std::string(DTR_CONFIG_DIR) + "/coach.yaml"},
                        dir + "/rec.out", dir + "/rec.err"));
  Child coach;
  ASSERT_TRUE(coach.start({bin("dtr-coach"), "run", "--domain", std::to_string(domain), "--qos", qos, "--student",
                           "live", "--db", dir + "/coach.sqlite", "--log-level", "warn"},
                          dir + "/coach.out", dir + "/coach.err"));
  std::string out, err;
  ASSERT_EQ(run({test_bin("dtr_test_lesson"), "--domain", std::to_string(domain), "--qos", qos, "--figures", "4",
                 "--samples", "40", "--rate", "100", "--wait-readers", "2", "--seed", "3"},
                dir, 120, &out, &err),
            0)
      << err;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  coach.signal(SIGINT);
  EXPECT_EQ(coach.wait(20), 0) << coach.err();
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(20), 0) << rec.err();
  ASSERT_EQ(run(replay({file, "--regression"}), dir, 60, &out, &err), 0) << out << err << coach.err();
  EXPECT_NE(out.find("regression: identical"), std::string::npos) << out;
  // 4 figures scored; a gains answer the recorder did not get (a latched keep-last-1 topic, a
  // recorder behind on a loaded machine) is skipped and noted.
  EXPECT_NE(out.find("dtr/coach/gains "), std::string::npos) << out;
  EXPECT_NE(out.find("dtr/coach/feedback "), std::string::npos) << out;
}

// Payload bytes per topic of the samples a given source wrote, in order.
std::map<std::string, std::vector<std::string>> payloads(const std::string& file, const std::string& source) {
  std::map<std::string, std::vector<std::string>> out;
  mcap::McapReader r;
  r.open(file);
  r.read([&](const mcap::MessageView& m) {
    tools::SampleHeaderView h;
    if (tools::read_sample_header(m.data, m.size, h) && h.source == source) {
      out[m.channel->topic].emplace_back(reinterpret_cast<const char*>(m.data), m.size);
    }
    return true;
  });
  return out;
}

TEST(ReplayProcess, RecordReplayRecordGivesTheSameMessages) {
  const int domain = test_domain(12);
  const std::string dir = temp_dir("roundtrip");
  const std::string qos = loopback_qos();
  const std::string a = dir + "/a.mcap";
  const std::string b = dir + "/b.mcap";
  {
    Child rec;
    ASSERT_TRUE(rec.start({bin("dtr-record"), "--domain", std::to_string(domain), "--qos", qos, "-o", a, "--log-level",
                           "warn"},
                          dir + "/a.out", dir + "/a.err"));
    std::string err;
    ASSERT_EQ(run({test_bin("dtr_test_publisher"), "--domain", std::to_string(domain), "--qos", qos, "--count", "50",
                   "--rate", "100", "--wait-readers", "1", "--wait", "15"},
                  dir, 60, nullptr, &err),
              0)
        << err;
    rec.signal(SIGINT);
    ASSERT_EQ(rec.wait(20), 0) << rec.err();
  }
  {
    Child rec;
    ASSERT_TRUE(rec.start({bin("dtr-record"), "--domain", std::to_string(domain), "--qos", qos, "-o", b, "--log-level",
                           "warn"},
                          dir + "/b.out", dir + "/b.err"));
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // its readers exist before the replay starts
    std::string out, err;
    ASSERT_EQ(run(replay({a, "--rate", "2", "--domain", std::to_string(domain), "--qos", qos}), dir, 60, &out, &err), 0)
        << err;
    EXPECT_NE(err.find("dtr-replay: published"), std::string::npos) << err;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    rec.signal(SIGINT);
    ASSERT_EQ(rec.wait(20), 0) << rec.err();
  }
  const auto pa = payloads(a, "dtr-test-publisher");
  const auto pb = payloads(b, "dtr-test-publisher");
  EXPECT_EQ(pa.size(), 14u);  // every topic of the table
  for (const auto& [topic, list] : pa) {
    ASSERT_TRUE(pb.count(topic)) << topic << " was not replayed";
    EXPECT_EQ(list.size(), 50u) << topic;
    EXPECT_EQ(pb.at(topic).size(), list.size()) << topic;
    EXPECT_TRUE(pb.at(topic) == list) << topic << ": replayed payloads differ from the recorded ones";
  }
  // The QoS came from the channel metadata: the same profile fields in both files.
  mcap::McapReader ra, rb;
  ra.open(a);
  rb.open(b);
  for (const auto& [id, ch] : ra.channels()) {
    for (const auto& [id2, ch2] : rb.channels()) {
      if (ch2.topic == ch.topic && ch.metadata.count("dds.qos.reliability")) {  // not dtr/foxglove/*
        EXPECT_EQ(ch2.metadata.at("dds.qos.reliability"), ch.metadata.at("dds.qos.reliability"));
      }
    }
  }
}

TEST(ReplayProcess, ATruncatedFileIsReplayedUpToItsLastGoodRecord) {
  const int domain = test_domain(13);
  const std::string dir = temp_dir("replay-cut");
  const std::string cut = dir + "/cut.mcap";
  const std::string bytes = read_file(kGolden);
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::string out, err;
  EXPECT_EQ(run(replay({cut, "--rate", "0", "--domain", std::to_string(domain), "--qos", loopback_qos(),
                        "--topics", "dtr/lesson/*"}),
                dir, 60, &out, &err),
            0)
      << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  EXPECT_NE(err.find("replayed the"), std::string::npos) << err;
  EXPECT_NE(err.find("up to byte"), std::string::npos) << err;
  EXPECT_EQ(run(replay({cut, "--regression"}), dir, 60, &out, &err), 0) << out << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

TEST(ReplayProcess, LoopAndStartOffset) {
  const int domain = test_domain(14);
  const std::string dir = temp_dir("replay-loop");
  const std::string d = std::to_string(domain);
  const std::vector<std::string> echo{bin("dtr-monitor"), "--domain", d, "--qos", loopback_qos(), "echo",
                                      "dtr/lesson/figure", "--json"};
  // --loop: more figure events than one pass holds (19).
  Child rep;
  ASSERT_TRUE(rep.start(replay({kGolden, "--topics", "dtr/lesson/figure", "--rate", "4", "--loop", "--domain", d,
                                "--qos", loopback_qos()}),
                        dir + "/rep.out", dir + "/rep.err"));
  std::vector<std::string> args = echo;
  args.insert(args.end(), {"--count", "30", "--timeout", "40"});
  std::string out, err;
  EXPECT_EQ(run(args, dir, 60, &out, &err), 0) << err << rep.err();
  EXPECT_EQ(lines_of(out).size(), 30u);
  rep.signal(SIGINT);
  EXPECT_EQ(rep.wait(20), 0) << rep.err();
  // --start-offset: only the events after it (a reliable reader gets them all).
  Child late;
  ASSERT_TRUE(late.start(replay({kGolden, "--topics", "dtr/lesson/figure", "--start-offset", "3", "--domain", d,
                                 "--qos", loopback_qos(), "--rate", "2"}),
                         dir + "/late.out", dir + "/late.err"));
  args = echo;
  args.insert(args.end(), {"--timeout", "6"});
  EXPECT_EQ(run(args, dir, 60, &out, &err), 0) << err << late.err();
  const std::size_t n = lines_of(out).size();
  EXPECT_GT(n, 0u);
  EXPECT_LT(n, 19u);
  EXPECT_EQ(late.wait(30), 0) << late.err();
}

TEST(ReplayProcess, CommandLineErrors) {
  const std::string dir = temp_dir("replay-cli");
  std::string out, err;
  EXPECT_EQ(run(replay({"--help"}), dir, 30, &out, &err), 0);
  EXPECT_NE(out.find("--start-offset"), std::string::npos) << out;
  EXPECT_NE(run(replay({dir + "/missing.mcap"}), dir, 30, &out, &err), 0);
  std::ofstream(dir + "/junk.mcap") << "junk";
  EXPECT_EQ(run(replay({dir + "/junk.mcap", "--regression"}), dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("not an MCAP file"), std::string::npos) << err;
  EXPECT_EQ(run(replay({kGolden, "--regression", "--cores", "admittance"}), dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("admittance"), std::string::npos) << err;
}

}  // namespace
}  // namespace dtr::testing
