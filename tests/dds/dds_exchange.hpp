#pragma once
// Both sides of the two-process DDS exchange test. The publisher writes sample i of a
// type on its real topic with its real profile and waits for the peer's echo on
// "test/echo/<topic>" before sending i+1 (resending on a best-effort loss), so every
// sample is counted and compared on both sides whatever the topic's reliability.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>

#include "dds_samples.hpp"
#include "dtr/common/dds.hpp"

namespace dtr::testing {

inline constexpr std::int64_t kStampBase = 1700000000000000000LL;

struct ExchangeResult {
  std::uint32_t confirmed = 0;  // publisher: echoes that matched
  std::uint32_t resent = 0;
  std::uint32_t bad = 0;        // samples whose contents differed
};

template <typename T>
ExchangeResult publish_and_confirm(Participant& p, const topics::TopicSpec& spec,
                                   std::uint32_t count) {
  ExchangeResult r;
  auto writer = p.make_writer<T>(spec);
  auto echo = p.make_reader<T>("test/echo/" + std::string(spec.name), spec.profile);
  if (!writer.wait_for_readers(1, std::chrono::seconds(20)) ||
      !echo.wait_for_writers(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "%s: peer did not match\n", spec.name);
    return r;
  }
  T sample{};
  T got{};
  for (std::uint32_t i = 0; i < count; ++i) {
    bool confirmed = false;
    for (int attempt = 0; attempt < 50 && !confirmed; ++attempt) {
      if (attempt > 0) ++r.resent;
      fill(sample, i);
      sample.header().source("");
      if (const char* e = writer.write(sample)) {
        std::fprintf(stderr, "%s: write failed: %s\n", spec.name, e);
        return r;
      }
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
      while (!confirmed && std::chrono::steady_clock::now() < until) {
        while (echo.take(got)) {
          const auto idx = got.header().stamp_ns() - kStampBase;
          if (idx != static_cast<std::int64_t>(i)) continue;  // a late echo of a resend
          if (matches(got, i)) {
            confirmed = true;
          } else {
            ++r.bad;
          }
          break;
        }
        if (!confirmed) std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
    }
    if (!confirmed) {
      std::fprintf(stderr, "%s: sample %u never confirmed\n", spec.name, i);
      return r;
    }
    ++r.confirmed;
  }
  return r;
}

// The echo side of one topic.
template <typename T>
struct EchoChannel {
  EchoChannel(Participant& p, const topics::TopicSpec& spec)
      : name(spec.name),
        reader(p.make_reader<T>(spec)),
        writer(p.make_writer<T>("test/echo/" + std::string(spec.name), spec.profile)) {}
  void pump() {
    while (reader.take(sample)) {
      const auto idx = sample.header().stamp_ns() - kStampBase;
      if (idx < 0 || !matches(sample, static_cast<std::uint32_t>(idx))) {
        ++bad;
        continue;
      }
      distinct.insert(static_cast<std::uint32_t>(idx));
      sample.header().source("");
      writer.write(sample);
    }
  }
  std::string name;
  Reader<T> reader;
  Writer<T> writer;
  T sample{};
  std::set<std::uint32_t> distinct;
  std::uint32_t bad = 0;
};

}  // namespace dtr::testing
