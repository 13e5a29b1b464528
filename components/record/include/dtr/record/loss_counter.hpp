#pragma once
// Counts lost samples per topic from the per-writer sequence numbers every sample carries
// (header.seq, header.source): a jump from 7 to 10 is 2 lost; a sequence that goes back
// (a writer restarted) starts a new run and is counted as a restart, not a loss.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace dtr::record {

struct TopicCounts {
  std::uint64_t received = 0;
  std::uint64_t lost = 0;        // sequence gaps
  std::uint64_t restarts = 0;    // a writer's sequence went back
  std::uint64_t bytes = 0;
};

class LossCounter {
 public:
  // One topic's counts and its writers' last sequence numbers. topic() finds or makes it
  // once (the recorder keeps it per reader, std::map nodes never move), so add() through it
  // costs no topic lookup and no string copy per sample.
  struct Topic {
    TopicCounts* counts = nullptr;
    std::map<std::string, std::uint64_t, std::less<>> last;  // source -> seq
  };
  Topic& topic(const std::string& name);
  const TopicCounts& add(Topic& topic, std::string_view source, std::uint64_t seq, std::size_t bytes);
  const TopicCounts& add(const std::string& topic, std::string_view source, std::uint64_t seq, std::size_t bytes);
  const std::map<std::string, TopicCounts>& topics() const noexcept { return topics_; }
  TopicCounts total() const noexcept;

 private:
  std::map<std::string, TopicCounts> topics_;
  std::map<std::string, Topic> writers_;
};

}  // namespace dtr::record
