#pragma once
// The recorder's file side, without DDS or a clock: channels per topic (schema = the
// type's flattened IDL, encoding omgidl; messages cdr; metadata = the topic's QoS), the
// sample counts, splitting into numbered files by size or duration, attachments (e.g. the
// configuration files of the run) at the start of every file and a summary Metadata
// record ("dtr.record": counts per topic) before each file is closed.
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/record/loss_counter.hpp"

namespace dtr::record {

struct RecordingOptions {
  std::string output;                  // "run/lesson.mcap"
  mcap::WriterOptions writer;
  std::uint64_t split_bytes = 0;       // 0 = no split
  std::uint64_t split_duration_ns = 0; // 0 = no split (log time)
  struct File {
    std::string name;                  // attachment name (file name)
    std::string media_type;
    std::string data;
  };
  std::vector<File> attachments;
  mcap::StringMap file_metadata;       // "dtr.recording" metadata of every file
};

struct ChannelSpec {
  std::string topic;
  std::string type_name;               // schema name
  std::string schema;                  // flattened IDL
  mcap::StringMap metadata;            // QoS etc.
};

class Recording {
 public:
  explicit Recording(RecordingOptions options);
  ~Recording();

  // Opens the first file. Never opens an existing file (a restarted recorder with the same
  // output): unsplit, `output` if it does not exist, else the next numbered name after
  // every numbered file of the set (output_001 at the least); split, numbered from 000 or
  // from after the set's highest number (mcap/recording_set.hpp). Throws mcap::McapError.
  void open(std::uint64_t now_ns);
  // Records one sample; splits first when the current file is full or old. Returns false
  // on an I/O error (error() says what).
  bool add(const ChannelSpec& channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
           std::uint32_t sequence, const std::uint8_t* data, std::size_t size);
  // Hands what add() appended since the last commit to the kernel (one write(2)): from
  // here a SIGKILL of the process loses none of it (McapWriter::commit). The recorder calls
  // it once per batch of samples taken.
  bool commit();
  // Idle housekeeping: writes a chunk that has been open too long.
  bool tick(std::uint64_t now_ns);
  // Writes the counts and closes the file (idempotent).
  bool close();

  const std::vector<std::string>& files() const noexcept { return files_; }
  const std::string& error() const noexcept { return error_; }
  std::uint64_t messages() const noexcept { return messages_; }
  std::uint64_t bytes() const noexcept { return bytes_before_ + writer_.size_estimate(); }
  // Per-topic counts of every file so far (received = written).
  const std::map<std::string, std::uint64_t>& topic_messages() const noexcept { return topic_total_; }

  // "run/lesson.mcap" -> "run/lesson_003.mcap" (split files are numbered from 000).
  static std::string numbered(const std::string& output, std::size_t index);
  // True when open() found files of its set and recorded under a new name.
  bool resumed_set() const noexcept { return resumed_set_; }

 private:
  bool open_next(std::uint64_t now_ns);
  bool finish_file();

  RecordingOptions options_;
  mcap::McapWriter writer_;
  std::vector<std::string> files_;
  std::map<std::string, std::uint16_t> channels_;   // topic -> id in the current file
  // Per ChannelSpec (the recorder's are built once per reader): the channel of the current
  // file and its counters, so add() makes no topic lookups. Checked against the topic (a
  // caller's temporary ChannelSpec may reuse an address); cleared with each new file.
  struct Cached {
    std::string topic;
    std::uint16_t id = 0;
    std::uint64_t* file_count = nullptr;
    std::uint64_t* total = nullptr;
  };
  std::unordered_map<const ChannelSpec*, Cached> cache_;
  std::map<std::string, std::uint64_t> topic_file_; // per-topic counts, current file
  std::map<std::string, std::uint64_t> topic_total_;
  std::size_t next_index_ = 0;   // number of the next numbered file
  bool plain_first_ = false;     // the first file is `output` itself (unsplit, new set)
  bool resumed_set_ = false;
  std::uint64_t file_start_ns_ = 0;
  bool file_has_message_ = false;
  std::uint64_t messages_ = 0;
  std::uint64_t bytes_before_ = 0;
  std::string error_;
  bool closed_ = true;
};

}  // namespace dtr::record
