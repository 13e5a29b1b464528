// dtr::mcap writer and reader: structure per the specification (magic, header, chunks
// with message indexes, data end, summary with chunk indexes, statistics and summary
// offsets, footer CRC), every compression, round trip of every byte.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <tuple>

#include "dtr/mcap/byte_reader.hpp"
#include "dtr/mcap/crc32.hpp"
#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/mcap/recording_set.hpp"
#include "tool_test_support.hpp"

namespace dtr::mcap {
namespace {

std::vector<std::uint8_t> payload(std::uint32_t i) {
  std::vector<std::uint8_t> p(16 + (i * 37) % 300);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>((i * 31 + k * 7) & 0xFF);
  return p;
}

// commit_every > 0: McapWriter::commit() after every commit_every-th message (the recorder's
// crash-safe streaming of the open chunk); 0: chunks are written whole when they close.
std::string write_sample_file(const std::string& path, Compression c, std::uint32_t n, std::size_t chunk,
                              std::uint32_t commit_every = 0) {
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk;
  o.max_chunk_duration_ns = 0;
  w.open(path, o);
  const auto s1 = w.add_schema("dtr::msg::A", "omgidl", "struct A { long x; };");
  const auto s2 = w.add_schema("dtr::msg::B", "omgidl", "struct B { double y; };");
  EXPECT_EQ(w.add_schema("dtr::msg::A", "omgidl", "struct A { long x; };"), s1);  // deduplicated
  const auto c1 = w.add_channel(s1, "t/a", "cdr", {{"dds.qos.reliability", "reliable"}});
  const auto c2 = w.add_channel(s2, "t/b", "cdr", {});
  const auto c3 = w.add_channel(s1, "t/c", "cdr", {{"k", "v"}});
  EXPECT_TRUE(w.add_attachment("coach.yaml", "application/yaml", 5, 6, "mode: pt\n"));
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto p = payload(i);
    const std::uint16_t ch = i % 3 == 0 ? c1 : i % 3 == 1 ? c2 : c3;
    EXPECT_TRUE(w.write_message(ch, i, 1000 + i * 10, 2000 + i, p.data(), p.size()));
    if (commit_every > 0 && i % commit_every == 0) {
      EXPECT_TRUE(w.commit()) << w.error();
    }
  }
  EXPECT_TRUE(w.add_metadata("dtr.record", {{"messages", std::to_string(n)}}));
  EXPECT_TRUE(w.close()) << w.error();
  return path;
}

// (compression, commit_every): the file is the same MCAP whether its chunks were streamed.
class McapRoundTrip : public ::testing::TestWithParam<std::tuple<Compression, std::uint32_t>> {
 protected:
  Compression compression() const { return std::get<0>(GetParam()); }
};

TEST_P(McapRoundTrip, EveryMessageComesBackWithAValidSummary) {
  const std::string dir = testing::temp_dir("mcap");
  const std::string path = write_sample_file(dir + "/a.mcap", compression(), 3000, 8192, std::get<1>(GetParam()));
  const std::string bytes = testing::read_file(path);
  ASSERT_GT(bytes.size(), 2 * sizeof(kMagic));
  EXPECT_EQ(std::memcmp(bytes.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(bytes.data() + bytes.size() - 8, kMagic, 8), 0);

  McapReader r;
  r.open(path);
  ASSERT_TRUE(r.has_summary()) << r.summary_problem();
  EXPECT_EQ(r.header().library, "dtr-mcap 0.1");
  const Statistics& st = r.summary_statistics();
  EXPECT_EQ(st.message_count, 3000u);
  EXPECT_EQ(st.schema_count, 2u);
  EXPECT_EQ(st.channel_count, 3u);
  EXPECT_EQ(st.attachment_count, 1u);
  EXPECT_EQ(st.metadata_count, 1u);
  EXPECT_EQ(st.message_start_time, 1000u);
  EXPECT_EQ(st.message_end_time, 1000u + 2999u * 10u);
  EXPECT_EQ(st.channel_message_counts.at(1), 1000u);
  EXPECT_GT(st.chunk_count, 10u);
  EXPECT_EQ(r.chunk_indexes().size(), st.chunk_count);
  EXPECT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(1).metadata.at("dds.qos.reliability"), "reliable");
  // Summary offsets: one per group, each pointing at records of its opcode.
  EXPECT_GE(r.summary_offsets().size(), 5u);
  for (const SummaryOffset& so : r.summary_offsets()) {
    ASSERT_LT(so.group_start, bytes.size());
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[so.group_start]), so.group_opcode);
  }
  // Chunk indexes point at Chunk records whose message indexes follow them.
  std::size_t compressed = 0;
  for (const ChunkIndex& ci : r.chunk_indexes()) {
    ASSERT_LT(ci.chunk_start_offset + ci.chunk_length, bytes.size());
    EXPECT_EQ(bytes[ci.chunk_start_offset], 0x06);
    // An incompressible chunk is stored as it is (compression "").
    EXPECT_TRUE(ci.compression.empty() || ci.compression == compression_field(compression())) << ci.compression;
    // The header a streamed chunk got when it closed: its lengths, not kOpenChunkLength.
    ByteReader hr(reinterpret_cast<const std::uint8_t*>(bytes.data()) + ci.chunk_start_offset + 1, 8 + 24 + 8);
    EXPECT_EQ(hr.u64() + 9, ci.chunk_length);
    hr.u64();
    hr.u64();
    EXPECT_EQ(hr.u64(), ci.uncompressed_size);
    if (!ci.compression.empty()) ++compressed;
    EXPECT_FALSE(ci.message_index_offsets.empty());
    std::uint64_t idx_total = 0;
    for (const auto& [ch, off] : ci.message_index_offsets) {
      ASSERT_LT(off, bytes.size());
      EXPECT_EQ(bytes[off], 0x07);
      ByteReader br(reinterpret_cast<const std::uint8_t*>(bytes.data()) + off + 1, 10);
      idx_total += 9 + br.u64();
      EXPECT_EQ(br.u16(), ch);
    }
    EXPECT_EQ(idx_total, ci.message_index_length);
    EXPECT_EQ(ci.chunk_start_offset + ci.chunk_length, ci.message_index_offsets.begin()->second);
  }
  if (compression() != Compression::none) {
    EXPECT_GT(compressed, r.chunk_indexes().size() / 2);
  }
  // Linear read: every byte, in order, every CRC.
  std::uint32_t i = 0;
  const ReadReport rep = r.read([&](const MessageView& m) {
    const auto p = payload(i);
    EXPECT_EQ(m.sequence, i);
    EXPECT_EQ(m.log_time, 1000u + i * 10);
    EXPECT_EQ(m.publish_time, 2000u + i);
    EXPECT_EQ(m.channel->topic, i % 3 == 0 ? "t/a" : i % 3 == 1 ? "t/b" : "t/c");
    EXPECT_TRUE(m.size == p.size() && std::memcmp(m.data, p.data(), p.size()) == 0) << "message " << i;
    ++i;
    return true;
  });
  EXPECT_TRUE(rep.ok()) << rep.problem;
  EXPECT_TRUE(rep.data_crc_checked);
  EXPECT_FALSE(rep.truncated);
  EXPECT_EQ(rep.messages, 3000u);
  EXPECT_EQ(rep.chunks, st.chunk_count);
  ASSERT_EQ(r.attachments().size(), 1u);
  EXPECT_EQ(r.attachments()[0].name, "coach.yaml");
  EXPECT_EQ(r.attachments()[0].data, "mode: pt\n");
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].metadata.at("messages"), "3000");
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Combine(::testing::Values(Compression::none, Compression::lz4, Compression::zstd),
                                            ::testing::Values(0u, 1u, 7u)),
                         [](const auto& info) {
                           return std::string(compression_name(std::get<0>(info.param))) + "_commit" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(McapWriter, CompressesRepetitiveChunks) {
  const std::string dir = testing::temp_dir("mcap");
  const auto plain = testing::file_size(write_sample_file(dir + "/n.mcap", Compression::none, 2000, 65536));
  const auto z = testing::file_size(write_sample_file(dir + "/z.mcap", Compression::zstd, 2000, 65536));
  const auto l = testing::file_size(write_sample_file(dir + "/l.mcap", Compression::lz4, 2000, 65536));
  EXPECT_LT(z, plain / 2);
  EXPECT_LT(l, plain);
}

TEST(McapWriter, EmptyFileIsValid) {
  const std::string dir = testing::temp_dir("mcap");
  {
    McapWriter w;
    w.open(dir + "/e.mcap", WriterOptions{});
    EXPECT_TRUE(w.close());
  }
  McapReader r;
  r.open(dir + "/e.mcap");
  EXPECT_TRUE(r.has_summary()) << r.summary_problem();
  EXPECT_EQ(r.summary_statistics().message_count, 0u);
  const ReadReport rep = r.read({});
  EXPECT_TRUE(rep.ok()) << rep.problem;
  EXPECT_EQ(rep.messages, 0u);
}

TEST(McapWriter, ChunksCloseByLogTimeAge) {
  const std::string dir = testing::temp_dir("mcap");
  McapWriter w;
  WriterOptions o;
  o.chunk_size = 1 << 20;
  o.max_chunk_duration_ns = 100;
  w.open(dir + "/age.mcap", o);
  const auto ch = w.add_channel(w.add_schema("s", "omgidl", "x"), "t", "cdr", {});
  const std::uint8_t b[4] = {0, 1, 0, 0};
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(w.write_message(ch, 0, 1000 + i * 60, 0, b, 4));
  ASSERT_TRUE(w.close());
  McapReader r;
  r.open(dir + "/age.mcap");
  // 10 messages 60 ns apart; a chunk closes once it spans 100 ns: 3 + 3 + 3 + 1.
  EXPECT_EQ(r.summary_statistics().chunk_count, 4u);
}

TEST(McapWriter, OpenFailsWithTheReason) {
  McapWriter w;
  try {
    w.open("/nonexistent-dir/x.mcap", WriterOptions{});
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap: cannot create"), std::string::npos) << e.what();
  }
}

TEST(McapReader, RejectsAFileThatIsNotMcap) {
  const std::string dir = testing::temp_dir("mcap");
  std::ofstream(dir + "/x.mcap") << "hello, this is not an MCAP file";
  McapReader r;
  try {
    r.open(dir + "/x.mcap");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
}

TEST(Crc32, KnownValues) {
  EXPECT_EQ(Crc32::of("123456789", 9), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(Crc32::of("", 0), 0u);
  Crc32 c;
  c.update("1234", 4);
  c.update("56789", 5);
  EXPECT_EQ(c.value(), 0xCBF43926u);
  std::string big(100000, 'a');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 13);
  Crc32 parts;
  parts.update(big.data(), 33333);
  parts.update(big.data() + 33333, big.size() - 33333);
  EXPECT_EQ(parts.value(), Crc32::of(big.data(), big.size()));
}

// A restarted recorder receives the writers' latched history again (transient local): the
// merged set (dtr-replay's input) holds each such sample once; other channels are left alone.
TEST(RecordingSet, MergeWritesALatchedSampleThatTwoFilesHoldOnce) {
  const std::string dir = dtr::testing::temp_dir("mcap-merge");
  auto file = [&](const std::string& name, const std::vector<std::uint64_t>& latched_times) {
    McapWriter w;
    WriterOptions o;
    w.open(dir + "/" + name, o);
    const auto s = w.add_schema("S", "omgidl", "struct S { long x; };");
    const auto tl = w.add_channel(s, "dtr/coach/gains", "cdr", {{"dds.qos.durability", "transient_local"}});
    const auto vo = w.add_channel(s, "dtr/ft/wrench", "cdr", {{"dds.qos.durability", "volatile"}});
    const std::uint8_t b[8] = {0, 1, 0, 0, 7, 7, 7, 7};
    for (const std::uint64_t t : latched_times) EXPECT_TRUE(w.write_message(tl, 1, t + 1, t, b, sizeof b));
    EXPECT_TRUE(w.write_message(vo, 1, 100, 50, b, sizeof b));  // the same bytes and time in both files
    EXPECT_TRUE(w.close());
    return dir + "/" + name;
  };
  const std::string a = file("set.mcap", {10, 20});
  const std::string b = file("set_001.mcap", {20, 30});  // 20: the latched sample again
  const MergeReport rep = merge_recording_set({a, b}, dir + "/merged.mcap");
  EXPECT_EQ(rep.duplicates, 1u);
  EXPECT_EQ(rep.messages, 5u);
  EXPECT_TRUE(rep.problems.empty());
  McapReader r;
  r.open(dir + "/merged.mcap");
  std::vector<std::uint64_t> gains;
  std::size_t wrench = 0;
  EXPECT_TRUE(r.read([&](const MessageView& m) {
                 if (m.channel->topic == "dtr/coach/gains") gains.push_back(m.publish_time);
                 if (m.channel->topic == "dtr/ft/wrench") ++wrench;
                 return true;
               }).ok());
  EXPECT_EQ(gains, (std::vector<std::uint64_t>{10, 20, 30}));
  EXPECT_EQ(wrench, 2u);
}

}  // namespace
}  // namespace dtr::mcap
