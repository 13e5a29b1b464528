#include "dtr/mcap/recording_set.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace dtr::mcap {
namespace {

// output = dir / (stem + ext): ext from the last dot of the file name, "" when none.
void split_name(const std::string& output, std::string& dir, std::string& stem, std::string& ext) {
  const std::size_t slash = output.find_last_of('/');
  dir = slash == std::string::npos ? std::string() : output.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? output : output.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  if (dot == std::string::npos) {
    stem = base;
    ext.clear();
  } else {
    stem = base.substr(0, dot);
    ext = base.substr(dot);
  }
}

}  // namespace

std::string numbered_name(const std::string& output, std::size_t index) {
  char n[32];
  std::snprintf(n, sizeof n, "_%03zu", index);
  std::string dir, stem, ext;
  split_name(output, dir, stem, ext);
  return dir + stem + n + ext;
}

std::vector<RecordingSetFile> recording_set(const std::string& output) {
  namespace fs = std::filesystem;
  std::vector<RecordingSetFile> out;
  std::error_code ec;
  if (fs::is_regular_file(output, ec)) out.push_back({output, -1});
  std::string dir, stem, ext;
  split_name(output, dir, stem, ext);
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  std::vector<RecordingSetFile> numbered;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() < stem.size() + 1 + 3 + ext.size()) continue;
    if (name.compare(0, stem.size(), stem) != 0 || name[stem.size()] != '_') continue;
    if (name.compare(name.size() - ext.size(), ext.size(), ext) != 0) continue;
    const std::string digits = name.substr(stem.size() + 1, name.size() - ext.size() - stem.size() - 1);
    if (digits.size() < 3 || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    std::error_code e2;
    if (!fs::is_regular_file(it->path(), e2)) continue;
    numbered.push_back({dir + name, std::stol(digits)});
  }
  std::sort(numbered.begin(), numbered.end(),
            [](const RecordingSetFile& a, const RecordingSetFile& b) { return a.index < b.index; });
  out.insert(out.end(), numbered.begin(), numbered.end());
  return out;
}

std::vector<std::string> recording_set_paths(const std::string& output) {
  std::vector<std::string> paths;
  for (const auto& f : recording_set(output)) paths.push_back(f.path);
  return paths;
}

}  // namespace dtr::mcap
