// dtr_test_mcap_cut: copies the messages of an MCAP recording whose topic matches the
// allow list (globs) into a new file, in the same order with the same log and publish
// times, sequences, schemas and channel metadata; attaches files (e.g. the lesson plan).
// Used to make small golden recordings out of a full lesson (tests/replay/golden).
//   dtr_test_mcap_cut IN OUT --topics GLOBS [--start-offset S [--keep-before GLOBS]]
//                     [--end-offset S] [--attach FILE]...
// --keep-before: topics whose samples before the start are kept (latched state: gains, stop
// requests), so the cut begins with what the components held at that time.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/mcap_writer.hpp"
#include "dtr/record/topic_filter.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Copy the chosen topics of an MCAP file", "dtr_test_mcap_cut"};
  std::string in, out;
  std::vector<std::string> topics, attach;
  double end_offset = -1;
  double start_offset = 0;
  std::vector<std::string> keep_before;
  app.add_option("in", in)->required()->check(CLI::ExistingFile);
  app.add_option("out", out)->required();
  app.add_option("--topics", topics)->delimiter(',')->required();
  app.add_option("--end-offset", end_offset, "Seconds after the first message (default: all)");
  app.add_option("--start-offset", start_offset, "Seconds after the first message (default: 0)");
  app.add_option("--keep-before", keep_before, "Topics kept before the start offset")->delimiter(',');
  app.add_option("--attach", attach)->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    dtr::record::TopicFilter filter(topics, {});
    dtr::record::TopicFilter latched(keep_before, {});
    dtr::mcap::McapReader r;
    r.open(in);
    dtr::mcap::McapWriter w;
    dtr::mcap::WriterOptions wo;
    wo.zstd_level = 19;  // small files in the repository
    wo.max_chunk_duration_ns = 10'000'000'000ull;
    w.open(out, wo);
    for (const auto& f : attach) {
      std::ifstream s(f, std::ios::binary);
      std::stringstream b;
      b << s.rdbuf();
      w.add_attachment(f.substr(f.find_last_of('/') + 1), "application/yaml", 0, 0, b.str());
    }
    std::map<std::uint16_t, std::uint16_t> ids;
    std::uint64_t first = 0, n = 0;
    const auto rep = r.read([&](const dtr::mcap::MessageView& m) {
      if (first == 0) first = m.log_time;
      if (end_offset >= 0 && static_cast<double>(m.log_time - first) * 1e-9 > end_offset) return false;
      if (!filter.accepts(m.channel->topic)) return true;
      const double at = static_cast<double>(m.log_time - first) * 1e-9;
      if (at < start_offset && (keep_before.empty() || !latched.accepts(m.channel->topic))) return true;
      if (!ids.count(m.channel->id)) {
        const auto& s = r.schemas().at(m.channel->schema_id);
        ids[m.channel->id] = w.add_channel(w.add_schema(s.name, s.encoding, s.data), m.channel->topic,
                                           m.channel->message_encoding, m.channel->metadata);
      }
      ++n;
      return w.write_message(ids[m.channel->id], m.sequence, m.log_time, m.publish_time, m.data, m.size);
    });
    if (!rep.problem.empty()) std::fprintf(stderr, "dtr_test_mcap_cut: warning: %s\n", rep.problem.c_str());
    if (!w.close()) {
      std::fprintf(stderr, "dtr_test_mcap_cut: error: %s\n", out.c_str());
      return 1;
    }
    std::printf("%s: %llu message(s)\n", out.c_str(), static_cast<unsigned long long>(n));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr_test_mcap_cut: error: %s\n", e.what());
    return 1;
  }
}
