#pragma once
// The files of one recording (dtr-record -o FILE): FILE itself and the numbered files
// FILE_000, FILE_001, ... ("run/lesson.mcap" -> "run/lesson_003.mcap") that splitting and
// restarted recorders write. A recorder never overwrites a file of its set (docs/tools.md
// "Restarts"); readers (dtr-replay, dtr-launch faults) take the whole set in this order.
#include <cstddef>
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

}  // namespace dtr::mcap
