#pragma once
// MCAP reader: the summary when the file is complete (footer, summary CRC, Schemas,
// Channels, Chunk Indexes, Statistics, Attachment/Metadata Indexes), and a linear read of
// the data section in file order that checks every chunk's CRC and decompresses it.
//
// Recovery: the linear read never trusts the summary. It reads record after record and
// stops at the first one that is incomplete (a file cut by kill -9 or a full disk) or
// damaged (bad CRC, bad length, unknown channel), delivering every message before it, and
// says what happened and where in ReadReport. A damaged file never throws and never reads
// out of bounds. The chunk a killed writer had open (streamed by McapWriter::commit, its
// lengths still kOpenChunkLength) is read up to its last complete record (no CRC covers
// those; ReadReport says so), so a SIGKILL loses nothing the writer had committed; so is
// the chunk a writer with WriterOptions::wal had open, from PATH.wal, after the file's last
// complete record (unless a complete record starts where the log's records go).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "dtr/mcap/compression.hpp"
#include "dtr/mcap/records.hpp"

namespace dtr::mcap {

struct ReadOptions {
  // Messages with log_time in [start_time, end_time] are delivered; chunks entirely
  // outside are skipped without decompressing them.
  std::uint64_t start_time = 0;
  std::uint64_t end_time = std::numeric_limits<std::uint64_t>::max();
  // Channels to deliver (empty function = all).
  std::function<bool(const Channel&)> channel_filter;
  bool verify_crcs = true;  // chunk, attachment and data-section CRCs
  // The largest uncompressed chunk the reader allocates (the recorder's largest chunk_size_kb
  // is 1 GiB, and a chunk closes after the message that passed it). A chunk that claims more,
  // or more than its compressed bytes can expand to (Codec::decompress), is a corrupt record.
  std::uint64_t max_chunk_bytes = std::uint64_t{2} << 30;
};

struct ReadReport {
  bool data_end = false;   // the data section is complete (Data End reached)
  bool truncated = false;  // the file ends before Data End
  bool corrupt = false;    // a record is damaged (CRC, length, decoding)
  bool stopped = false;    // the callback asked to stop
  std::string problem;     // first problem, one line, with its byte offset ("" = none)
  std::uint64_t good_bytes = 0;    // end of the last complete record that was read
  std::uint64_t messages = 0;      // messages delivered
  std::uint64_t chunks = 0;        // chunks read (decompressed) or skipped by time
  bool data_crc_checked = false;   // every data byte was read and the Data End CRC matched
  std::uint64_t wal_records = 0;   // records read from PATH.wal (a killed writer's open chunk)
  bool ok() const noexcept { return data_end && !corrupt; }
};

class McapReader {
 public:
  McapReader() = default;
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // Opens the file, checks the leading magic and reads the Header; loads the summary if
  // the footer is intact. Throws McapError when the file cannot be opened or is not MCAP.
  void open(const std::string& path);

  const std::string& path() const noexcept { return path_; }
  std::uint64_t file_size() const noexcept { return size_; }
  const Header& header() const noexcept { return header_; }

  // Summary (complete files). summary_problem() says why it is missing or unusable.
  bool has_summary() const noexcept { return has_summary_; }
  const std::string& summary_problem() const noexcept { return summary_problem_; }
  const Statistics& summary_statistics() const noexcept { return summary_stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const noexcept { return chunk_indexes_; }
  const std::vector<AttachmentIndex>& attachment_indexes() const noexcept { return attachment_indexes_; }
  const std::vector<MetadataIndex>& metadata_indexes() const noexcept { return metadata_indexes_; }
  const std::vector<SummaryOffset>& summary_offsets() const noexcept { return summary_offsets_; }

  // Schemas and channels known so far (summary + those met by read()).
  const std::map<std::uint16_t, Schema>& schemas() const noexcept { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const noexcept { return channels_; }
  // Metadata and attachments met by read() (they live outside chunks).
  const std::vector<Metadata>& metadata() const noexcept { return metadata_; }
  const std::vector<Attachment>& attachments() const noexcept { return attachments_; }

  // Linear read of the data section; `on_message` returns false to stop. Can be called
  // again (each call starts from the beginning).
  ReadReport read(const std::function<bool(const MessageView&)>& on_message,
                  const ReadOptions& options = {});

 private:
  bool read_at(std::uint64_t offset, std::size_t size, std::vector<std::uint8_t>& out);
  void load_summary();
  template <typename Handle>
  void read_wal(ReadReport& rep, Handle& handle);
  std::string add_schema(const Schema& s, std::uint64_t at);
  std::string add_channel(const Channel& c, std::uint64_t at);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint64_t size_ = 0;
  Header header_;
  std::uint64_t data_start_ = 0;  // first record after the Header

  bool has_summary_ = false;
  std::string summary_problem_;
  Statistics summary_stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::vector<SummaryOffset> summary_offsets_;

  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<Metadata> metadata_;
  std::vector<Attachment> attachments_;

  std::vector<std::uint8_t> record_;
  std::vector<std::uint8_t> chunk_;
  Codec codec_;
};

}  // namespace dtr::mcap
