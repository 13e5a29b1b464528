#pragma once
// MCAP records (format major version 0, https://mcap.dev/spec): opcodes and the decoded
// forms of the records this library writes and reads. Integers are little-endian; a String
// is a uint32 byte length + UTF-8; a Map and an Array carry a uint32 byte length; every
// record is <opcode u8><content length u64><content>.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtr::mcap {

// Leading and trailing magic: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kRecordPrefix = 9;  // opcode + content length
// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr std::size_t kFooterContent = 20;
// The length a writer puts in a Chunk record it streams into the file as its records arrive
// (McapWriter::commit), and in that chunk's records length, until the chunk closes and the
// real lengths are written over them. 2^53 - 1: a file cut there (SIGKILL) reads as a record
// that never ends, so a standard stream reader stops before it (JavaScript's largest exact
// integer, which @mcap/core still takes as a length); McapReader recovers its records.
inline constexpr std::uint64_t kOpenChunkLength = (std::uint64_t{1} << 53) - 1;
// PATH.wal of a writer with WriterOptions::wal: this magic, u64 the offset in PATH where the
// open chunk goes, u64 the bytes of records that follow the 32-byte header (written after
// them), u64 reserved; then the open chunk's records as they were appended.
inline constexpr unsigned char kWalMagic[8] = {'D', 'T', 'R', 'W', 'A', 'L', '0', '1'};
inline constexpr std::size_t kWalHeader = 32;
inline constexpr std::size_t kFooterAndMagic = kRecordPrefix + kFooterContent + sizeof(kMagic);

enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};
const char* opcode_name(std::uint8_t op) noexcept;

// Errors while opening or writing a file (set-up, I/O); reading problems of a damaged
// file are reported as values (ReadReport), not thrown.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  McapError(const std::string& what, int errno_value) : std::runtime_error(what), errno_(errno_value) {}
  int errno_value() const noexcept { return errno_; }  // 0 when not from a system call

 private:
  int errno_ = 0;
};

using StringMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  StringMap metadata;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;                          // with opcode and length
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct Metadata {
  std::string name;
  StringMap metadata;
};

struct Attachment {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string name;
  std::string media_type;
  std::string data;
};

struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

// A message as delivered by the reader: `data` points into the reader's buffer and is
// valid during the callback only.
struct MessageView {
  const Channel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

}  // namespace dtr::mcap
