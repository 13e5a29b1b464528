#pragma once
// The files of one recording (dtr-record -o FILE): FILE itself and the numbered files
// FILE_000, FILE_001, ... ("run/lesson.mcap" -> "run/lesson_003.mcap") that splitting and
// restarted recorders write. A recorder never overwrites a file of its set (docs/tools.md
// "Restarts"); readers (dtr-replay, dtr-launch faults) take the whole set in this order.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dtr::mcap {

// "run/lesson.mcap" -> "run/lesson_003.mcap" (numbered from 000; no extension: appended).
std::string numbered_name(const std::string& output, std::size_t index);

struct RecordingSetFile {
  std::string path;
  long index = -1;  // -1: FILE itself, else the number of FILE_NNN
};

// The files of the set of `output` that exist: FILE first, then FILE_NNN by NNN (at least
// three digits, as numbered_name writes them). Empty when none exists.
std::vector<RecordingSetFile> recording_set(const std::string& output);

// The paths of recording_set(output); when `output` names no set but is an existing file,
// just that file (e.g. one split file given by its own name).
std::vector<std::string> recording_set_paths(const std::string& output);

struct MergeReport {
  std::uint64_t messages = 0;
  // Samples of transient-local channels a later file holds again (a restarted recorder
  // receives the writers' latched history once more): written once.
  std::uint64_t duplicates = 0;
  std::vector<std::string> problems;  // damaged files, read up to their last good record
};

// Writes the messages of `files` in order into one MCAP file `out` (uncompressed): one channel
// per (topic, schema, encoding), the original log and publish times and sequences, the
// attachments and metadata of the first file; a transient-local channel's message that an
// earlier file holds (same topic, publish time and bytes) is not written again. For readers that take one file (dtr-replay's
// playback and --regression read a recording set through it). Throws McapError when `out`
// cannot be written.
MergeReport merge_recording_set(const std::vector<std::string>& files, const std::string& out);

}  // namespace dtr::mcap
