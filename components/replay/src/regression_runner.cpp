#include "dtr/replay/regression_runner.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "dtr/tools/sample_header.hpp"
#include "dtr/tools/type_registry.hpp"
#include "dtr/tools/value_diff.hpp"

namespace dtr::replay {

namespace {
std::string seconds(std::uint64_t t, std::uint64_t first) {
  char b[64];
  std::snprintf(b, sizeof b, "t=%.6f s", static_cast<double>(t >= first ? t - first : 0) * 1e-9);
  return b;
}
}  // namespace

RegressionRunner::RegressionRunner(std::vector<std::unique_ptr<RegressionCore>> cores,
                                   std::vector<std::string> ignore_fields)
    : cores_(std::move(cores)), ignore_(std::move(ignore_fields)) {
  ignore_seq_ = std::find(ignore_.begin(), ignore_.end(), "header.seq") != ignore_.end();
  ignore_source_ = std::find(ignore_.begin(), ignore_.end(), "header.source") != ignore_.end();
  for (auto& c : cores_) {
    for (const auto& t : c->output_topics()) {
      auto s = std::make_unique<Stream>();
      s->core = c.get();
      s->topic = t;
      s->keyed = c->keyed_outputs(t);
      s->by_stamp = s->keyed && c->key_by_stamp(t);
      streams_.push_back(std::move(s));
    }
  }
}

// Byte comparison that honours ignored header.seq / header.source when the rest of the
// layout is the same (equal source lengths); anything else goes to the field comparison.
// A recorded payload carries the writer's trailing alignment padding (Fast DDS rounds the
// serialized size up to 4 bytes, zeros) that a fresh serialization does not: left out. The
// encapsulation options (bytes 2-3) are not compared either.
bool RegressionRunner::equal_fast(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) const {
  if (a == b) return true;
  const std::size_t len = std::min(a.size(), b.size());
  const std::vector<std::uint8_t>& longer = a.size() > b.size() ? a : b;
  if (len < 4 || longer.size() - len > 3) return false;
  for (std::size_t i = len; i < longer.size(); ++i) {
    if (longer[i] != 0) return false;
  }
  if (std::memcmp(a.data(), b.data(), 2) != 0) return false;  // representation
  if (!ignore_seq_) return std::memcmp(a.data() + 4, b.data() + 4, len - 4) == 0;
  tools::SampleHeaderView ha, hb;
  if (!tools::read_sample_header(a.data(), a.size(), ha) || !tools::read_sample_header(b.data(), b.size(), hb)) {
    return false;
  }
  if (ha.source.size() != hb.source.size()) return false;
  if (!ignore_source_ && ha.source != hb.source) return false;
  const std::size_t tail = 24 + ha.source.size() + 1;
  if (tail > len) return false;
  return std::memcmp(a.data() + 4, b.data() + 4, 8) == 0 &&  // stamp_ns
         std::memcmp(a.data() + 20, b.data() + 20, 4) == 0 &&  // source length
         std::memcmp(a.data() + tail, b.data() + tail, len - tail) == 0;
}

bool RegressionRunner::match(Stream& s, RegressionResult& r) {
  const auto& reg = tools::TypeRegistry::instance();
  auto pop_recorded = [&s] {
    if (++s.rec_head == s.recorded.size()) {
      s.recorded.clear();
      s.rec_head = 0;
    }
  };
  auto pop_produced = [&s] {
    if (++s.prod_head == s.produced.size()) {
      s.produced.clear();
      s.prod_head = 0;
    }
  };
  while (s.rec_head < s.recorded.size() && s.prod_head < s.produced.size()) {
    const Recorded& rec = s.recorded[s.rec_head];
    const Produced& pro = s.produced[s.prod_head];
    if (s.keyed && rec.key != pro.key) {
      if (rec.key > pro.key) {
        // The recording lacks this output (a best-effort sample the recorder lost).
        ++s.unrecorded;
        pop_produced();
        continue;
      }
      if (s.matched > 0 && rec.key == s.last_key) {
        // The writer's republish of its latest sample (a latched topic, on a reader match).
        ++s.repeats;
        pop_recorded();
        continue;
      }
      if (s.matched == 0) {
        // Written before the first step the replay has (the start-up request, history).
        ++s.before_first;
        ++r.skipped_startup;
        pop_recorded();
        continue;
      }
      if (r.differing++ == 0) {
        r.difference = "first difference at " + seconds(rec.log_time, first_log_) + " on " + s.topic +
                       ": the recording has an output with seq " + std::to_string(rec.key) + " that core " +
                       s.core->name() + " did not produce (its next has seq " + std::to_string(pro.key) + ")";
        r.before_difference = r.compared;
      }
      if (!keep_going_) return false;
      pop_recorded();
      continue;
    }
    s.last_key = rec.key;
    ++s.matched;
    if (!equal_fast(rec.payload, pro.payload)) {
      std::string what;
      const tools::TypeInfo* type = reg.by_topic(s.topic);
      tools::Value a, b;
      std::string ea = type ? reg.decoder().decode(type->name, rec.payload.data(), rec.payload.size(), a) : "unknown type";
      std::string eb = type ? reg.decoder().decode(type->name, pro.payload.data(), pro.payload.size(), b) : "unknown type";
      if (!ea.empty() || !eb.empty()) {
        what = !ea.empty() ? "the recorded sample does not decode: " + ea : "the core's sample does not decode: " + eb;
      } else if (auto d = tools::first_difference(a, b, ignore_)) {
        what = "field " + (d->path.empty() ? std::string("(whole sample)") : d->path) + ": recorded " + d->left +
               ", replayed " + d->right;
      }
      if (!what.empty()) {
        if (r.differing++ == 0) {
          const std::string where = seconds(rec.log_time, first_log_) + " (log time " + std::to_string(rec.log_time) +
                                    " ns) on " + s.topic + ", output #" + std::to_string(s.matched) + " of core " +
                                    s.core->name();
          r.difference = "first difference at " + where + ": " + what;
          r.before_difference = r.compared;
        }
        if (!keep_going_) return false;
      }
    }
    ++r.compared;
    ++r.compared_per_topic[s.topic];
    // Free what was compared (keeps memory flat on long recordings).
    pop_recorded();
    pop_produced();
  }
  return true;
}

std::uint64_t RegressionRunner::key_of(const std::vector<std::uint8_t>& payload, bool by_stamp) {
  tools::SampleHeaderView h;
  if (!tools::read_sample_header(payload.data(), payload.size(), h)) return 0;
  return by_stamp ? static_cast<std::uint64_t>(h.stamp_ns) : h.seq;
}

RegressionResult RegressionRunner::run(mcap::McapReader& reader) {
  RegressionResult r;
  const auto& reg = tools::TypeRegistry::instance();
  std::vector<CoreOutput> out;
  bool have_first = false;
  std::uint64_t last_log = 0;
  std::map<std::string, std::vector<RegressionCore*>> consumers;
  std::map<std::string, std::vector<Stream*>> outputs;
  for (auto& c : cores_) {
    for (const auto& t : c->input_topics()) consumers[t].push_back(c.get());
  }
  for (auto& s : streams_) outputs[s->topic].push_back(s.get());
  auto stream_of = [&](RegressionCore* c, const std::string& topic) -> Stream* {
    for (auto& s : streams_) {
      if (s->core == c && s->topic == topic) return s.get();
    }
    return nullptr;
  };

  // Routes per channel, looked up once (millions of messages go through here).
  struct Route {
    const std::vector<Stream*>* outputs = nullptr;
    const std::vector<RegressionCore*>* consumers = nullptr;
  };
  std::map<const mcap::Channel*, Route> routes;
  // The core's outputs into their streams, compared; false at a difference or when the
  // core says the recording cannot be replayed through it.
  auto deliver = [&](RegressionCore* c, std::uint64_t after) {
    for (CoreOutput& o : out) {
      Stream* s = stream_of(c, o.topic);
      if (s == nullptr) continue;
      s->produced_any = true;
      const std::uint64_t key = s->keyed ? key_of(o.payload, s->by_stamp) : 0;
      s->produced.push_back(Produced{std::move(o.payload), after, key});
      if (!match(*s, r)) return false;
    }
    if (!c->problem().empty()) {
      r.difference = "core " + std::string(c->name()) + " cannot replay this recording: " + c->problem();
      return false;
    }
    return true;
  };
  const mcap::ReadReport rep = reader.read([&](const mcap::MessageView& m) {
    if (!have_first) {
      first_log_ = m.log_time;
      have_first = true;
    }
    last_log = m.log_time;
    const std::string& topic = m.channel->topic;
    auto route = routes.find(m.channel);
    if (route == routes.end()) {
      Route r0;
      if (auto it = outputs.find(topic); it != outputs.end()) r0.outputs = &it->second;
      if (auto it = consumers.find(topic); it != consumers.end()) r0.consumers = &it->second;
      route = routes.emplace(m.channel, r0).first;
    }
    // A recorded output first (it may be an input of another core too).
    if (route->second.outputs != nullptr) {
      for (Stream* s : *route->second.outputs) {
        if (!s->core->own_output(topic, m.data, m.size)) {
          ++r.skipped_other;
          continue;
        }
        if (!s->produced_any && s->prod_head == s->produced.size()) {
          const tools::TypeInfo* type = reg.by_topic(topic);
          tools::Value v;
          if (type && reg.decoder().decode(type->name, m.data, m.size, v).empty() &&
              s->core->startup_output(topic, v)) {
            ++r.skipped_startup;
            continue;
          }
        }
        s->recorded.push_back(Recorded{std::vector<std::uint8_t>(m.data, m.data + m.size), m.log_time, 0});
        if (s->keyed) s->recorded.back().key = key_of(s->recorded.back().payload, s->by_stamp);
        if (!match(*s, r)) return false;
      }
    }
    if (route->second.consumers != nullptr) {
      for (RegressionCore* c : *route->second.consumers) {
        ++r.inputs;
        out.clear();
        c->feed(topic, m.log_time, m.data, m.size, out);
        if (!deliver(c, m.log_time)) return false;
      }
    }
    return true;
  });
  if (r.difference.empty()) {
    for (auto& c : cores_) {
      out.clear();
      c->finish(out);
      if (!deliver(c.get(), last_log)) break;
    }
  }
  r.recording_s = have_first ? static_cast<double>(last_log - first_log_) * 1e-9 : 0.0;
  if (!rep.problem.empty()) r.file_problem = rep.problem;
  for (auto& c : cores_) {
    const std::string n = c->notes();
    if (!n.empty()) r.notes.push_back(std::string(c->name()) + ": " + n);
  }
  if (!r.difference.empty()) return r;
  if (rep.corrupt && !rep.stopped) {
    r.difference = "the recording is damaged: " + rep.problem;
    return r;
  }
  // Unmatched outputs at the end.
  for (auto& s : streams_) {
    if (s->keyed && s->core->ran()) {
      // Recorded outputs after the last produced one: written outside the steps the replay
      // has (after the last); produced ones after the last recorded: the recording ended.
      std::uint64_t after = 0, cut = 0;
      for (std::size_t i = s->rec_head; i < s->recorded.size(); ++i) after += s->recorded[i].key >= s->last_key ? 1 : 0;
      for (std::size_t i = s->prod_head; i < s->produced.size(); ++i) cut += s->produced[i].key > s->last_key ? 1 : 0;
      if (after == s->recorded.size() - s->rec_head && cut == s->produced.size() - s->prod_head) {
        const std::string who = std::string(s->core->name()) + ": " + s->topic + ": ";
        if (s->unrecorded > 0) {
          r.notes.push_back(who + std::to_string(s->unrecorded) +
                            " replayed output(s) the recording lacks (lost by the recorder), not compared");
        }
        if (s->repeats > 0) {
          r.notes.push_back(who + std::to_string(s->repeats) + " recorded repeat(s) of the output before (a republish), not compared");
        }
        if (s->before_first > 0) {
          r.notes.push_back(who + std::to_string(s->before_first) +
                            " recorded output(s) before the first replayed one, not compared");
        }
        if (after > 0) {
          r.notes.push_back(who + std::to_string(after) + " recorded output(s) after the last replayed one (seq > " +
                            std::to_string(s->last_key) + ": written outside the replayed steps), not compared");
        }
        if (cut > 0) {
          r.notes.push_back(who + std::to_string(cut) + " replayed output(s) after the end of the recording");
        }
        s->recorded.clear();
        s->rec_head = 0;
        s->produced.clear();
        s->prod_head = 0;
      }
    }
    const std::size_t rec_left = s->recorded.size() - s->rec_head;
    const std::size_t pro_left = s->produced.size() - s->prod_head;
    if (rec_left > 0 && !s->core->ran()) {
      r.notes.push_back(std::string(s->core->name()) + ": " + std::to_string(rec_left) + " recorded output(s) on " +
                        s->topic + " not compared (the recording gave the core nothing to run on)");
      continue;
    }
    if (rec_left > 0) {
      r.difference = "the recording has " + std::to_string(rec_left) + " more output(s) on " + s->topic +
                     " than core " + s->core->name() + " produced (the first at " +
                     seconds(s->recorded[s->rec_head].log_time, first_log_) + ")";
      return r;
    }
    if (pro_left > 0) {
      if (rep.truncated) {
        r.notes.push_back(std::string(s->core->name()) + ": " + std::to_string(pro_left) + " output(s) on " +
                          s->topic + " after the end of the truncated recording were not compared");
        continue;
      }
      r.difference = "core " + std::string(s->core->name()) + " produced " + std::to_string(pro_left) +
                     " output(s) on " + s->topic + " that the recording does not have (the first after the input at " +
                     seconds(s->produced[s->prod_head].after_log_time, first_log_) + ")";
      return r;
    }
  }
  r.identical = true;
  return r;
}

}  // namespace dtr::replay
