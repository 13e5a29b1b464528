#include "dtr/mcap/mcap_reader.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstring>

#include "dtr/mcap/byte_reader.hpp"
#include "dtr/mcap/crc32.hpp"

namespace dtr::mcap {
namespace {

constexpr std::uint8_t op(Opcode o) { return static_cast<std::uint8_t>(o); }

std::string at_byte(std::uint64_t offset) { return "at byte " + std::to_string(offset); }

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}

Schema parse_schema(ByteReader& r) {
  Schema s;
  s.id = r.u16();
  s.name = r.string();
  s.encoding = r.string();
  s.data = r.string();
  return s;
}

Channel parse_channel(ByteReader& r) {
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.string();
  c.message_encoding = r.string();
  c.metadata = r.string_map();
  return c;
}

bool same(const Schema& a, const Schema& b) {
  return a.name == b.name && a.encoding == b.encoding && a.data == b.data;
}
bool same(const Channel& a, const Channel& b) {
  return a.schema_id == b.schema_id && a.topic == b.topic &&
         a.message_encoding == b.message_encoding && a.metadata == b.metadata;
}

}  // namespace

McapReader::~McapReader() {
  if (file_) std::fclose(file_);
}

bool McapReader::read_at(std::uint64_t offset, std::size_t size, std::vector<std::uint8_t>& out) {
  out.resize(size);
  if (size == 0) return true;
  const int fd = fileno(file_);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd, out.data() + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void McapReader::open(const std::string& path) {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  path_ = path;
  schemas_.clear();
  channels_.clear();
  metadata_.clear();
  attachments_.clear();
  has_summary_ = false;
  summary_problem_.clear();
  chunk_indexes_.clear();
  attachment_indexes_.clear();
  metadata_indexes_.clear();
  summary_offsets_.clear();
  summary_stats_ = Statistics{};

  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw McapError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (fstat(fileno(file_), &st) != 0) throw McapError(path + ": cannot stat: " + std::strerror(errno));
  size_ = static_cast<std::uint64_t>(st.st_size);
  std::vector<std::uint8_t> head;
  if (size_ < sizeof(kMagic) || !read_at(0, sizeof(kMagic), head) ||
      std::memcmp(head.data(), kMagic, sizeof(kMagic)) != 0) {
    throw McapError(path + ": not an MCAP file (the leading magic 0x89 'MCAP0' CR LF is missing)");
  }
  // Header record.
  if (size_ < sizeof(kMagic) + kRecordPrefix || !read_at(sizeof(kMagic), kRecordPrefix, head)) {
    throw McapError(path + ": truncated before the end of the Header record");
  }
  ByteReader pr(head.data(), head.size());
  const std::uint8_t code = pr.u8();
  const std::uint64_t len = pr.u64();
  if (code != op(Opcode::header)) {
    throw McapError(path + ": the first record is " + opcode_name(code) + ", not a Header");
  }
  if (len > size_ - sizeof(kMagic) - kRecordPrefix) {
    throw McapError(path + ": truncated inside the Header record");
  }
  std::vector<std::uint8_t> body;
  if (!read_at(sizeof(kMagic) + kRecordPrefix, static_cast<std::size_t>(len), body)) {
    throw McapError(path + ": cannot read the Header record");
  }
  ByteReader hr(body.data(), body.size());
  header_.profile = hr.string();
  header_.library = hr.string();
  if (hr.failed()) throw McapError(path + ": malformed Header record");
  data_start_ = sizeof(kMagic) + kRecordPrefix + len;
  load_summary();
}

void McapReader::load_summary() {
  if (size_ < data_start_ + kFooterAndMagic) {
    summary_problem_ = "no footer (the file is shorter than a footer)";
    return;
  }
  std::vector<std::uint8_t> tail;
  const std::uint64_t footer_at = size_ - kFooterAndMagic;
  if (!read_at(footer_at, kFooterAndMagic, tail)) {
    summary_problem_ = "cannot read the footer";
    return;
  }
  if (std::memcmp(tail.data() + kRecordPrefix + kFooterContent, kMagic, sizeof(kMagic)) != 0) {
    summary_problem_ = "no trailing magic: the file was not closed (e.g. the writer was killed)";
    return;
  }
  ByteReader fr(tail.data(), tail.size());
  if (fr.u8() != op(Opcode::footer) || fr.u64() != kFooterContent) {
    summary_problem_ = "malformed footer record " + at_byte(footer_at);
    return;
  }
  Footer f;
  f.summary_start = fr.u64();
  f.summary_offset_start = fr.u64();
  f.summary_crc = fr.u32();
  if (f.summary_start == 0) {
    summary_problem_ = "the file has no summary section";
    return;
  }
  if (f.summary_start < data_start_ || f.summary_start > footer_at ||
      (f.summary_offset_start != 0 &&
       (f.summary_offset_start < f.summary_start || f.summary_offset_start > footer_at))) {
    summary_problem_ = "footer offsets point outside the file";
    return;
  }
  std::vector<std::uint8_t> summary;
  const std::uint64_t crc_end = footer_at + kRecordPrefix + 16;
  if (!read_at(f.summary_start, static_cast<std::size_t>(crc_end - f.summary_start), summary)) {
    summary_problem_ = "cannot read the summary section";
    return;
  }
  if (f.summary_crc != 0) {
    const std::uint32_t crc = Crc32::of(summary.data(), summary.size());
    if (crc != f.summary_crc) {
      summary_problem_ = "summary CRC mismatch (footer " + hex32(f.summary_crc) + ", computed " +
                         hex32(crc) + ")";
      return;
    }
  }
  ByteReader r(summary.data(), static_cast<std::size_t>(footer_at - f.summary_start));
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  while (r.remaining() > 0) {
    const std::uint64_t at = f.summary_start + static_cast<std::uint64_t>(r.position() - summary.data());
    const std::uint8_t code = r.u8();
    const std::uint64_t len = r.u64();
    const std::uint8_t* body = (len <= r.remaining()) ? r.take(static_cast<std::size_t>(len)) : nullptr;
    if (r.failed() || body == nullptr) {
      summary_problem_ = "malformed summary record " + at_byte(at);
      return;
    }
    ByteReader b(body, static_cast<std::size_t>(len));
    switch (static_cast<Opcode>(code)) {
      case Opcode::schema: {
        Schema s = parse_schema(b);
        if (!b.failed() && s.id != 0) schemas[s.id] = std::move(s);
        break;
      }
      case Opcode::channel: {
        Channel c = parse_channel(b);
        if (!b.failed()) channels[c.id] = std::move(c);
        break;
      }
      case Opcode::chunk_index: {
        ChunkIndex ci;
        ci.message_start_time = b.u64();
        ci.message_end_time = b.u64();
        ci.chunk_start_offset = b.u64();
        ci.chunk_length = b.u64();
        ci.message_index_offsets = b.u16_u64_map();
        ci.message_index_length = b.u64();
        ci.compression = b.string();
        ci.compressed_size = b.u64();
        ci.uncompressed_size = b.u64();
        if (!b.failed()) chunk_indexes_.push_back(std::move(ci));
        break;
      }
      case Opcode::attachment_index: {
        AttachmentIndex a;
        a.offset = b.u64();
        a.length = b.u64();
        a.log_time = b.u64();
        a.create_time = b.u64();
        a.data_size = b.u64();
        a.name = b.string();
        a.media_type = b.string();
        if (!b.failed()) attachment_indexes_.push_back(std::move(a));
        break;
      }
      case Opcode::metadata_index: {
        MetadataIndex m;
        m.offset = b.u64();
        m.length = b.u64();
        m.name = b.string();
        if (!b.failed()) metadata_indexes_.push_back(std::move(m));
        break;
      }
      case Opcode::statistics: {
        Statistics s;
        s.message_count = b.u64();
        s.schema_count = b.u16();
        s.channel_count = b.u32();
        s.attachment_count = b.u32();
        s.metadata_count = b.u32();
        s.chunk_count = b.u32();
        s.message_start_time = b.u64();
        s.message_end_time = b.u64();
        s.channel_message_counts = b.u16_u64_map();
        if (!b.failed()) summary_stats_ = std::move(s);
        break;
      }
      case Opcode::summary_offset: {
        SummaryOffset so;
        so.group_opcode = b.u8();
        so.group_start = b.u64();
        so.group_length = b.u64();
        if (!b.failed()) summary_offsets_.push_back(so);
        break;
      }
      default:
        break;  // unknown summary records are skipped (forward compatibility)
    }
    if (b.failed()) {
      summary_problem_ = std::string("malformed ") + opcode_name(code) + " record in the summary " +
                         at_byte(at);
      return;
    }
  }
  schemas_ = std::move(schemas);
  channels_ = std::move(channels);
  has_summary_ = true;
}

std::string McapReader::add_schema(const Schema& s, std::uint64_t at) {
  if (s.id == 0) return "";  // id 0 is invalid and ignored (spec)
  auto it = schemas_.find(s.id);
  if (it == schemas_.end()) {
    schemas_.emplace(s.id, s);
  } else if (!same(it->second, s)) {
    return "Schema " + std::to_string(s.id) + " " + at_byte(at) + " differs from an earlier one";
  }
  return "";
}

std::string McapReader::add_channel(const Channel& c, std::uint64_t at) {
  if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0) {
    return "Channel " + std::to_string(c.id) + " " + at_byte(at) + " refers to unknown schema " +
           std::to_string(c.schema_id);
  }
  auto it = channels_.find(c.id);
  if (it == channels_.end()) {
    channels_.emplace(c.id, c);
  } else if (!same(it->second, c)) {
    return "Channel " + std::to_string(c.id) + " " + at_byte(at) + " differs from an earlier one";
  }
  return "";
}

ReadReport McapReader::read(const std::function<bool(const MessageView&)>& on_message,
                            const ReadOptions& options) {
  ReadReport rep;
  if (!file_) {
    rep.corrupt = true;
    rep.problem = "reader not open";
    return rep;
  }
  Crc32 data_crc;
  bool crc_complete = options.verify_crcs;
  {
    std::vector<std::uint8_t> head;
    if (read_at(0, static_cast<std::size_t>(data_start_), head)) {
      data_crc.update(head.data(), head.size());
    } else {
      crc_complete = false;
    }
  }
  std::uint64_t pos = data_start_;
  rep.good_bytes = pos;
  bool open_chunk_read = false;
  auto fail = [&](bool truncated, const std::string& what) {
    (truncated ? rep.truncated : rep.corrupt) = true;
    rep.problem = path_ + ": " + what;
  };
  // Handles one Schema/Channel/Message record (inside or outside a chunk). Returns false
  // to stop (problem set, or the callback said stop).
  auto handle = [&](std::uint8_t code, const std::uint8_t* body, std::size_t len,
                    std::uint64_t at) -> bool {
    ByteReader b(body, len);
    switch (static_cast<Opcode>(code)) {
      case Opcode::schema: {
        const Schema s = parse_schema(b);
        if (b.failed()) {
          fail(false, "malformed Schema record " + at_byte(at));
          return false;
        }
        if (std::string e = add_schema(s, at); !e.empty()) {
          fail(false, e);
          return false;
        }
        return true;
      }
      case Opcode::channel: {
        const Channel c = parse_channel(b);
        if (b.failed()) {
          fail(false, "malformed Channel record " + at_byte(at));
          return false;
        }
        if (std::string e = add_channel(c, at); !e.empty()) {
          fail(false, e);
          return false;
        }
        return true;
      }
      case Opcode::message: {
        MessageView m;
        const std::uint16_t channel = b.u16();
        m.sequence = b.u32();
        m.log_time = b.u64();
        m.publish_time = b.u64();
        if (b.failed()) {
          fail(false, "malformed Message record " + at_byte(at));
          return false;
        }
        auto it = channels_.find(channel);
        if (it == channels_.end()) {
          fail(false, "Message " + at_byte(at) + " on channel " + std::to_string(channel) +
                          " that no earlier Channel record defines");
          return false;
        }
        if (m.log_time < options.start_time || m.log_time > options.end_time) return true;
        if (options.channel_filter && !options.channel_filter(it->second)) return true;
        m.channel = &it->second;
        m.data = b.position();
        m.size = b.remaining();
        ++rep.messages;
        if (on_message && !on_message(m)) {
          rep.stopped = true;
          return false;
        }
        return true;
      }
      default:
        return true;  // other records are not allowed in chunks; tolerated and skipped
    }
  };

  for (;;) {
    if (pos == size_) {
      fail(true, "truncated: the file ends " + at_byte(pos) +
                     " without a Data End record (the writer did not finish, e.g. it was killed); "
                     "read up to the last complete record");
      break;
    }
    if (size_ - pos < kRecordPrefix) {
      fail(true, "truncated " + at_byte(pos) + ": the file ends inside a record's opcode and length");
      break;
    }
    if (!read_at(pos, kRecordPrefix, record_)) {
      fail(true, "read error " + at_byte(pos));
      break;
    }
    ByteReader pr(record_.data(), record_.size());
    const std::uint8_t code = pr.u8();
    const std::uint64_t len = pr.u64();
    const std::uint64_t avail = size_ - pos - kRecordPrefix;
    if (code == 0 && len == 0) {
      // Opcode 0 is no record: the space a mapped writer reserved ahead and did not fill.
      fail(true, "truncated " + at_byte(pos) + ": zeros from here on (space the writer reserved; it did "
                 "not finish, e.g. it was killed); read up to the last complete record");
      break;
    }
    if (code == op(Opcode::chunk) && len == kOpenChunkLength) {
      // The chunk a writer streamed into the file (McapWriter::commit) and never closed: it
      // was killed. Its records up to the last complete one are what it had committed.
      if (avail > options.max_chunk_bytes) {
        fail(false, "the open Chunk " + at_byte(pos) + " holds " + std::to_string(avail) +
                        " bytes, more than the reader's maximum of " + std::to_string(options.max_chunk_bytes));
        break;
      }
      // The header first (a mapped writer's file goes on with reserved zeros: read only the
      // committed bytes its records length counts).
      std::size_t want = static_cast<std::size_t>(avail);
      if (read_at(pos + kRecordPrefix, std::min<std::size_t>(want, 4096), record_)) {
        ByteReader h(record_.data(), record_.size());
        h.u64();
        h.u64();
        h.u64();
        h.u32();
        h.string();
        const std::uint64_t committed = h.u64();
        const std::size_t head = record_.size() - h.remaining();
        if (!h.failed() && committed != kOpenChunkLength && committed < avail - head) {
          want = head + static_cast<std::size_t>(committed);
        }
      }
      if (!read_at(pos + kRecordPrefix, want, record_)) {
        fail(true, "read error " + at_byte(pos));
        break;
      }
      ByteReader b(record_.data(), record_.size());
      b.u64();
      b.u64();
      const std::uint64_t usize = b.u64();
      b.u32();
      const std::string compression = b.string();
      const std::uint64_t rlen = b.u64();
      if (b.failed()) {
        fail(true, "truncated " + at_byte(pos) + ": the file ends inside the header of the chunk the writer had open");
        break;
      }
      if (usize != kOpenChunkLength) {
        fail(false, "malformed Chunk record " + at_byte(pos) + " (open length, closed uncompressed size)");
        break;
      }
      // A mapped writer's records length counts the bytes it committed (zeros follow).
      const std::size_t body = rlen < b.remaining() ? static_cast<std::size_t>(rlen) : b.remaining();
      const std::string err = codec_.decompress_prefix(compression, b.position(), body, chunk_,
                                                       options.max_chunk_bytes);
      open_chunk_read = true;
      ++rep.chunks;
      ByteReader inner(chunk_.data(), chunk_.size());
      std::uint64_t records = 0;
      bool go = true;
      while (go && inner.remaining() >= kRecordPrefix) {
        const std::uint8_t c = inner.u8();
        const std::uint64_t l = inner.u64();
        if (l > inner.remaining()) break;  // the record the writer was killed in (or an uncommitted tail)
        const std::uint8_t* body = inner.take(static_cast<std::size_t>(l));
        go = handle(c, body, static_cast<std::size_t>(l), pos);
        ++records;
      }
      if (!go) break;
      const std::string what = "the file ends inside the chunk " + at_byte(pos) +
                               " that the writer had open (it was killed before closing it): read its " +
                               std::to_string(records) + " complete record(s), which no CRC covers";
      if (!err.empty()) {
        fail(false, what + "; then " + err);
      } else {
        fail(true, "truncated: " + what);
      }
      break;
    }
    if (len > avail) {
      fail(true, std::string("truncated ") + at_byte(pos) + ": the file ends inside a " +
                     opcode_name(code) + " record (" + std::to_string(len) + " bytes, " +
                     std::to_string(avail) + " present)");
      break;
    }
    const std::uint64_t body_at = pos + kRecordPrefix;
    if (code == op(Opcode::data_end)) {
      std::vector<std::uint8_t> body;
      read_at(body_at, static_cast<std::size_t>(len < 4 ? len : 4), body);
      rep.data_end = true;
      rep.good_bytes = body_at + len;
      if (crc_complete && body.size() == 4) {
        ByteReader b(body.data(), 4);
        const std::uint32_t stored = b.u32();
        if (stored != 0) {
          const std::uint32_t crc = data_crc.value();
          if (crc != stored) {
            fail(false, "data section CRC mismatch (Data End " + hex32(stored) + ", computed " +
                            hex32(crc) + ")");
          } else {
            rep.data_crc_checked = true;
          }
        }
      }
      break;
    }
    if (code == op(Opcode::footer)) {
      // A writer that wrote no Data End: the data section is over.
      rep.data_end = true;
      break;
    }

    if (code == op(Opcode::chunk)) {
      // Chunk header first: its times let a time-range read skip it.
      if (len < 8 + 8 + 8 + 4 + 4 + 8) {
        fail(false, "malformed Chunk record " + at_byte(pos) + " (too short)");
        break;
      }
      std::vector<std::uint8_t>& buf = record_;
      if (!read_at(body_at, static_cast<std::size_t>(len), buf)) {
        fail(true, "read error " + at_byte(pos));
        break;
      }
      if (crc_complete) {
        std::uint8_t prefix[kRecordPrefix];
        prefix[0] = code;
        for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(len >> (8 * i));
        data_crc.update(prefix, sizeof prefix);
        data_crc.update(buf.data(), buf.size());
      }
      ByteReader b(buf.data(), buf.size());
      const std::uint64_t start = b.u64();
      const std::uint64_t end = b.u64();
      const std::uint64_t usize = b.u64();
      const std::uint32_t crc = b.u32();
      const std::string compression = b.string();
      const std::uint64_t rlen = b.u64();
      if (b.failed() || rlen != b.remaining()) {
        fail(false, "malformed Chunk record " + at_byte(pos) + " (records length " +
                        std::to_string(rlen) + " does not match the record)");
        break;
      }
      const std::uint8_t* records = b.position();
      ++rep.chunks;
      const bool has_messages = !(start == 0 && end == 0);
      if (has_messages && (end < options.start_time || start > options.end_time)) {
        // Skipped by time; its schemas and channels are still needed later, so only a
        // chunk without Schema/Channel records could be skipped blindly. Decompress it
        // anyway when we might not know its channels yet.
        if (has_summary_) {
          pos = body_at + len;
          rep.good_bytes = pos;
          continue;
        }
      }
      std::string err = codec_.decompress(compression, records, static_cast<std::size_t>(rlen), usize,
                                          chunk_, options.max_chunk_bytes);
      if (!err.empty()) {
        fail(false, "Chunk " + at_byte(pos) + ": " + err);
        break;
      }
      if (options.verify_crcs && crc != 0) {
        const std::uint32_t c = Crc32::of(chunk_.data(), chunk_.size());
        if (c != crc) {
          fail(false, "Chunk " + at_byte(pos) + ": CRC mismatch (stored " + hex32(crc) +
                          ", computed " + hex32(c) + "); records from here on are not read");
          break;
        }
      }
      ByteReader inner(chunk_.data(), chunk_.size());
      bool go = true;
      while (go && inner.remaining() > 0) {
        const std::uint64_t rel = chunk_.size() - inner.remaining();
        const std::uint8_t c = inner.u8();
        const std::uint64_t l = inner.u64();
        if (inner.failed() || l > inner.remaining()) {
          fail(false, "Chunk " + at_byte(pos) + ": malformed record at offset " +
                          std::to_string(rel) + " of its records");
          go = false;
          break;
        }
        const std::uint8_t* body = inner.take(static_cast<std::size_t>(l));
        go = handle(c, body, static_cast<std::size_t>(l), pos);
      }
      if (!go) break;
      pos = body_at + len;
      rep.good_bytes = pos;
      continue;
    }

    // Any other record outside chunks.
    if (!read_at(body_at, static_cast<std::size_t>(len), record_)) {
      fail(true, "read error " + at_byte(pos));
      break;
    }
    if (crc_complete) {
      std::uint8_t prefix[kRecordPrefix];
      prefix[0] = code;
      for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(len >> (8 * i));
      data_crc.update(prefix, sizeof prefix);
      data_crc.update(record_.data(), record_.size());
    }
    bool go = true;
    switch (static_cast<Opcode>(code)) {
      case Opcode::schema:
      case Opcode::channel:
      case Opcode::message:
        go = handle(code, record_.data(), record_.size(), pos);
        break;
      case Opcode::metadata: {
        ByteReader b(record_.data(), record_.size());
        Metadata m;
        m.name = b.string();
        m.metadata = b.string_map();
        if (b.failed()) {
          fail(false, "malformed Metadata record " + at_byte(pos));
          go = false;
        } else {
          metadata_.push_back(std::move(m));
        }
        break;
      }
      case Opcode::attachment: {
        ByteReader b(record_.data(), record_.size());
        Attachment a;
        a.log_time = b.u64();
        a.create_time = b.u64();
        a.name = b.string();
        a.media_type = b.string();
        const std::uint64_t n = b.u64();
        const std::uint8_t* d = (n <= b.remaining()) ? b.take(static_cast<std::size_t>(n)) : nullptr;
        const std::size_t crc_span = record_.size() - b.remaining();
        const std::uint32_t crc = b.u32();
        if (b.failed() || d == nullptr) {
          fail(false, "malformed Attachment record " + at_byte(pos));
          go = false;
          break;
        }
        if (options.verify_crcs && crc != 0 && Crc32::of(record_.data(), crc_span) != crc) {
          fail(false, "Attachment '" + a.name + "' " + at_byte(pos) + ": CRC mismatch");
          go = false;
          break;
        }
        a.data.assign(reinterpret_cast<const char*>(d), static_cast<std::size_t>(n));
        attachments_.push_back(std::move(a));
        break;
      }
      case Opcode::header:
        fail(false, "a second Header record " + at_byte(pos));
        go = false;
        break;
      default:
        break;  // Message Index and unknown records: skipped
    }
    if (!go) break;
    pos = body_at + len;
    rep.good_bytes = pos;
  }
  if (rep.truncated && !rep.corrupt && !rep.stopped && !open_chunk_read) read_wal(rep, handle);
  return rep;
}

template <typename Handle>
void McapReader::read_wal(ReadReport& rep, Handle& handle) {
  // A killed writer's log (WriterOptions::wal): the records of the chunk it had open, which
  // go where the file stops. Stale when a complete record starts there (the chunk made it).
  const std::string wp = path_ + ".wal";
  std::FILE* f = std::fopen(wp.c_str(), "rb");
  if (f == nullptr) return;
  std::vector<std::uint8_t> head(kWalHeader);
  const bool ok = std::fread(head.data(), 1, head.size(), f) == head.size() &&
                  std::memcmp(head.data(), kWalMagic, sizeof kWalMagic) == 0;
  ByteReader h(head.data(), head.size());
  h.take(sizeof kWalMagic);
  const std::uint64_t base = h.u64();
  const std::uint64_t length = h.u64();
  if (!ok || length == 0 || base < data_start_ || rep.good_bytes > base || length > (std::uint64_t{1} << 32)) {
    std::fclose(f);
    return;
  }
  std::vector<std::uint8_t> records(static_cast<std::size_t>(length));
  const std::size_t got = std::fread(records.data(), 1, records.size(), f);
  std::fclose(f);
  records.resize(got);
  ByteReader r(records.data(), records.size());
  std::uint64_t n = 0;
  bool go = true;
  while (go && r.remaining() >= kRecordPrefix) {
    const std::uint8_t c = r.u8();
    const std::uint64_t l = r.u64();
    if (l > r.remaining()) break;
    const std::uint8_t* body = r.take(static_cast<std::size_t>(l));
    go = handle(c, body, static_cast<std::size_t>(l), base);
    ++n;
  }
  if (!go && (rep.corrupt || rep.stopped)) return;  // handle() said why
  rep.wal_records = n;
  rep.problem += "; the chunk that the writer had open (it was killed before closing it) read from " + wp + ": " +
                 std::to_string(n) + " record(s), which no CRC covers" +
                 (rep.good_bytes < base ? " (bytes " + std::to_string(rep.good_bytes) + ".." + std::to_string(base) +
                                              " of the file before them are missing)"
                                        : "");
}

}  // namespace dtr::mcap
