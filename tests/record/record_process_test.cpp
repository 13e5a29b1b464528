// dtr-record as a process on a loopback domain of its own: every sample of every topic is
// recorded (counted, no loss), the file passes the independent readers, a kill -9 loses no
// sample the recorder took (the open chunk is read back), splitting, errors.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>
#include <map>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/testing/json_value.hpp"
#include "dtr/tools/sample_header.hpp"
#include "node_checker.hpp"
#include "typed_samples.hpp"

namespace dtr::testing {
namespace {

std::vector<std::string> recorder_args(int domain, const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a{bin("dtr-record"), "--domain", std::to_string(domain), "--qos", loopback_qos(), "-o", out,
                             "--log-level", "warn"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> publisher_args(int domain, const std::string& topics, int count, double rate) {
  return {test_bin("dtr_test_publisher"), "--domain", std::to_string(domain), "--qos", loopback_qos(), "--topics",
          topics, "--count", std::to_string(count), "--rate", std::to_string(rate), "--wait-readers", "1",
          "--wait", "15", "--linger", "1.0"};
}

// Checks that `payload` is sample i of its topic's type (typed decode + matches()).
bool is_sample(const std::string& topic, const std::uint8_t* data, std::size_t size, std::uint32_t i) {
  bool ok = false;
  for_each_type([&](auto tag, const topics::TopicSpec& spec) {
    if (topic != spec.name) return;
    typename decltype(tag)::type m;
    ok = tools::deserialize_payload(data, size, m) && matches(m, i);
  });
  return ok;
}

TEST(RecordProcess, RecordsEverySampleOfEveryTopicWithoutLoss) {
  const int domain = test_domain(1);
  const std::string dir = temp_dir("record");
  const std::string file = dir + "/all.mcap";
  Child rec;
  ASSERT_TRUE(rec.start(recorder_args(domain, file), dir + "/rec.out", dir + "/rec.err"));
  std::string pout, perr;
  const int prc = run(publisher_args(domain, "all", 300, 200), dir, 60, &pout, &perr);
  ASSERT_EQ(prc, 0) << perr;
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(30), 0) << rec.err();
  EXPECT_NE(rec.err().find("0 lost (sequence gaps), 0 lost (DDS)"), std::string::npos) << rec.err();

  mcap::McapReader r;
  r.open(file);
  ASSERT_TRUE(r.has_summary()) << r.summary_problem();
  std::map<std::string, std::uint32_t> next;  // per topic: the next expected sample index
  std::map<std::string, std::uint32_t> bad;
  const mcap::ReadReport rep = r.read([&](const mcap::MessageView& m) {
    tools::SampleHeaderView h;
    if (!tools::read_sample_header(m.data, m.size, h) || h.source != "dtr-test-publisher") return true;  // the recorder's own health
    const std::uint32_t i = ++next[m.channel->topic];
    if (!is_sample(m.channel->topic, m.data, m.size, i) || h.seq != i) ++bad[m.channel->topic];
    return true;
  });
  ASSERT_TRUE(rep.ok()) << rep.problem;
  EXPECT_EQ(next.size(), 14u);
  for (const auto& [topic, n] : next) {
    EXPECT_EQ(n, 300u) << topic;
    EXPECT_EQ(bad[topic], 0u) << topic << ": samples out of order, altered or lost";
  }
  for (const auto& [id, ch] : r.channels()) {
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(r.schemas().at(ch.schema_id).encoding, "omgidl");
    // The Foxglove schema channels (dtr/foxglove/*) are made by the recorder, not DDS topics.
    const bool derived = r.schemas().at(ch.schema_id).name.rfind("foxglove::", 0) == 0;
    EXPECT_EQ(derived, ch.metadata.count("foxglove.derived_from") == 1) << ch.topic;
    if (!derived) {
      EXPECT_TRUE(ch.metadata.count("dds.qos.reliability")) << ch.topic;
    }
    if (ch.topic == "dtr/ft/wrench") {
      EXPECT_EQ(ch.metadata.at("dds.qos.deadline_ns"), "5000000");
      EXPECT_EQ(ch.metadata.at("dds.qos.profile"), "dtr_stream_5ms");
      EXPECT_EQ(ch.metadata.at("dds.qos.reliability"), "best_effort");
    }
    if (ch.topic == "dtr/coach/gains") {
      EXPECT_EQ(ch.metadata.at("dds.qos.reliability"), "reliable");
      EXPECT_EQ(ch.metadata.at("dds.qos.durability"), "transient_local");
    }
  }

  std::string why;
  const std::string checker = mcap_checker(why);
  if (checker.empty()) GTEST_SKIP() << "independent readers not run: " << why;
  std::vector<std::string> lines;
  std::string err;
  EXPECT_EQ(run_checker(checker, {file}, lines, &err), 0) << (lines.empty() ? err : lines.back());
}

// The publisher's samples of `topic` in a killed recorder's file: count, gaps, first seq.
struct KilledFile {
  mcap::ReadReport rep;
  std::uint64_t first = 0, last = 0, n = 0, gaps = 0;
};
KilledFile read_killed(const std::string& file, const std::string& topic) {
  KilledFile k;
  mcap::McapReader r;
  r.open(file);
  EXPECT_FALSE(r.has_summary());
  k.rep = r.read([&](const mcap::MessageView& m) {
    tools::SampleHeaderView h;
    if (m.channel->topic != topic || !tools::read_sample_header(m.data, m.size, h) || h.source != "dtr-test-publisher")
      return true;
    if (k.n == 0) k.first = h.seq;
    if (k.n > 0 && h.seq != k.last + 1) ++k.gaps;
    k.last = h.seq;
    ++k.n;
    return true;
  });
  return k;
}

TEST(RecordProcess, SurvivesKill9MidStreamWithoutAGap) {
  const int domain = test_domain(2);
  const std::string dir = temp_dir("record-kill");
  const std::string file = dir + "/cut.mcap";
  Child rec;
  ASSERT_TRUE(rec.start(recorder_args(domain, file), dir + "/rec.out", dir + "/rec.err"));
  Child pub;
  ASSERT_TRUE(pub.start(publisher_args(domain, "dtr/ft/wrench", 4000, 500), dir + "/pub.out", dir + "/pub.err"));
  // Kill the recorder mid-stream, a second or two into the publisher's 8 s.
  ASSERT_TRUE(eventually(20, [&] { return file_exists(file); })) << rec.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(10), 128 + SIGKILL);
  pub.signal(SIGINT);
  pub.wait(10);

  const KilledFile k = read_killed(file, "dtr/ft/wrench");
  EXPECT_TRUE(k.rep.truncated) << k.rep.problem;
  EXPECT_FALSE(k.rep.corrupt) << k.rep.problem;
  EXPECT_GT(k.n, 200u);
  EXPECT_EQ(k.gaps, 0u);
  EXPECT_EQ(k.first, 1u);

  // The replayer says what happened and how far the file is good.
  std::string out, err;
  EXPECT_EQ(run({bin("dtr-replay"), file, "--info"}, dir, 30, &out, &err), 3) << err;
  EXPECT_NE(out.find("truncated"), std::string::npos) << out;

  std::string why;
  const std::string checker = mcap_checker(why);
  if (checker.empty()) GTEST_SKIP() << "independent readers not run: " << why;
  std::vector<std::string> lines;
  run_checker(checker, {file, "--stream-only"}, lines, &err);
  ASSERT_FALSE(lines.empty()) << err;
  tools::Value v;
  std::string perr;
  ASSERT_TRUE(testing::parse_json(lines.back(), v, perr)) << perr;
  // An independent stream reader reads the complete chunks; ours also the open one.
  EXPECT_LE(v.find("stream.messages")->as_uint(), k.rep.messages) << lines.back();
  EXPECT_GT(v.find("stream.messages")->as_uint(), 0u) << lines.back();
}

// Nothing the recorder took is lost to SIGKILL: with chunks that stay open for an hour, the
// whole stream is in the chunk open at the kill, and every sample of it is in the file.
TEST(RecordProcess, Kill9LosesNoSampleItReceived) {
  const int domain = test_domain(5);
  const std::string dir = temp_dir("record-kill-open");
  std::string cfg = read_file(std::string(DTR_SOURCE_DIR) + "/config/record.yaml");
  const std::size_t at = cfg.find("chunk_max_duration_s: 0.1");
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, std::string("chunk_max_duration_s: 0.1").size(), "chunk_max_duration_s: 3600");
  std::ofstream(dir + "/record.yaml") << cfg;
  const std::string file = dir + "/open.mcap";
  Child rec;
  ASSERT_TRUE(rec.start(recorder_args(domain, file, {"--config", dir + "/record.yaml"}), dir + "/rec.out",
                        dir + "/rec.err"));
  // Reliable (dtr/lesson/figure: dtr_events), so the recorder receives every sample.
  const int count = 1500;
  Child pub;
  ASSERT_TRUE(pub.start(publisher_args(domain, "dtr/lesson/figure", count, 1000), dir + "/pub.out", dir + "/pub.err"));
  EXPECT_EQ(pub.wait(60), 0) << pub.err();
  EXPECT_NE(pub.out().find("dtr/lesson/figure " + std::to_string(count)), std::string::npos) << pub.out();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(10), 128 + SIGKILL);

  const KilledFile k = read_killed(file, "dtr/lesson/figure");
  EXPECT_TRUE(k.rep.truncated) << k.rep.problem;
  EXPECT_FALSE(k.rep.corrupt) << k.rep.problem;
  EXPECT_NE(k.rep.problem.find("that the writer had open"), std::string::npos) << k.rep.problem;
  EXPECT_EQ(k.n, static_cast<std::uint64_t>(count)) << k.rep.problem << "\n" << rec.err() << pub.err();
  EXPECT_EQ(k.first, 1u);
  EXPECT_EQ(k.last, static_cast<std::uint64_t>(count));
  EXPECT_EQ(k.gaps, 0u);
}

TEST(RecordProcess, SplitsByDurationAndFiltersTopics) {
  const int domain = test_domain(3);
  const std::string dir = temp_dir("record-split");
  Child rec;
  ASSERT_TRUE(rec.start(recorder_args(domain, dir + "/s.mcap", {"--split-duration", "1", "--topics", "dtr/ft/*,dtr/legs",
                                                                "--exclude", "dtr/legs", "--compression", "lz4"}),
                        dir + "/rec.out", dir + "/rec.err"));
  std::string perr;
  ASSERT_EQ(run(publisher_args(domain, "dtr/ft/wrench", 1200, 400), dir, 60, nullptr, &perr), 0) << perr;
  rec.signal(SIGTERM);
  ASSERT_EQ(rec.wait(30), 0) << rec.err();
  std::uint64_t total = 0;
  int files = 0;
  for (int k = 0; file_exists(dir + "/s_00" + std::to_string(k) + ".mcap"); ++k) {
    mcap::McapReader r;
    r.open(dir + "/s_00" + std::to_string(k) + ".mcap");
    ASSERT_TRUE(r.has_summary()) << r.summary_problem();
    const mcap::ReadReport rep = r.read({});
    EXPECT_TRUE(rep.ok()) << rep.problem;
    for (const auto& [id, ch] : r.channels()) EXPECT_EQ(ch.topic, "dtr/ft/wrench");
    for (const auto& ci : r.chunk_indexes()) EXPECT_TRUE(ci.compression == "lz4" || ci.compression.empty());
    total += rep.messages;
    ++files;
  }
  EXPECT_GE(files, 3);
  EXPECT_EQ(total, 1200u);
}

TEST(RecordProcess, ConfigurationErrorsNameTheKey) {
  const std::string dir = temp_dir("record-bad");
  std::ofstream(dir + "/bad.yaml") << "compression: zstd\nzstd_level: 99\n";
  std::string out, err;
  EXPECT_EQ(run({bin("dtr-record"), "--config", dir + "/bad.yaml", "-o", dir + "/x.mcap"}, dir, 30, &out, &err), 1);
  EXPECT_NE(err.find("dtr-record: error:"), std::string::npos) << err;
  EXPECT_NE(err.find("bad.yaml"), std::string::npos) << err;
  EXPECT_EQ(run({bin("dtr-record"), "--compression", "gzip"}, dir, 30, &out, &err), 2);
  EXPECT_EQ(run({bin("dtr-record"), "--help"}, dir, 30, &out, &err), 0);
  EXPECT_NE(out.find("--split-size"), std::string::npos);
}

}  // namespace
}  // namespace dtr::testing
