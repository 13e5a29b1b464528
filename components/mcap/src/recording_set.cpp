#include "dtr/mcap/recording_set.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "dtr/mcap/crc32.hpp"

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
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

MergeReport merge_recording_set(const std::vector<std::string>& files, const std::string& out) {
  MergeReport rep;
  WriterOptions wo;
  wo.compression = Compression::none;
  wo.library = "dtr-mcap merged recording set";
  McapWriter w;
  w.open(out, wo);
  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::uint16_t> channels;
  bool first = true;
  // (topic, publish time, size, CRC) of every transient-local message written so far.
  std::set<std::tuple<std::string, std::uint64_t, std::size_t, std::uint32_t>> latched;
  for (const std::string& f : files) {
    McapReader r;
    try {
      r.open(f);
    } catch (const McapError& e) {
      rep.problems.push_back(e.what());
      continue;
    }
    if (first) {
      // Attachments and metadata first, as dtr-record writes them (a reader that stops at
      // the first message collects them): a read that stops at once meets them.
      r.read([](const MessageView&) { return false; });
      for (const auto& a : r.attachments()) w.add_attachment(a.name, a.media_type, a.log_time, a.create_time, a.data);
      for (const auto& m : r.metadata()) w.add_metadata(m.name, m.metadata);
      first = false;
    }
    std::string error;
    const ReadReport rr = r.read([&](const MessageView& m) {
      if (m.channel == nullptr) return true;
      const auto dur = m.channel->metadata.find("dds.qos.durability");
      if (dur != m.channel->metadata.end() && dur->second == "transient_local" &&
          !latched.emplace(m.channel->topic, m.publish_time, m.size, Crc32::of(m.data, m.size)).second) {
        ++rep.duplicates;
        return true;
      }
      const auto sit = r.schemas().find(m.channel->schema_id);
      const std::string sname = sit == r.schemas().end() ? std::string() : sit->second.name;
      const auto key = std::make_tuple(m.channel->topic, sname, m.channel->message_encoding,
                                       sit == r.schemas().end() ? std::string() : sit->second.encoding);
      auto it = channels.find(key);
      if (it == channels.end()) {
        const std::uint16_t schema =
            sit == r.schemas().end() ? 0 : w.add_schema(sname, sit->second.encoding, sit->second.data);
        it = channels.emplace(key, w.add_channel(schema, m.channel->topic, m.channel->message_encoding,
                                                 m.channel->metadata)).first;
      }
      if (!w.write_message(it->second, m.sequence, m.log_time, m.publish_time, m.data, m.size)) {
        error = w.error();
        return false;
      }
      ++rep.messages;
      return true;
    });
    if (!error.empty()) throw McapError(out + ": " + error);
    if (!rr.problem.empty()) rep.problems.push_back(rr.problem);
  }
  if (!w.close()) throw McapError(out + ": " + w.error());
  return rep;
}

}  // namespace dtr::mcap
