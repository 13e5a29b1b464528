#include "dtr/record/recording.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "dtr/mcap/recording_set.hpp"

namespace dtr::record {

Recording::Recording(RecordingOptions options) : options_(std::move(options)) {}

Recording::~Recording() { close(); }

std::string Recording::numbered(const std::string& output, std::size_t index) {
  return mcap::numbered_name(output, index);
}

void Recording::open(std::uint64_t now_ns) {
  // The recorder makes its own folder (on the robot: /var/lib/dtr/recordings under the unit's
  // StateDirectory), so a fresh board records from its first lesson.
  const std::filesystem::path dir = std::filesystem::path(options_.output).parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw mcap::McapError(options_.output + ": cannot create the folder " + dir.string() + ": " + ec.message());
  }
  // A recorder restarted with the same output (a supervisor, systemd) continues the set
  // under new names: nothing it or an earlier recorder wrote is ever truncated.
  const bool split = options_.split_bytes > 0 || options_.split_duration_ns > 0;
  const std::vector<mcap::RecordingSetFile> set = mcap::recording_set(options_.output);
  long highest = -1;
  for (const auto& f : set) highest = std::max(highest, f.index);
  resumed_set_ = !set.empty();
  plain_first_ = !split && set.empty();
  next_index_ = static_cast<std::size_t>(highest + 1);
  if (!split && next_index_ == 0) next_index_ = 1;  // output_001 follows output
  if (!open_next(now_ns)) throw mcap::McapError(error_);
}

bool Recording::open_next(std::uint64_t now_ns) {
  mcap::WriterOptions wo = options_.writer;
  wo.exclusive = true;  // O_EXCL: a file that appeared meanwhile is skipped, never truncated
  std::string path;
  for (int attempt = 0;; ++attempt) {
    const bool plain = plain_first_ && files_.empty() && attempt == 0;
    path = plain ? options_.output : numbered(options_.output, next_index_);
    try {
      writer_.open(path, wo);
      if (!plain) ++next_index_;
      break;
    } catch (const mcap::McapError& e) {
      if (e.errno_value() == EEXIST && attempt < 1000) {
        if (!plain) ++next_index_;
        resumed_set_ = true;
        continue;
      }
      error_ = e.what();
      return false;
    }
  }
  files_.push_back(path);
  channels_.clear();
  cache_.clear();
  topic_file_.clear();
  file_start_ns_ = now_ns;
  file_has_message_ = false;
  closed_ = false;
  mcap::StringMap meta = options_.file_metadata;
  meta["file_index"] = std::to_string(files_.size() - 1);
  if (!writer_.add_metadata("dtr.recording", meta)) {
    error_ = writer_.error();
    return false;
  }
  for (const auto& a : options_.attachments) {
    if (!writer_.add_attachment(a.name, a.media_type, now_ns, now_ns, a.data)) {
      error_ = writer_.error();
      return false;
    }
  }
  return true;
}

bool Recording::finish_file() {
  if (closed_) return true;
  closed_ = true;
  mcap::StringMap counts;
  std::uint64_t total = 0;
  for (const auto& [topic, n] : topic_file_) {
    counts["messages." + topic] = std::to_string(n);
    total += n;
  }
  counts["messages"] = std::to_string(total);
  bool ok = writer_.add_metadata("dtr.record", counts);
  bytes_before_ += writer_.size_estimate();
  ok = writer_.close() && ok;
  if (!ok && error_.empty()) error_ = writer_.error();
  return ok;
}

bool Recording::add(const ChannelSpec& ch, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                    std::uint32_t sequence, const std::uint8_t* data, std::size_t size) {
  if (closed_) {
    if (error_.empty()) error_ = "recording is closed";
    return false;
  }
  if (file_has_message_ &&
      ((options_.split_bytes > 0 && writer_.size_estimate() >= options_.split_bytes) ||
       (options_.split_duration_ns > 0 && log_time_ns >= file_start_ns_ + options_.split_duration_ns))) {
    if (!finish_file() || !open_next(log_time_ns)) return false;
  }
  auto cached = cache_.find(&ch);
  if (cached == cache_.end() || cached->second.topic != ch.topic) {
    auto it = channels_.find(ch.topic);
    if (it == channels_.end()) {
      const std::uint16_t schema = writer_.add_schema(ch.type_name, "omgidl", ch.schema);
      it = channels_.emplace(ch.topic, writer_.add_channel(schema, ch.topic, "cdr", ch.metadata)).first;
    }
    cached = cache_.insert_or_assign(&ch, Cached{ch.topic, it->second, &topic_file_[ch.topic], &topic_total_[ch.topic]}).first;
  }
  const Cached& c = cached->second;
  if (!file_has_message_) {
    file_has_message_ = true;
    if (options_.split_duration_ns > 0) file_start_ns_ = log_time_ns;
  }
  if (!writer_.write_message(c.id, sequence, log_time_ns, publish_time_ns, data, size)) {
    error_ = writer_.error();
    return false;
  }
  ++messages_;
  ++*c.file_count;
  ++*c.total;
  return true;
}

bool Recording::tick(std::uint64_t now_ns) {
  if (closed_) return true;
  if (!writer_.flush_if_older(now_ns)) {
    error_ = writer_.error();
    return false;
  }
  return true;
}

bool Recording::commit() {
  if (closed_) return true;
  if (!writer_.commit()) {
    error_ = writer_.error();
    return false;
  }
  return true;
}

bool Recording::close() { return finish_file(); }

}  // namespace dtr::record
