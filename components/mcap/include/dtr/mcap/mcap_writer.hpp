#pragma once
// MCAP writer (https://mcap.dev/spec): magic, Header, chunked data section (Schema and
// Channel records go into the chunk that first needs them, each Chunk is followed by one
// Message Index per channel), Metadata and Attachments outside chunks, Data End with the
// data section CRC, and a summary section (Schemas, Channels, Chunk Indexes, Attachment
// and Metadata Indexes, Statistics) with one Summary Offset per group, then the Footer
// (summary CRC) and the trailing magic.
//
// Crash safety: commit() hands the records appended since the last commit to the kernel
// with one write(2) (compressed as a flushed block of the chunk's frame), into a Chunk record
// streamed into the file whose lengths say kOpenChunkLength until the chunk closes and its
// header is written over (pwrite). A process killed with SIGKILL therefore loses nothing it
// committed: the page cache holds it, and McapReader recovers the open chunk's records. A
// writer that never calls commit() writes each chunk whole when it closes (by size, by age:
// max_chunk_duration_ns of log time, or flush_if_older() from an idle loop), as before.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dtr/mcap/compression.hpp"
#include "dtr/mcap/crc32.hpp"
#include "dtr/mcap/records.hpp"

namespace dtr::mcap {

struct WriterOptions {
  Compression compression = Compression::zstd;
  int zstd_level = 1;                        // 1 = fastest
  std::size_t chunk_size = 1u << 20;         // uncompressed bytes that close a chunk
  std::uint64_t max_chunk_duration_ns = 1000000000ull;  // log-time span that closes a chunk
  bool sync_chunks = false;                  // fdatasync after each chunk (power loss)
  std::string profile;                       // Header.profile ("" = none)
  std::string library = "dtr-mcap 0.1";      // Header.library
  bool exclusive = false;                    // open() refuses an existing file (O_EXCL: never truncates)
  // Write through a shared mapping of space reserved ahead (posix_fallocate, 4 MiB at a
  // time) instead of write(2): a commit is a memcpy into the page cache, no system call.
  // The file is cut to its size when it closes; a killed writer leaves the reserved rest
  // as zeros, which McapReader reads as the end of the data.
  bool mapped = false;
  // Every record of the open chunk also goes, as it is appended, into PATH.wal through a
  // shared mapping (a memcpy: the page cache holds it at once, no system call); the chunks
  // are written whole as without it. A killed writer's PATH.wal holds the chunk it had open,
  // which McapReader reads after the file's last complete chunk. Removed by close().
  bool wal = false;
};

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();  // closes (writes the summary) if still open; errors are dropped
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates (truncates; with options.exclusive refuses an existing file, McapError with
  // errno_value() == EEXIST) `path` and writes the magic and the Header. Throws McapError.
  void open(const std::string& path, const WriterOptions& options);
  bool is_open() const noexcept { return fd_ >= 0; }

  // Registers a schema / channel and writes its record into the current chunk. Ids start
  // at 1. The same schema (name, encoding, data) registered twice gets the same id.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding, const StringMap& metadata);

  // Appends one Message record to the current chunk (closing the chunk when it is full or
  // old). Returns false after an I/O error (see error()); the file is then closed.
  bool write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);

  // Outside chunks (written at once; the open chunk follows later).
  bool add_metadata(const std::string& name, const StringMap& metadata);
  bool add_attachment(const std::string& name, const std::string& media_type,
                      std::uint64_t log_time, std::uint64_t create_time, const std::string& data);

  // Writes what was appended since the last commit into the file now (one write(2); the
  // chunk's header is written first, with open lengths, at the chunk's first commit). No-op
  // when nothing is pending. Returns false after an I/O error (the file is then closed).
  bool commit();
  // Closes the current chunk now (no-op when empty).
  bool flush_chunk();
  // Closes the current chunk when its first message is older than the configured
  // duration at log time `now` (for idle periods). Returns false only on I/O errors.
  bool flush_if_older(std::uint64_t now);
  // Writes the last chunk, Data End, the summary, the summary offsets and the footer.
  // Returns false on an I/O error (error() says which).
  bool close();

  const std::string& error() const noexcept { return error_; }
  const std::string& path() const noexcept { return path_; }
  // Bytes handed to the file so far plus the open chunk's uncommitted uncompressed bytes.
  std::uint64_t size_estimate() const noexcept { return offset_ + chunk_.size(); }
  std::uint64_t file_offset() const noexcept { return offset_; }
  const Statistics& statistics() const noexcept { return stats_; }
  const std::vector<Channel>& channels() const noexcept { return channels_; }

 private:
  bool write_file(const std::uint8_t* data, std::size_t size, bool data_section = true);
  bool pwrite_file(const std::uint8_t* data, std::size_t size, std::uint64_t at);
  bool map_at(std::uint64_t at);
  void unmap() noexcept;
  bool wal_open();
  bool wal_append(const std::uint8_t* data, std::size_t size);
  void wal_reset() noexcept;
  bool write_message_indexes(ChunkIndex& ci);
  void wal_close(bool remove) noexcept;
  bool flush_streamed_chunk();
  void append_chunk_header(std::vector<std::uint8_t>& out, std::uint64_t start, std::uint64_t end,
                           std::uint64_t uncompressed, std::uint32_t crc, const std::string& field,
                           std::uint64_t body_size, std::uint64_t record_length) const;
  bool fail(const std::string& what);
  void append_schema(const Schema& s, std::vector<std::uint8_t>& out) const;
  void append_channel(const Channel& c, std::vector<std::uint8_t>& out) const;

  int fd_ = -1;
  std::uint8_t* map_ = nullptr;  // options_.mapped: the window [map_start_, map_start_ + kMapWindow)
  std::uint64_t map_start_ = 0;
  int wal_fd_ = -1;               // options_.wal: PATH.wal, mapped at wal_map_ (wal_cap_ bytes)
  std::uint8_t* wal_map_ = nullptr;
  std::size_t wal_cap_ = 0;
  std::uint64_t wal_len_ = 0;     // record bytes in it (after its header)
  std::string path_;
  WriterOptions options_;
  std::string error_;
  std::uint64_t offset_ = 0;
  Crc32 data_crc_;

  // The open chunk: chunk_ holds its records not committed yet (all of them when the chunk
  // was never committed), chunk_bytes_ counts every record byte of the chunk.
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_bytes_ = 0;
  std::uint64_t chunk_start_ = 0;
  std::uint64_t chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  // Message Index entries (log time, offset in the chunk's records) by channel id.
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_;
  // A chunk streamed into the file (commit()): where its record starts, the header's size,
  // the compression it streams, the body bytes written and their CRC, the records' CRC.
  bool streaming_ = false;
  std::uint64_t stream_offset_ = 0;
  std::size_t stream_header_size_ = 0;
  Compression stream_compression_ = Compression::none;
  std::uint64_t stream_body_ = 0;
  Crc32 stream_body_crc_;
  Crc32 stream_records_crc_;

  std::vector<std::uint8_t> compressed_;
  std::vector<std::uint8_t> scratch_;
  Codec codec_;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  Statistics stats_;
};

}  // namespace dtr::mcap
