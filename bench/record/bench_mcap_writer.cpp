// MCAP writer and reader throughput on a lesson's topics at their real rates (60 s of
// recording): MB/s and messages/s written and read back, compression ratio, per
// compression and per commit pattern (dtr-record commits each batch it takes, so a SIGKILL
// loses none of it: "1ms" commits what is due in each 1 ms step, "msg" every message alone,
// the worst case; "never" writes each 0.1 s chunk whole; "wal" also copies each record into
// the mapped PATH.wal as dtr-record does). The recorder's file side, no DDS.
//   bench_mcap_writer [SECONDS_OF_LESSON]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/record/recording.hpp"
#include "dtr/tools/type_registry.hpp"
#include "lesson_streams.hpp"

using namespace dtr;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const auto streams = bench::lesson_streams();
  // Pre-serialize one second's worth per stream (distinct samples), reused cyclically.
  struct Pre {
    record::ChannelSpec ch;
    std::vector<std::vector<std::uint8_t>> samples;
    double rate;
  };
  std::vector<Pre> pre;
  for (const auto& s : streams) {
    const auto* t = tools::TypeRegistry::instance().by_topic(s.topic->name);
    Pre p{{s.topic->name, t->name, t->schema, {}}, {}, s.rate_hz};
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(s.rate_hz); ++i) {
      p.samples.emplace_back();
      s.make(i + 1, p.samples.back());
    }
    pre.push_back(std::move(p));
  }
  std::printf("lesson of %.0f s: wrench, joint command, couple state 1 kHz; joint state 250 Hz; scans 80 Hz; legs 40 Hz\n",
              seconds);
  std::printf("%-6s %-6s %10s %10s %12s %10s %10s %12s %8s\n", "codec", "commit", "messages", "MB_in", "write_MB/s", "write_kmsg/s",
              "file_MB", "read_MB/s", "ratio");
  for (mcap::Compression c : {mcap::Compression::none, mcap::Compression::lz4, mcap::Compression::zstd})
  for (const char* commit : {"never", "wal", "1ms", "msg"}) {
    char path[] = "/tmp/dtr-bench-mcap-XXXXXX";
    const int fd = mkstemp(path);
    close(fd);
    std::remove(path);  // a unique name; Recording never writes over an existing file
    record::RecordingOptions o;
    o.output = path;
    o.writer.compression = c;
    o.writer.max_chunk_duration_ns = 100000000ull;  // config/record.yaml chunk_max_duration_s
    o.writer.wal = commit[0] == 'w';  // what dtr-record does: each record into PATH.wal
    record::Recording rec(o);
    rec.open(0);
    std::uint64_t n = 0, bytes = 0;
    const auto t0 = std::chrono::steady_clock::now();
    // Messages in log-time order: every 1 ms step, each stream due in that step.
    const std::uint64_t steps = static_cast<std::uint64_t>(seconds * 1000);
    for (std::uint64_t ms = 0; ms < steps; ++ms) {
      for (auto& p : pre) {
        const double per_ms = p.rate / 1000.0;
        const auto due = static_cast<std::uint64_t>((ms + 1) * per_ms) - static_cast<std::uint64_t>(ms * per_ms);
        for (std::uint64_t k = 0; k < due; ++k) {
          const auto& s = p.samples[(n + k) % p.samples.size()];
          rec.add(p.ch, 1000000000ull + ms * 1000000ull, 0, static_cast<std::uint32_t>(n), s.data(), s.size());
          if (commit[0] == 'm') rec.commit();
          bytes += s.size();
          ++n;
        }
      }
      if (commit[0] == '1') rec.commit();
    }
    rec.close();
    const double tw = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    mcap::McapReader r;
    r.open(path);
    const auto t1 = std::chrono::steady_clock::now();
    const mcap::ReadReport rep = r.read([](const mcap::MessageView&) { return true; });
    const double tr = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    const double file_mb = static_cast<double>(r.file_size()) / 1e6;
    std::printf("%-6s %-6s %10llu %10.1f %12.1f %10.1f %10.1f %12.1f %8.2f%s\n", mcap::compression_name(c), commit,
                static_cast<unsigned long long>(n), static_cast<double>(bytes) / 1e6, static_cast<double>(bytes) / 1e6 / tw,
                static_cast<double>(n) / 1e3 / tw, file_mb, static_cast<double>(bytes) / 1e6 / tr,
                static_cast<double>(bytes) / 1e6 / file_mb, rep.ok() ? "" : "  READ FAILED");
    std::remove(path);
  }
  return 0;
}
