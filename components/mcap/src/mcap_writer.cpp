#include "dtr/mcap/mcap_writer.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>

#include <cerrno>
#include <cstring>

#include "dtr/mcap/byte_writer.hpp"

namespace dtr::mcap {
namespace {
constexpr std::uint8_t op(Opcode o) { return static_cast<std::uint8_t>(o); }
constexpr std::uint64_t kMapWindow = 4u << 20;  // mapped writer: reserved and mapped at a time
}  // namespace

McapWriter::~McapWriter() {
  if (is_open()) close();
  unmap();
  wal_close(false);
}

void McapWriter::open(const std::string& path, const WriterOptions& options) {
  if (is_open()) throw McapError(path_ + ": writer already open");
  const int flags = (options.mapped ? O_RDWR : O_WRONLY) | O_CREAT | O_CLOEXEC | (options.exclusive ? O_EXCL : O_TRUNC);
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == EEXIST) throw McapError(path + ": cannot create: the file exists (never overwritten)", err);
    throw McapError(path + ": cannot create: " + std::strerror(err), err);
  }
  fd_ = fd;
  path_ = path;
  options_ = options;
  error_.clear();
  offset_ = 0;
  data_crc_.reset();
  chunk_.clear();
  chunk_.reserve(options_.chunk_size + (64u << 10));
  chunk_bytes_ = 0;
  for (auto& entries : index_) entries.clear();
  chunk_has_messages_ = false;
  streaming_ = false;
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  attachment_indexes_.clear();
  metadata_indexes_.clear();
  stats_ = Statistics{};

  scratch_.clear();
  ByteWriter w(scratch_);
  w.bytes(kMagic, sizeof(kMagic));
  const std::size_t at = w.begin_record(op(Opcode::header));
  w.string(options_.profile);
  w.string(options_.library);
  w.end_record(at);
  if (!write_file(scratch_.data(), scratch_.size())) throw McapError(error_);
  if (options_.wal && !wal_open()) throw McapError(error_);
}

bool McapWriter::fail(const std::string& what) {
  error_ = path_ + ": " + what;
  unmap();
  wal_close(false);  // what it holds may still be read
  if (fd_ >= 0) {
    if (options_.mapped && ::ftruncate(fd_, static_cast<off_t>(offset_)) != 0) {
      // The reserved zeros stay; readers take them as the end of the data.
    }
    ::close(fd_);
  }
  fd_ = -1;
  return false;
}

void McapWriter::unmap() noexcept {
  if (map_ != nullptr) ::munmap(map_, kMapWindow);
  map_ = nullptr;
}

bool McapWriter::map_at(std::uint64_t at) {
  unmap();
  const std::uint64_t start = at - at % kMapWindow;
  // The blocks first: a store into a hole of a shared mapping that the disk cannot hold
  // raises SIGBUS; posix_fallocate says ENOSPC instead.
  if (const int e = ::posix_fallocate(fd_, static_cast<off_t>(start), static_cast<off_t>(kMapWindow)); e != 0) {
    return fail("cannot reserve " + std::to_string(kMapWindow >> 20) + " MiB at byte " + std::to_string(start) +
                ": " + std::strerror(e));
  }
  void* p = ::mmap(nullptr, kMapWindow, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(start));
  if (p == MAP_FAILED) return fail(std::string("mmap failed: ") + std::strerror(errno));
  map_ = static_cast<std::uint8_t*>(p);
  map_start_ = start;
  return true;
}

namespace {
void put_u64(std::uint8_t* at, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) at[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
}  // namespace

bool McapWriter::wal_open() {
  const std::string wp = path_ + ".wal";
  wal_fd_ = ::open(wp.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (wal_fd_ < 0) return fail("cannot create " + wp + ": " + std::strerror(errno));
  // A chunk's records: up to chunk_size plus the message that passed it.
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::size_t cap = kWalHeader + options_.chunk_size + (4u << 20);
  cap = (cap + page - 1) / page * page;
  if (const int e = ::posix_fallocate(wal_fd_, 0, static_cast<off_t>(cap)); e != 0) {
    return fail("cannot reserve " + std::to_string(cap) + " bytes for " + wp + ": " + std::strerror(e));
  }
  void* p = ::mmap(nullptr, cap, PROT_READ | PROT_WRITE, MAP_SHARED, wal_fd_, 0);
  if (p == MAP_FAILED) return fail("cannot map " + wp + ": " + std::strerror(errno));
  wal_map_ = static_cast<std::uint8_t*>(p);
  wal_cap_ = cap;
  std::memcpy(wal_map_, kWalMagic, sizeof kWalMagic);
  wal_reset();
  return true;
}

void McapWriter::wal_reset() noexcept {
  if (wal_map_ == nullptr) return;
  put_u64(wal_map_ + 16, 0);  // empty first: a kill from here on finds nothing to replay
  std::atomic_signal_fence(std::memory_order_seq_cst);
  put_u64(wal_map_ + 8, offset_);
  wal_len_ = 0;
}

bool McapWriter::wal_append(const std::uint8_t* data, std::size_t size) {
  if (wal_map_ == nullptr) return true;
  if (kWalHeader + wal_len_ + size > wal_cap_) {
    // Larger than the chunk's worst case (a message of megabytes): grow the file and map.
    const std::size_t cap = (kWalHeader + wal_len_ + size) * 2;
    if (const int e = ::posix_fallocate(wal_fd_, 0, static_cast<off_t>(cap)); e != 0) {
      return fail("cannot grow " + path_ + ".wal: " + std::strerror(e));
    }
    void* p = ::mremap(wal_map_, wal_cap_, cap, MREMAP_MAYMOVE);
    if (p == MAP_FAILED) return fail("cannot map " + path_ + ".wal: " + std::strerror(errno));
    wal_map_ = static_cast<std::uint8_t*>(p);
    wal_cap_ = cap;
  }
  if (wal_len_ == 0) put_u64(wal_map_ + 8, offset_);  // the open chunk will start here
  std::memcpy(wal_map_ + kWalHeader + wal_len_, data, size);
  wal_len_ += size;
  std::atomic_signal_fence(std::memory_order_seq_cst);  // the record before its length
  put_u64(wal_map_ + 16, wal_len_);
  return true;
}

void McapWriter::wal_close(bool remove) noexcept {
  if (wal_map_ != nullptr) ::munmap(wal_map_, wal_cap_);
  wal_map_ = nullptr;
  if (wal_fd_ >= 0) ::close(wal_fd_);
  wal_fd_ = -1;
  if (remove) ::unlink((path_ + ".wal").c_str());
}

bool McapWriter::write_file(const std::uint8_t* data, std::size_t size, bool data_section) {
  if (fd_ < 0) return false;
  if (data_section) data_crc_.update(data, size);
  if (options_.mapped) {
    std::size_t done = 0;
    while (done < size) {
      if (map_ == nullptr || offset_ < map_start_ || offset_ >= map_start_ + kMapWindow) {
        if (!map_at(offset_)) return false;
      }
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size - done, map_start_ + kMapWindow - offset_));
      std::memcpy(map_ + (offset_ - map_start_), data + done, n);
      done += n;
      offset_ += n;
    }
    return true;
  }
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(std::string("write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  offset_ += size;
  return true;
}

bool McapWriter::pwrite_file(const std::uint8_t* data, std::size_t size, std::uint64_t at) {
  if (fd_ < 0) return false;
  if (map_ != nullptr && at >= map_start_ && at + size <= map_start_ + kMapWindow) {
    std::memcpy(map_ + (at - map_start_), data, size);
    return true;
  }
  // Elsewhere (an earlier window): pwrite(2) and the mapping share the page cache.
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(at + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(std::string("write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void McapWriter::append_chunk_header(std::vector<std::uint8_t>& out, std::uint64_t start, std::uint64_t end,
                                     std::uint64_t uncompressed, std::uint32_t crc, const std::string& field,
                                     std::uint64_t body_size, std::uint64_t record_length) const {
  ByteWriter w(out);
  w.u8(op(Opcode::chunk));
  w.u64(record_length);
  w.u64(start);
  w.u64(end);
  w.u64(uncompressed);
  w.u32(crc);
  w.string(field);
  w.u64(body_size);
}

void McapWriter::append_schema(const Schema& s, std::vector<std::uint8_t>& out) const {
  ByteWriter w(out);
  const std::size_t at = w.begin_record(op(Opcode::schema));
  w.u16(s.id);
  w.string(s.name);
  w.string(s.encoding);
  w.string(s.data);  // uint32 length-prefixed bytes
  w.end_record(at);
}

void McapWriter::append_channel(const Channel& c, std::vector<std::uint8_t>& out) const {
  ByteWriter w(out);
  const std::size_t at = w.begin_record(op(Opcode::channel));
  w.u16(c.id);
  w.u16(c.schema_id);
  w.string(c.topic);
  w.string(c.message_encoding);
  w.string_map(c.metadata);
  w.end_record(at);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  for (const Schema& s : schemas_) {
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  }
  if (schemas_.size() >= 0xFFFEu) throw McapError(path_ + ": too many schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  const std::size_t before = chunk_.size();
  append_schema(s, chunk_);
  chunk_bytes_ += chunk_.size() - before;
  if (!wal_append(chunk_.data() + before, chunk_.size() - before)) throw McapError(error_);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const StringMap& metadata) {
  if (schema_id > schemas_.size()) throw McapError(path_ + ": unknown schema id " + std::to_string(schema_id));
  if (channels_.size() >= 0xFFFEu) throw McapError(path_ + ": too many channels");
  // Ids start at 1 (0 is valid for channels, but 1.. reads better next to schema ids).
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding,
            metadata};
  const std::size_t before = chunk_.size();
  append_channel(c, chunk_);
  chunk_bytes_ += chunk_.size() - before;
  if (!wal_append(chunk_.data() + before, chunk_.size() - before)) throw McapError(error_);
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

bool McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence,
                               std::uint64_t log_time, std::uint64_t publish_time,
                               const std::uint8_t* data, std::size_t size) {
  if (!is_open()) {
    if (error_.empty()) error_ = "writer not open";
    return false;
  }
  if (channel_id == 0 || channel_id > channels_.size()) {
    error_ = path_ + ": message on unknown channel " + std::to_string(channel_id);
    return false;
  }
  // The record's 31 bytes of prefix and fields at once, then the payload (no per-byte appends).
  const std::uint64_t offset = chunk_bytes_;
  std::uint8_t head[1 + 8 + 2 + 4 + 8 + 8];
  auto le = [&head](std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) head[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  head[0] = op(Opcode::message);
  le(1, 2 + 4 + 8 + 8 + size, 8);
  le(9, channel_id, 2);
  le(11, sequence, 4);
  le(15, log_time, 8);
  le(23, publish_time, 8);
  if (wal_map_ != nullptr && kWalHeader + wal_len_ + sizeof head + size > wal_cap_ && !chunk_.empty()) {
    if (!flush_chunk()) return false;  // keeps a chunk within what the log maps
  }
  chunk_.insert(chunk_.end(), head, head + sizeof head);
  chunk_.insert(chunk_.end(), data, data + size);
  chunk_bytes_ += sizeof head + size;
  if (wal_map_ != nullptr && !wal_append(chunk_.data() + chunk_.size() - sizeof head - size, sizeof head + size)) {
    return false;
  }
  if (index_.size() <= channel_id) index_.resize(channel_id + 1u);
  index_[channel_id].emplace_back(log_time, offset);
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time;
    chunk_has_messages_ = true;
  } else {
    if (log_time < chunk_start_) chunk_start_ = log_time;
    if (log_time > chunk_end_) chunk_end_ = log_time;
  }
  if (stats_.message_count == 0 || log_time < stats_.message_start_time) {
    stats_.message_start_time = log_time;
  }
  if (log_time > stats_.message_end_time) stats_.message_end_time = log_time;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_bytes_ >= options_.chunk_size ||
      (options_.max_chunk_duration_ns > 0 && chunk_end_ - chunk_start_ >= options_.max_chunk_duration_ns)) {
    return flush_chunk();
  }
  return true;
}

bool McapWriter::flush_if_older(std::uint64_t now) {
  if (!chunk_has_messages_ || options_.max_chunk_duration_ns == 0) return true;
  if (now > chunk_start_ && now - chunk_start_ >= options_.max_chunk_duration_ns) return flush_chunk();
  return true;
}

bool McapWriter::commit() {
  if (!is_open()) return false;
  if (chunk_.empty()) return true;
  if (!streaming_) {
    // The chunk's header with open lengths (kOpenChunkLength), written over when it closes.
    streaming_ = true;
    stream_offset_ = offset_;
    stream_compression_ = options_.compression;
    stream_body_ = 0;
    stream_body_crc_.reset();
    stream_records_crc_.reset();
    scratch_.clear();
    append_chunk_header(scratch_, chunk_has_messages_ ? chunk_start_ : 0, chunk_has_messages_ ? chunk_end_ : 0,
                        kOpenChunkLength, 0, compression_field(stream_compression_), kOpenChunkLength,
                        kOpenChunkLength);
    stream_header_size_ = scratch_.size();
    if (stream_compression_ != Compression::none) {
      if (const char* e = codec_.stream_begin(stream_compression_, options_.zstd_level, scratch_)) {
        return fail(std::string("chunk compression failed: ") + e);
      }
    }
    stream_body_ = scratch_.size() - stream_header_size_;
    stream_body_crc_.update(scratch_.data() + stream_header_size_, stream_body_);
    // Not yet in the data section's CRC: the header changes when the chunk closes.
    if (!write_file(scratch_.data(), scratch_.size(), false)) return false;
  }
  stream_records_crc_.update(chunk_.data(), chunk_.size());
  const std::uint8_t* body = chunk_.data();
  std::size_t body_size = chunk_.size();
  if (stream_compression_ != Compression::none) {
    compressed_.clear();
    if (const char* e = codec_.stream_flush(chunk_.data(), chunk_.size(), compressed_)) {
      return fail(std::string("chunk compression failed: ") + e);
    }
    body = compressed_.data();
    body_size = compressed_.size();
  }
  stream_body_crc_.update(body, body_size);
  stream_body_ += body_size;
  if (!write_file(body, body_size, false)) return false;
  if (options_.mapped) {
    // The open chunk's records length says how many body bytes are committed (the reserved
    // zeros after them are not the chunk's); its record length stays kOpenChunkLength.
    std::atomic_signal_fence(std::memory_order_seq_cst);  // the body before the length
    std::uint8_t le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(stream_body_ >> (8 * i));
    if (!pwrite_file(le, sizeof le, stream_offset_ + stream_header_size_ - 8)) return false;
  }
  chunk_.clear();
  return true;
}

bool McapWriter::flush_streamed_chunk() {
  // The rest of the records and the frame's end, then the real header over the open one.
  const std::uint8_t* body = chunk_.data();
  std::size_t body_size = chunk_.size();
  stream_records_crc_.update(chunk_.data(), chunk_.size());
  if (stream_compression_ != Compression::none) {
    compressed_.clear();
    if (const char* e = codec_.stream_end(chunk_.data(), chunk_.size(), compressed_)) {
      return fail(std::string("chunk compression failed: ") + e);
    }
    body = compressed_.data();
    body_size = compressed_.size();
  }
  stream_body_crc_.update(body, body_size);
  stream_body_ += body_size;
  if (body_size > 0 && !write_file(body, body_size, false)) return false;

  const std::string field = compression_field(stream_compression_);
  ChunkIndex ci;
  ci.message_start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.message_end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.chunk_start_offset = stream_offset_;
  ci.compression = field;
  ci.compressed_size = stream_body_;
  ci.uncompressed_size = chunk_bytes_;
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + field.size() + 8 + stream_body_;
  ci.chunk_length = kRecordPrefix + content;
  scratch_.clear();
  append_chunk_header(scratch_, ci.message_start_time, ci.message_end_time, ci.uncompressed_size,
                      stream_records_crc_.value(), field, stream_body_, content);
  if (scratch_.size() != stream_header_size_) return fail("chunk header changed size");  // not reached
  if (!pwrite_file(scratch_.data(), scratch_.size(), stream_offset_)) return false;
  data_crc_.update(scratch_.data(), scratch_.size());
  data_crc_.append(stream_body_crc_.value(), stream_body_);
  streaming_ = false;
  chunk_.clear();

  if (!write_message_indexes(ci)) return false;
  chunk_bytes_ = 0;
  chunk_has_messages_ = false;
  wal_reset();
  return true;
}

bool McapWriter::flush_chunk() {
  if (!is_open()) return false;
  if (streaming_) return flush_streamed_chunk();
  if (chunk_.empty()) return true;
  const std::uint32_t crc = Crc32::of(chunk_.data(), chunk_.size());
  if (const char* e = codec_.compress(options_.compression, options_.zstd_level, chunk_.data(),
                                      chunk_.size(), compressed_)) {
    return fail(std::string("chunk compression failed: ") + e);
  }
  // An incompressible chunk is stored as it is (the compression field says so).
  Compression used = options_.compression;
  const std::uint8_t* body = compressed_.data();
  std::size_t body_size = compressed_.size();
  if (used != Compression::none && body_size >= chunk_.size()) {
    used = Compression::none;
    body = chunk_.data();
    body_size = chunk_.size();
  }
  const std::string field = compression_field(used);

  ChunkIndex ci;
  ci.message_start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.message_end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.chunk_start_offset = offset_;
  ci.compression = field;
  ci.compressed_size = body_size;
  ci.uncompressed_size = chunk_.size();

  scratch_.clear();
  ByteWriter w(scratch_);
  w.u8(op(Opcode::chunk));
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + field.size() + 8 + body_size;
  w.u64(content);
  w.u64(ci.message_start_time);
  w.u64(ci.message_end_time);
  w.u64(ci.uncompressed_size);
  w.u32(crc);
  w.string(field);
  w.u64(body_size);
  // The records go straight from their buffer (no copy of a large chunk).
  if (!write_file(scratch_.data(), scratch_.size())) return false;
  if (!write_file(body, body_size)) return false;
  ci.chunk_length = kRecordPrefix + content;

  if (!write_message_indexes(ci)) return false;
  chunk_.clear();
  chunk_bytes_ = 0;
  chunk_has_messages_ = false;
  wal_reset();  // after the chunk is in the file: a kill before finds it there (the log is then stale)
  return true;
}

// After a chunk: its Message Index records (one per channel it holds), the optional
// fdatasync, and its Chunk Index entry for the summary. Both ways of closing a chunk end so.
bool McapWriter::write_message_indexes(ChunkIndex& ci) {
  scratch_.clear();
  ByteWriter w(scratch_);
  const std::uint64_t index_start = offset_;
  for (std::size_t channel = 0; channel < index_.size(); ++channel) {
    auto& entries = index_[channel];
    if (entries.empty()) continue;
    ci.message_index_offsets[static_cast<std::uint16_t>(channel)] = index_start + scratch_.size();
    const std::size_t at = w.begin_record(op(Opcode::message_index));
    w.u16(static_cast<std::uint16_t>(channel));
    w.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      w.u64(t);
      w.u64(off);
    }
    w.end_record(at);
    entries.clear();
  }
  ci.message_index_length = scratch_.size();
  if (!scratch_.empty() && !write_file(scratch_.data(), scratch_.size())) return false;
  if (options_.sync_chunks && ::fdatasync(fd_) != 0) {
    return fail(std::string("fdatasync failed: ") + std::strerror(errno));
  }
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  return true;
}

bool McapWriter::add_metadata(const std::string& name, const StringMap& metadata) {
  // Outside chunks; an unstreamed open chunk stays in memory and follows (its Schema and
  // Channel records still come before its messages); a streamed one closes first.
  if (!is_open()) return false;
  // The log's records go where the open chunk will: nothing else may come first.
  if ((streaming_ || (wal_map_ != nullptr && !chunk_.empty())) && !flush_chunk()) return false;
  scratch_.clear();
  ByteWriter w(scratch_);
  const std::size_t at = w.begin_record(op(Opcode::metadata));
  w.string(name);
  w.string_map(metadata);
  w.end_record(at);
  metadata_indexes_.push_back(MetadataIndex{offset_, scratch_.size(), name});
  ++stats_.metadata_count;
  return write_file(scratch_.data(), scratch_.size());
}

bool McapWriter::add_attachment(const std::string& name, const std::string& media_type,
                                std::uint64_t log_time, std::uint64_t create_time,
                                const std::string& data) {
  if (!is_open()) return false;
  if ((streaming_ || (wal_map_ != nullptr && !chunk_.empty())) && !flush_chunk()) return false;
  scratch_.clear();
  ByteWriter w(scratch_);
  const std::size_t at = w.begin_record(op(Opcode::attachment));
  w.u64(log_time);
  w.u64(create_time);
  w.string(name);
  w.string(media_type);
  w.u64(data.size());
  w.bytes(data.data(), data.size());
  // CRC of the preceding fields of the record content.
  w.u32(Crc32::of(scratch_.data() + kRecordPrefix, scratch_.size() - kRecordPrefix));
  w.end_record(at);
  attachment_indexes_.push_back(
      AttachmentIndex{offset_, scratch_.size(), log_time, create_time, data.size(), name, media_type});
  ++stats_.attachment_count;
  return write_file(scratch_.data(), scratch_.size());
}

bool McapWriter::close() {
  if (!is_open()) return error_.empty();
  if (!flush_chunk()) return false;

  // Data End: CRC of every byte from the start of the file (magic included) to here.
  scratch_.clear();
  ByteWriter w(scratch_);
  const std::size_t at = w.begin_record(op(Opcode::data_end));
  w.u32(data_crc_.value());
  w.end_record(at);
  if (!write_file(scratch_.data(), scratch_.size(), false)) return false;

  // Summary section, grouped by opcode, each group located by a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary;
  ByteWriter s(summary);
  std::vector<SummaryOffset> groups;
  auto group = [&](Opcode code, auto&& emit) {
    const std::size_t begin = summary.size();
    emit();
    if (summary.size() > begin) {
      groups.push_back(SummaryOffset{op(code), summary_start + begin, summary.size() - begin});
    }
  };
  group(Opcode::schema, [&] {
    for (const Schema& sc : schemas_) append_schema(sc, summary);
  });
  group(Opcode::channel, [&] {
    for (const Channel& c : channels_) append_channel(c, summary);
  });
  group(Opcode::chunk_index, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      const std::size_t r = s.begin_record(op(Opcode::chunk_index));
      s.u64(ci.message_start_time);
      s.u64(ci.message_end_time);
      s.u64(ci.chunk_start_offset);
      s.u64(ci.chunk_length);
      s.u16_u64_map(ci.message_index_offsets);
      s.u64(ci.message_index_length);
      s.string(ci.compression);
      s.u64(ci.compressed_size);
      s.u64(ci.uncompressed_size);
      s.end_record(r);
    }
  });
  group(Opcode::attachment_index, [&] {
    for (const AttachmentIndex& a : attachment_indexes_) {
      const std::size_t r = s.begin_record(op(Opcode::attachment_index));
      s.u64(a.offset);
      s.u64(a.length);
      s.u64(a.log_time);
      s.u64(a.create_time);
      s.u64(a.data_size);
      s.string(a.name);
      s.string(a.media_type);
      s.end_record(r);
    }
  });
  group(Opcode::metadata_index, [&] {
    for (const MetadataIndex& m : metadata_indexes_) {
      const std::size_t r = s.begin_record(op(Opcode::metadata_index));
      s.u64(m.offset);
      s.u64(m.length);
      s.string(m.name);
      s.end_record(r);
    }
  });
  group(Opcode::statistics, [&] {
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    const std::size_t r = s.begin_record(op(Opcode::statistics));
    s.u64(stats_.message_count);
    s.u16(stats_.schema_count);
    s.u32(stats_.channel_count);
    s.u32(stats_.attachment_count);
    s.u32(stats_.metadata_count);
    s.u32(stats_.chunk_count);
    s.u64(stats_.message_start_time);
    s.u64(stats_.message_end_time);
    s.u16_u64_map(stats_.channel_message_counts);
    s.end_record(r);
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const SummaryOffset& g : groups) {
    const std::size_t r = s.begin_record(op(Opcode::summary_offset));
    s.u8(g.group_opcode);
    s.u64(g.group_start);
    s.u64(g.group_length);
    s.end_record(r);
  }
  // Footer; its CRC covers the summary start through summary_offset_start.
  s.u8(op(Opcode::footer));
  s.u64(kFooterContent);
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(Crc32::of(summary.data(), summary.size()));
  s.bytes(kMagic, sizeof(kMagic));
  if (!write_file(summary.data(), summary.size(), false)) return false;
  if (options_.mapped) {
    unmap();
    if (::ftruncate(fd_, static_cast<off_t>(offset_)) != 0) return fail(std::string("cannot cut the reserved space: ") + std::strerror(errno));
  }
  if (::close(fd_) != 0) {
    fd_ = -1;
    error_ = path_ + ": close failed: " + std::strerror(errno);
    return false;
  }
  fd_ = -1;
  wal_close(true);
  return true;
}

const char* opcode_name(std::uint8_t o) noexcept {
  switch (static_cast<Opcode>(o)) {
    case Opcode::header: return "Header";
    case Opcode::footer: return "Footer";
    case Opcode::schema: return "Schema";
    case Opcode::channel: return "Channel";
    case Opcode::message: return "Message";
    case Opcode::chunk: return "Chunk";
    case Opcode::message_index: return "MessageIndex";
    case Opcode::chunk_index: return "ChunkIndex";
    case Opcode::attachment: return "Attachment";
    case Opcode::attachment_index: return "AttachmentIndex";
    case Opcode::statistics: return "Statistics";
    case Opcode::metadata: return "Metadata";
    case Opcode::metadata_index: return "MetadataIndex";
    case Opcode::summary_offset: return "SummaryOffset";
    case Opcode::data_end: return "DataEnd";
  }
  return "unknown";
}

}  // namespace dtr::mcap
