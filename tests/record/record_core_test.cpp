// The recorder's core: topic filters, loss counting from sequence numbers, the Recording
// (channels, QoS metadata, splitting by size and duration, attachments, counts), config.
#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>

#include "dtr/common/config.hpp"
#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/mcap/recording_set.hpp"
#include "dtr/record/loss_counter.hpp"
#include "dtr/record/record_config.hpp"
#include "dtr/record/recording.hpp"
#include "dtr/record/topic_filter.hpp"
#include "tool_test_support.hpp"

namespace dtr::record {
namespace {

TEST(TopicFilter, GlobsAllowAndBlock) {
  EXPECT_TRUE(glob_match("dtr/*", "dtr/ft/wrench"));
  EXPECT_TRUE(glob_match("dtr/coach/*", "dtr/coach/gains"));
  EXPECT_FALSE(glob_match("dtr/coach/*", "dtr/couple/state"));
  EXPECT_TRUE(glob_match("dtr/?t/wrench", "dtr/ft/wrench"));
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_FALSE(glob_match("", "x"));
  EXPECT_TRUE(glob_match("*state", "dtr/joints/state"));
  EXPECT_TRUE(glob_match("a*b*c", "aXXbYYc"));
  EXPECT_FALSE(glob_match("a*b*c", "aXXbYY"));
  const TopicFilter all;
  EXPECT_TRUE(all.accepts("dtr/laser/scan"));
  const TopicFilter f({"dtr/*"}, {"dtr/laser/*", "dtr/health"});
  EXPECT_TRUE(f.accepts("dtr/ft/wrench"));
  EXPECT_FALSE(f.accepts("dtr/laser/scan"));
  EXPECT_FALSE(f.accepts("dtr/health"));
  EXPECT_FALSE(f.accepts("other/topic"));
}

TEST(LossCounter, CountsGapsPerWriterAndRestarts) {
  LossCounter c;
  for (std::uint64_t s : {1, 2, 3, 6, 7}) c.add("t", "a", s, 10);  // 4 and 5 lost
  for (std::uint64_t s : {1, 2, 3}) c.add("t", "b", s, 10);        // another writer: no loss
  c.add("t", "a", 1, 10);                                           // writer a restarted
  c.add("t", "a", 2, 10);
  c.add("u", "a", 5, 1);
  const TopicCounts& t = c.topics().at("t");
  EXPECT_EQ(t.received, 10u);
  EXPECT_EQ(t.lost, 2u);
  EXPECT_EQ(t.restarts, 1u);
  EXPECT_EQ(t.bytes, 100u);
  EXPECT_EQ(c.total().received, 11u);
  EXPECT_EQ(c.total().lost, 2u);
}

ChannelSpec spec(const std::string& topic) {
  return ChannelSpec{topic, "dtr::msg::X", "module dtr { struct X { long a; }; };", {{"dds.qos.reliability", "reliable"}}};
}

TEST(Recording, SplitsBySizeIntoNumberedFilesThatEachStandAlone) {
  const std::string dir = testing::temp_dir("rec");
  RecordingOptions o;
  o.output = dir + "/lesson.mcap";
  o.writer.chunk_size = 4096;
  o.writer.compression = mcap::Compression::none;
  o.split_bytes = 20000;
  o.attachments.push_back({"coach.yaml", "application/yaml", "mode: pt\n"});
  o.file_metadata["host"] = "test";
  Recording r(o);
  r.open(1);
  std::vector<std::uint8_t> p(200, 7);
  p[0] = 0;
  p[1] = 1;
  for (std::uint32_t i = 0; i < 500; ++i) {
    ASSERT_TRUE(r.add(spec(i % 2 ? "a" : "b"), 1000 + i, 1000 + i, i, p.data(), p.size())) << r.error();
  }
  ASSERT_TRUE(r.close()) << r.error();
  ASSERT_GE(r.files().size(), 4u);
  EXPECT_EQ(r.files()[0], dir + "/lesson_000.mcap");
  EXPECT_EQ(r.files()[1], dir + "/lesson_001.mcap");
  std::uint64_t total = 0;
  for (const auto& f : r.files()) {
    mcap::McapReader rd;
    rd.open(f);
    ASSERT_TRUE(rd.has_summary()) << f << ": " << rd.summary_problem();
    const mcap::ReadReport rep = rd.read({});
    EXPECT_TRUE(rep.ok()) << rep.problem;
    total += rep.messages;
    EXPECT_LE(testing::file_size(f), 20000 + 8192) << f;
    ASSERT_EQ(rd.attachments().size(), 1u) << f;  // in every file
    bool counts = false;
    for (const auto& m : rd.metadata()) {
      if (m.name == "dtr.record") counts = std::stoull(m.metadata.at("messages")) == rep.messages;
    }
    EXPECT_TRUE(counts) << f;
    for (const auto& [id, ch] : rd.channels()) {
      EXPECT_EQ(ch.message_encoding, "cdr");
      EXPECT_EQ(rd.schemas().at(ch.schema_id).encoding, "omgidl");
      EXPECT_EQ(ch.metadata.at("dds.qos.reliability"), "reliable");
    }
  }
  EXPECT_EQ(total, 500u);
  EXPECT_EQ(r.messages(), 500u);
  EXPECT_EQ(r.topic_messages().at("a"), 250u);
}

TEST(Recording, SplitsByDuration) {
  const std::string dir = testing::temp_dir("rec");
  RecordingOptions o;
  o.output = dir + "/run";
  o.split_duration_ns = 1000;
  Recording r(o);
  r.open(0);
  const std::uint8_t p[8] = {0, 1, 0, 0, 5, 6, 7, 8};
  for (std::uint32_t i = 0; i < 35; ++i) ASSERT_TRUE(r.add(spec("a"), 5000 + i * 100, 0, i, p, 8));
  ASSERT_TRUE(r.close());
  // 3.5 us of log time in files of 1 us: 4 files, no extension -> suffix.
  ASSERT_EQ(r.files().size(), 4u);
  EXPECT_EQ(r.files()[3], dir + "/run_003");
}

TEST(Recording, CreatesItsFolder) {
  // On a fresh board /var/lib/dtr/recordings does not exist yet: the recorder makes it.
  const std::string dir = testing::temp_dir("rec") + "/recordings/2026";
  RecordingOptions o;
  o.output = dir + "/lesson.mcap";
  Recording r(o);
  r.open(0);
  ASSERT_TRUE(r.close());
  mcap::McapReader rd;
  rd.open(o.output);
  EXPECT_TRUE(rd.has_summary()) << o.output << ": " << rd.summary_problem();
}

TEST(Recording, AFolderThatCannotBeMadeIsAClearError) {
  const std::string file = testing::temp_dir("rec") + "/plain-file";
  { std::ofstream(file) << "x"; }
  RecordingOptions o;
  o.output = file + "/sub/lesson.mcap";  // a folder below a regular file
  Recording r(o);
  try {
    r.open(0);
    FAIL() << "opened " << o.output;
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the folder"), std::string::npos) << e.what();
  }
}

TEST(Recording, NumberedNames) {
  EXPECT_EQ(Recording::numbered("a/b.mcap", 2), "a/b_002.mcap");
  EXPECT_EQ(Recording::numbered("a.b/c", 0), "a.b/c_000");
  EXPECT_EQ(Recording::numbered("x.mcap", 12), "x_012.mcap");
}

// A restarted recorder (supervisor, systemd) gets the same -o: it never truncates what an
// earlier one wrote, it continues the set under the next free name.
TEST(Recording, ARestartNeverOverwritesAnEarlierFile) {
  const std::string dir = testing::temp_dir("rec");
  const std::uint8_t p[8] = {0, 1, 0, 0, 5, 6, 7, 8};
  auto record = [&](RecordingOptions o, std::uint32_t n, std::uint64_t t0) {
    Recording r(o);
    r.open(t0);
    for (std::uint32_t i = 0; i < n; ++i) EXPECT_TRUE(r.add(spec("a"), t0 + i, 0, i, p, 8)) << r.error();
    EXPECT_TRUE(r.close()) << r.error();
    return r.files();
  };
  RecordingOptions o;
  o.output = dir + "/lesson.mcap";
  o.writer.compression = mcap::Compression::none;
  EXPECT_EQ(record(o, 10, 1000), std::vector<std::string>{dir + "/lesson.mcap"});  // the contract: -o FILE
  EXPECT_EQ(record(o, 20, 2000), std::vector<std::string>{dir + "/lesson_001.mcap"});
  EXPECT_EQ(record(o, 30, 3000), std::vector<std::string>{dir + "/lesson_002.mcap"});
  // Each file still holds what its recorder wrote.
  const std::vector<std::string> set = mcap::recording_set_paths(o.output);
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set[0], dir + "/lesson.mcap");
  EXPECT_EQ(set[2], dir + "/lesson_002.mcap");
  std::uint64_t want = 10;
  for (const auto& f : set) {
    mcap::McapReader rd;
    rd.open(f);
    EXPECT_EQ(rd.read({}).messages, want) << f;
    want += 10;
  }
  // Split recordings (the robot's --split-duration): a restart continues the numbering.
  RecordingOptions s = o;
  s.output = dir + "/split.mcap";
  s.split_bytes = 1500;
  const auto first = record(s, 200, 10000);
  ASSERT_GE(first.size(), 2u);
  EXPECT_EQ(first[0], dir + "/split_000.mcap");
  const auto second = record(s, 200, 20000);
  EXPECT_EQ(second[0], mcap::numbered_name(s.output, first.size()));
  mcap::McapReader rd;
  rd.open(first[0]);
  EXPECT_GT(rd.read({}).messages, 0u);  // not truncated by the second recorder
  EXPECT_EQ(mcap::recording_set_paths(s.output).size(), first.size() + second.size());
  // A stray file with the next name (another process): skipped, never truncated.
  { std::ofstream(dir + "/lesson_003.mcap") << "not mine"; }
  EXPECT_EQ(record(o, 5, 4000), std::vector<std::string>{dir + "/lesson_004.mcap"});
  EXPECT_EQ(testing::read_file(dir + "/lesson_003.mcap"), "not mine");
}

TEST(Recording, TheWriterRefusesAnExistingFileWhenExclusive) {
  const std::string file = testing::temp_dir("rec") + "/x.mcap";
  { std::ofstream(file) << "keep"; }
  mcap::WriterOptions wo;
  wo.exclusive = true;
  mcap::McapWriter w;
  try {
    w.open(file, wo);
    FAIL() << "opened " << file;
  } catch (const mcap::McapError& e) {
    EXPECT_EQ(e.errno_value(), EEXIST);
    EXPECT_NE(std::string(e.what()).find("the file exists (never overwritten)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::read_file(file), "keep");
}

TEST(RecordConfig, TheShippedFileLoadsAndBadValuesAreNamed) {
  const RecordConfig c = RecordConfig::load_file(std::string(DTR_CONFIG_DIR) + "/record.yaml");
  EXPECT_EQ(c.compression, mcap::Compression::zstd);
  EXPECT_TRUE(c.topics.empty());
  const std::string base =
      "compression: zstd\nzstd_level: 1\nchunk_size_kb: 1024\nchunk_max_duration_s: 1.0\n"
      "history_depth: 4096\ntopics: []\nexclude: []\nsplit_size_mb: 0\nsplit_duration_s: 0\n"
      "discovery_period_s: 0.5\nhealth_period_s: 0.5\n";
  EXPECT_NO_THROW(RecordConfig::from_node(ConfigNode::from_string(base, "<t>")));
  auto error = [&](const std::string& text) {
    try {
      RecordConfig::from_node(ConfigNode::from_string(text, "<t>"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = error(std::string(base).replace(base.find("zstd\n"), 4, "gzip"));
  EXPECT_NE(e.find("compression"), std::string::npos) << e;
  EXPECT_NE(e.find("gzip"), std::string::npos) << e;
  e = error(base + "extra: 1\n");
  EXPECT_NE(e.find("extra"), std::string::npos) << e;
  e = error(std::string(base).replace(base.find("zstd_level: 1"), 13, "zstd_level: 40"));
  EXPECT_NE(e.find("zstd_level"), std::string::npos) << e;
}

}  // namespace
}  // namespace dtr::record
