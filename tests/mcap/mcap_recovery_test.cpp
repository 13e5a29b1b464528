// Recovery of damaged MCAP files: a file cut at any byte (kill -9, full disk) reads up to
// its last complete chunk; a damaged chunk stops the read with its offset; nothing ever
// reads out of bounds or throws.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstring>
#include <fstream>
#include <tuple>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "tool_test_support.hpp"

namespace dtr::mcap {
namespace {

struct Sample {
  std::string path;
  std::string bytes;
  // (end offset of the chunk record, messages up to and including it)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_ends;
};

Sample make(const std::string& dir, Compression c) {
  Sample s;
  s.path = dir + "/full.mcap";
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = 2048;
  o.max_chunk_duration_ns = 0;
  w.open(s.path, o);
  const auto ch = w.add_channel(w.add_schema("s", "omgidl", "struct S { long x; };"), "t", "cdr", {});
  std::vector<std::uint8_t> p(100);
  for (std::uint32_t i = 0; i < 200; ++i) {
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i + k);
    EXPECT_TRUE(w.write_message(ch, i, 100 + i, 100 + i, p.data(), p.size()));
  }
  EXPECT_TRUE(w.close());
  s.bytes = testing::read_file(s.path);
  McapReader r;
  r.open(s.path);
  std::uint64_t before = 0;
  for (const auto& ci : r.chunk_indexes()) {
    const auto& counts = ci.message_index_offsets;
    (void)counts;
    // Messages in this chunk: from the message index record length (16 bytes each).
    std::uint64_t n = 0;
    for (const auto& [id, off] : ci.message_index_offsets) {
      std::uint64_t len = 0;
      std::memcpy(&len, s.bytes.data() + off + 1, 8);
      n += (len - 2 - 4) / 16;
    }
    before += n;
    s.chunk_ends.emplace_back(ci.chunk_start_offset + ci.chunk_length, before);
  }
  return s;
}

std::uint64_t expected_messages(const Sample& s, std::uint64_t cut) {
  std::uint64_t n = 0;
  for (const auto& [end, count] : s.chunk_ends) {
    if (end <= cut) n = count;
  }
  return n;
}

class McapRecovery : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRecovery, AFileCutAnywhereReadsUpToItsLastCompleteChunk) {
  const std::string dir = testing::temp_dir("mcap-cut");
  const Sample s = make(dir, GetParam());
  ASSERT_GT(s.chunk_ends.size(), 5u);
  std::vector<std::uint64_t> cuts;
  for (std::uint64_t k = 0; k < s.bytes.size(); k += 1 + s.bytes.size() / 300) cuts.push_back(k);
  for (const auto& [end, n] : s.chunk_ends) {
    cuts.push_back(end - 1);
    cuts.push_back(end);
    cuts.push_back(end + 1);
  }
  const std::string cut_path = dir + "/cut.mcap";
  for (const std::uint64_t cut : cuts) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    {
      std::ofstream out(cut_path, std::ios::binary | std::ios::trunc);
      out.write(s.bytes.data(), static_cast<std::streamsize>(cut));
    }
    McapReader r;
    try {
      r.open(cut_path);
    } catch (const McapError& e) {
      // Only a file without a complete magic + Header may be refused.
      EXPECT_LT(cut, 8u + 9u + 4u + 4u + 12u) << e.what();
      continue;
    }
    EXPECT_FALSE(r.has_summary());
    std::uint64_t seen = 0;
    const ReadReport rep = r.read([&](const MessageView& m) {
      EXPECT_EQ(m.sequence, seen);
      EXPECT_EQ(m.size, 100u);
      EXPECT_EQ(m.data[0], static_cast<std::uint8_t>(seen));
      ++seen;
      return true;
    });
    const std::uint64_t want = expected_messages(s, cut);
    if (cut < s.chunk_ends.back().first) {
      EXPECT_TRUE(rep.truncated) << rep.problem;
      EXPECT_EQ(seen, want);
      EXPECT_NE(rep.problem.find("truncated"), std::string::npos) << rep.problem;
      EXPECT_NE(rep.problem.find(cut_path), std::string::npos) << rep.problem;
    } else {
      EXPECT_EQ(seen, 200u);  // only the summary or the Data End is missing
    }
    EXPECT_FALSE(rep.corrupt) << rep.problem;
    EXPECT_LE(rep.good_bytes, cut);
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRecovery,
                         ::testing::Values(Compression::none, Compression::lz4, Compression::zstd),
                         [](const auto& info) { return std::string(compression_name(info.param)); });

TEST(McapRecovery, ADamagedChunkStopsTheReadWithItsOffset) {
  const std::string dir = testing::temp_dir("mcap-bad");
  for (Compression c : {Compression::none, Compression::zstd, Compression::lz4}) {
    const Sample s = make(dir, c);
    std::string bad = s.bytes;
    // A byte in the middle of the third chunk's records.
    const std::uint64_t at = s.chunk_ends[1].first + (s.chunk_ends[2].first - s.chunk_ends[1].first) * 3 / 4;
    bad[at] = static_cast<char>(bad[at] ^ 0x5A);
    const std::string path = dir + "/bad.mcap";
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    McapReader r;
    r.open(path);
    std::uint64_t seen = 0;
    const ReadReport rep = r.read([&](const MessageView&) {
      ++seen;
      return true;
    });
    EXPECT_TRUE(rep.corrupt) << compression_name(c);
    EXPECT_EQ(seen, s.chunk_ends[1].second) << compression_name(c);
    EXPECT_NE(rep.problem.find("Chunk at byte"), std::string::npos) << rep.problem;
  }
}

TEST(McapRecovery, AnImpossibleRecordLengthIsATruncationNotACrash) {
  const std::string dir = testing::temp_dir("mcap-len");
  const Sample s = make(dir, Compression::zstd);
  std::string bad = s.bytes;
  const std::uint64_t at = s.chunk_ends[0].first;  // the first message index record after chunk 1
  ASSERT_EQ(bad[at], 0x07);
  const std::uint64_t huge = 0x7FFFFFFFFFFFFFFFull;
  std::memcpy(bad.data() + at + 1, &huge, 8);
  const std::string path = dir + "/len.mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
  McapReader r;
  r.open(path);
  std::uint64_t seen = 0;
  const ReadReport rep = r.read([&](const MessageView&) {
    ++seen;
    return true;
  });
  EXPECT_TRUE(rep.truncated);
  EXPECT_EQ(seen, s.chunk_ends[0].second);
  EXPECT_NE(rep.problem.find("MessageIndex"), std::string::npos) << rep.problem;
}

TEST(McapRecovery, AWriterThatNeverClosedLeavesItsFlushedChunks) {
  // The state a kill -9 leaves: the writer is gone without close(); here we read the file
  // while the writer is still open, which is what the kernel has after SIGKILL.
  const std::string dir = testing::temp_dir("mcap-open");
  McapWriter w;
  WriterOptions o;
  o.chunk_size = 1 << 20;
  o.max_chunk_duration_ns = 0;
  w.open(dir + "/open.mcap", o);
  const auto ch = w.add_channel(w.add_schema("s", "omgidl", "x"), "t", "cdr", {});
  const std::uint8_t b[8] = {0, 1, 0, 0, 1, 2, 3, 4};
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(w.write_message(ch, 0, 10 + i, 0, b, 8));
  ASSERT_TRUE(w.flush_chunk());
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(w.write_message(ch, 0, 100 + i, 0, b, 8));  // not flushed
  McapReader r;
  r.open(dir + "/open.mcap");
  EXPECT_FALSE(r.has_summary());
  EXPECT_NE(r.summary_problem().find("not closed"), std::string::npos) << r.summary_problem();
  const ReadReport rep = r.read({});
  EXPECT_EQ(rep.messages, 50u);
  EXPECT_TRUE(rep.truncated);
  ASSERT_TRUE(w.close());
}


// What SIGKILL leaves of a writer that commits each message as it arrives (dtr-record): the
// kernel holds every committed byte, including the chunk still open, and the reader gets
// every committed message back. Read while the writer is open (the kernel's view after a
// kill), after every commit, and cut inside the last write(2) (a kill during the write).
// (compression, mode): 0 commit() with write(2), 1 commit() through the mapping of reserved
// space, 2 no commit but the log PATH.wal (what dtr-record does).
class McapStreamRecovery : public ::testing::TestWithParam<std::tuple<Compression, int>> {};

// The first `n` bytes of a file (the log is megabytes of reserved space).
std::string read_prefix(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

TEST_P(McapStreamRecovery, EveryCommittedMessageSurvivesAKillAtAnyPoint) {
  const std::string dir = testing::temp_dir("mcap-stream");
  const std::string path = dir + "/live.mcap";
  McapWriter w;
  WriterOptions o;
  o.compression = std::get<0>(GetParam());
  const int mode = std::get<1>(GetParam());
  o.mapped = mode == 1;
  o.wal = mode == 2;
  o.chunk_size = 4096;  // a chunk closes every 30-40 messages
  o.max_chunk_duration_ns = 0;
  w.open(path, o);
  const auto ch = w.add_channel(w.add_schema("s", "omgidl", "struct S { long x; };"), "t", "cdr", {});
  auto read = [](const std::string& file, ReadReport& rep) {
    McapReader r;
    r.open(file);
    std::uint64_t seen = 0;
    rep = r.read([&](const MessageView& m) {
      EXPECT_EQ(m.sequence, seen);
      EXPECT_EQ(m.size, 100u);
      EXPECT_EQ(m.data[0], static_cast<std::uint8_t>(seen));
      EXPECT_EQ(m.data[99], static_cast<std::uint8_t>(seen + 99));
      ++seen;
      return true;
    });
    return seen;
  };
  std::vector<std::uint8_t> p(100);
  std::uint64_t before = w.file_offset();
  std::size_t open_chunk_reads = 0;
  const std::string cut_path = dir + "/cut.mcap";
  for (std::uint32_t i = 0; i < 300; ++i) {
    SCOPED_TRACE("message " + std::to_string(i));
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i + k);
    const std::uint32_t chunks = w.statistics().chunk_count;
    // The log as it was before this message (for the kill between a chunk and the log's reset).
    std::string wal_before;
    if (mode == 2) {
      const std::string h = read_prefix(path + ".wal", kWalHeader);
      ASSERT_EQ(h.size(), kWalHeader);
      std::uint64_t len = 0;
      std::memcpy(&len, h.data() + 16, 8);
      wal_before = read_prefix(path + ".wal", kWalHeader + len);
    }
    ASSERT_TRUE(w.write_message(ch, i, 100 + i, 100 + i, p.data(), p.size()));
    if (mode != 2) {
      ASSERT_TRUE(w.commit()) << w.error();
    }
    // A chunk that closed here got its header written over after its last bytes: a cut of
    // today's bytes before that point is not a state the file ever was in.
    const bool closed_one = w.statistics().chunk_count != chunks;
    ReadReport rep;
    EXPECT_EQ(read(path, rep), i + 1u);  // nothing committed is lost
    EXPECT_TRUE(rep.truncated) << rep.problem;
    EXPECT_FALSE(rep.corrupt) << rep.problem;
    if (rep.problem.find("that the writer had open") != std::string::npos) ++open_chunk_reads;
    if (mode == 2 && closed_one) {
      // Killed after the chunk was written, before the log was reset: the log is stale (its
      // records are the chunk's) and must not be read twice.
      const std::string now = testing::read_file(path + ".wal");
      std::string stale = now;
      stale.replace(0, wal_before.size(), wal_before);
      std::ofstream(path + ".wal", std::ios::binary | std::ios::trunc) << stale;
      ReadReport sr;
      EXPECT_EQ(read(path, sr), i + 1u);
      EXPECT_EQ(sr.wal_records, 0u);
      std::ofstream(path + ".wal", std::ios::binary | std::ios::trunc) << now;
    }
    if (mode != 2 && i % 7 == 3 && !closed_one) {
      // Killed inside the write of message i: every earlier message, and i or not.
      const std::string bytes = testing::read_file(path).substr(0, w.file_offset());
      if (o.mapped) {
        // What a kill leaves: the reserved zeros after the data.
        EXPECT_GT(static_cast<std::uint64_t>(testing::file_size(path)), w.file_offset());
      }
      for (const std::uint64_t cut : {before + 1, (before + bytes.size()) / 2, std::uint64_t{bytes.size() - 1}}) {
        std::ofstream(cut_path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
        ReadReport cr;
        const std::uint64_t n = read(cut_path, cr);
        EXPECT_GE(n, i) << "cut at " << cut;
        EXPECT_LE(n, i + 1u) << "cut at " << cut;
        EXPECT_FALSE(cr.corrupt) << cr.problem;
      }
    }
    before = w.file_offset();
  }
  EXPECT_GT(open_chunk_reads, 250u);  // most reads ended in the open chunk
  // Closed, the same writer's file is complete and every CRC holds.
  ASSERT_TRUE(w.close()) << w.error();
  ReadReport rep;
  EXPECT_EQ(read(path, rep), 300u);
  EXPECT_TRUE(rep.ok()) << rep.problem;
  EXPECT_TRUE(rep.data_crc_checked);
  McapReader r;
  r.open(path);
  EXPECT_TRUE(r.has_summary()) << r.summary_problem();
  EXPECT_EQ(r.summary_statistics().message_count, 300u);
  EXPECT_GT(r.chunk_indexes().size(), 5u);
  EXPECT_EQ(static_cast<std::uint64_t>(testing::file_size(path)), w.file_offset());  // no reserved space left
  EXPECT_FALSE(testing::file_exists(path + ".wal"));  // a closed file needs no log
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapStreamRecovery,
                         ::testing::Combine(::testing::Values(Compression::none, Compression::lz4, Compression::zstd),
                                            ::testing::Values(0, 1, 2)),
                         [](const auto& info) {
                           const int m = std::get<1>(info.param);
                           return std::string(compression_name(std::get<0>(info.param))) +
                                  (m == 0 ? "_write" : m == 1 ? "_mapped" : "_wal");
                         });

// issue 18: a chunk of a few bytes that claims 4 GiB uncompressed. The reader used to size
// its buffer from the claim (a 4 GiB zero-filled allocation from a 100-byte file); now every
// allocation is bounded by what the compressed bytes can expand to and by max_chunk_bytes.
namespace hostile {
void le(std::string& s, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void record(std::string& f, Opcode code, const std::string& body) {
  f.push_back(static_cast<char>(code));
  le(f, body.size(), 8);
  f += body;
}
std::string string_field(const std::string& s) {
  std::string o;
  le(o, s.size(), 4);
  return o + s;
}
std::string file_with_chunk(const std::string& compression, std::uint64_t claimed,
                            const std::string& records) {
  std::string f(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
  record(f, Opcode::header, string_field("") + string_field("hostile"));
  std::string chunk;
  le(chunk, 1, 8);        // message_start_time
  le(chunk, 2, 8);        // message_end_time
  le(chunk, claimed, 8);  // uncompressed_size
  le(chunk, 0, 4);        // uncompressed_crc
  chunk += string_field(compression);
  le(chunk, records.size(), 8);
  chunk += records;
  record(f, Opcode::chunk, chunk);
  return f;  // no Data End: the reader stops at the chunk either way
}
long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}
}  // namespace hostile

TEST(McapRecovery, AChunkClaiming4GiBFromATinyFileIsRefusedBeforeAllocating) {
  const std::string dir = testing::temp_dir("mcap_4gib");
  // 4 GiB - 1 (under the old limit of 1 << 32) is above the reader's maximum; 2 GiB - 16 is
  // below it but more than 16 bytes can expand to.
  const std::vector<std::tuple<std::string, std::uint64_t, std::string>> cases = {
      {"zstd", 0xFFFFFFFFull, "4294967295 exceeds the reader's maximum of 2147483648 bytes"},
      {"lz4", 0xFFFFFFFFull, "4294967295 exceeds the reader's maximum"},
      {"zstd", 0x7FFFFFF0ull, "2147483632 is implausible: 16 compressed bytes expand to at most"},
      {"lz4", 0x7FFFFFF0ull, "2147483632 is implausible: 16 compressed bytes expand to at most 4144"},
  };
  for (const auto& [compression, claim, message] : cases) {
    const std::string bytes = hostile::file_with_chunk(compression, claim, std::string(16, '\x01'));
    const std::string path = dir + "/claim-" + compression + std::to_string(claim) + ".mcap";
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    const long rss_before = hostile::max_rss_kib();
    McapReader r;
    r.open(path);
    const ReadReport rep = r.read([](const MessageView&) { return true; });
    EXPECT_TRUE(rep.corrupt) << compression;
    EXPECT_NE(rep.problem.find(message), std::string::npos) << rep.problem;
    EXPECT_NE(rep.problem.find(path), std::string::npos) << rep.problem;
    // No gigabytes touched on the way (the old code zero-filled 4 GiB before failing).
    EXPECT_LT(hostile::max_rss_kib() - rss_before, 256L * 1024) << compression;
  }
}

TEST(McapRecovery, AChunkAboveTheConfiguredMaximumIsRefused) {
  const std::string dir = testing::temp_dir("mcap_max");
  // An honest uncompressed chunk of 64 KiB (one record of an opcode readers skip), read with
  // a 16 KiB maximum.
  std::string records;
  hostile::record(records, static_cast<Opcode>(0x7F), std::string(65536 - 9, '\0'));
  const std::string bytes = hostile::file_with_chunk("", 65536, records);
  const std::string path = dir + "/big.mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  McapReader r;
  r.open(path);
  ReadOptions o;
  o.max_chunk_bytes = 16384;
  const ReadReport rep = r.read([](const MessageView&) { return true; }, o);
  EXPECT_TRUE(rep.corrupt);
  EXPECT_NE(rep.problem.find("exceeds the reader's maximum of 16384 bytes"), std::string::npos)
      << rep.problem;
  // The default maximum reads it.
  const ReadReport ok = r.read([](const MessageView&) { return true; });
  EXPECT_FALSE(ok.corrupt) << ok.problem;
}

TEST(McapRecovery, AZstdChunkWhoseFrameDeclaresAnotherSizeIsRefused) {
  const std::string dir = testing::temp_dir("mcap_zstd_size");
  Codec codec;
  const std::string plain(1000, 'x');
  std::vector<std::uint8_t> packed;
  ASSERT_EQ(codec.compress(Compression::zstd, 3, reinterpret_cast<const std::uint8_t*>(plain.data()),
                           plain.size(), packed),
            nullptr);
  const std::string records(packed.begin(), packed.end());
  const std::string path = dir + "/zstd.mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << hostile::file_with_chunk("zstd", 200000, records);
  McapReader r;
  r.open(path);
  const ReadReport rep = r.read([](const MessageView&) { return true; });
  EXPECT_TRUE(rep.corrupt);
  EXPECT_NE(rep.problem.find("the frames declare 1000 bytes, the chunk header 200000"),
            std::string::npos)
      << rep.problem;
}

}  // namespace
}  // namespace dtr::mcap
