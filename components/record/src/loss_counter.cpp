#include "dtr/record/loss_counter.hpp"

namespace dtr::record {

LossCounter::Topic& LossCounter::topic(const std::string& name) {
  auto it = writers_.find(name);
  if (it == writers_.end()) {
    it = writers_.emplace(name, Topic{}).first;
    it->second.counts = &topics_[name];
  }
  return it->second;
}

const TopicCounts& LossCounter::add(Topic& t, std::string_view source, std::uint64_t seq, std::size_t bytes) {
  TopicCounts& c = *t.counts;
  ++c.received;
  c.bytes += bytes;
  auto it = t.last.find(source);
  if (it == t.last.end()) {
    t.last.emplace(std::string(source), seq);
    return c;
  }
  if (seq > it->second) {
    c.lost += seq - it->second - 1;
  } else {
    ++c.restarts;  // duplicate or a restarted writer
  }
  it->second = seq;
  return c;
}

const TopicCounts& LossCounter::add(const std::string& name, std::string_view source, std::uint64_t seq,
                                    std::size_t bytes) {
  return add(topic(name), source, seq, bytes);
}

TopicCounts LossCounter::total() const noexcept {
  TopicCounts t;
  for (const auto& [k, c] : topics_) {
    t.received += c.received;
    t.lost += c.lost;
    t.restarts += c.restarts;
    t.bytes += c.bytes;
  }
  return t;
}

}  // namespace dtr::record
