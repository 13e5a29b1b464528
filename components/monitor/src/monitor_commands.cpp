#include "monitor_commands.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "dtr/common/dds.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/monitor/health_table.hpp"
#include "dtr/monitor/rate_window.hpp"
#include "dtr/monitor/topology_report.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/raw_read_loop.hpp"
#include "dtr/tools/reader_qos.hpp"
#include "dtr/tools/tool_participant.hpp"
#include "dtr/tools/type_registry.hpp"

namespace dtr::monitor {

using tools::RawSample;
using tools::TypeInfo;
using tools::TypeRegistry;
using tools::Value;
namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr auto kSpin = std::chrono::milliseconds(50);

int fail(const std::string& what) {
  std::fprintf(stderr, "dtr-monitor: error: %s\n", what.c_str());
  return 1;
}

std::int64_t now_ns() { return monotonic_ns(); }

// The type of `topic`: --type, else the topic table, else what a discovered writer
// announces (waiting up to wait_s for one).
const TypeInfo* topic_type(const tools::ToolParticipant& p, const MonitorOptions& o, double wait_s,
                           std::string& why) {
  const auto& reg = TypeRegistry::instance();
  if (!o.type.empty()) {
    if (const TypeInfo* t = reg.lookup(o.type)) return t;
    why = "unknown type '" + o.type + "' (known: our 12 types, e.g. Wrench or dtr::msg::Wrench)";
    return nullptr;
  }
  if (const TypeInfo* t = reg.by_topic(o.topic)) return t;
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(wait_s * 1e9);
  do {
    for (const auto& e : p.discovery().endpoints) {
      if (e.topic == o.topic && e.is_writer) {
        if (const TypeInfo* t = reg.by_name(e.type)) return t;
        why = "topic '" + o.topic + "' carries type " + e.type + ", which is not one of ours";
        return nullptr;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (now_ns() < end && !StopSignal::requested());
  why = "topic '" + o.topic + "' is not in the topic table and no writer announced its type; use --type";
  return nullptr;
}

bool deadline_passed(std::int64_t end_ns) { return end_ns > 0 && now_ns() >= end_ns; }

}  // namespace

int cmd_list(const MonitorOptions& o) {
  tools::ToolParticipant p(o.common.dds(identity::kMonitor));
  const double wait = o.wait_s >= 0 ? o.wait_s : o.config.discovery_wait_s;
  const std::int64_t end = now_ns() + static_cast<std::int64_t>(wait * 1e9);
  while (now_ns() < end && !StopSignal::requested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const TopologyReport r = TopologyReport::build(p.discovery(), p.guid_prefix());
  const std::string out = o.json ? r.render_json() + "\n" : r.render_text();
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::fflush(stdout);
  return 0;
}

int cmd_echo(const MonitorOptions& o) {
  tools::ToolParticipant p(o.common.dds(identity::kMonitor));
  std::string why;
  const TypeInfo* type = topic_type(p, o, o.timeout_s > 0 ? o.timeout_s : o.config.discovery_wait_s, why);
  if (type == nullptr) return fail(why);
  fdds::DataReader* reader = p.create_raw_reader(o.topic, *type, tools::tool_reader_qos(p, o.topic, 64));
  const long want = o.once ? 1 : o.count;
  long got = 0;
  long bad = 0;
  tools::RawReadLoop loop;
  const auto& reg = TypeRegistry::instance();
  std::string line;
  loop.add(reader, [&](const RawSample& s, const fdds::SampleInfo&) {
    if (want > 0 && got >= want) return;
    Value v;
    const std::string err = reg.decoder().decode(type->name, s.bytes.data(), s.bytes.size(), v);
    if (!err.empty()) {
      ++bad;
      std::fprintf(stderr, "dtr-monitor: %s: sample not decoded as %s: %s\n", o.topic.c_str(),
                   type->name.c_str(), err.c_str());
      return;
    }
    const Value* shown = &v;
    if (!o.field.empty()) {
      shown = v.find(o.field);
      if (shown == nullptr) {
        std::fprintf(stderr, "dtr-monitor: error: %s has no field '%s'\n", type->name.c_str(), o.field.c_str());
        StopSignal::request();
        bad = -1;
        return;
      }
    }
    line.clear();
    if (o.json) {
      shown->append_json(line);
      line += '\n';
    } else {
      const bool block = shown->kind() == Value::Kind::object ||
                         (shown->kind() == Value::Kind::array && !shown->items().empty() &&
                          shown->items()[0].kind() == Value::Kind::object);
      line = block ? shown->to_text()
                   : (shown->kind() == Value::Kind::array ? shown->to_text() : shown->scalar_text()) + "\n";
      line += "---\n";
    }
    std::fwrite(line.data(), 1, line.size(), stdout);
    std::fflush(stdout);
    ++got;
  });
  const std::int64_t end = o.timeout_s > 0 ? now_ns() + static_cast<std::int64_t>(o.timeout_s * 1e9) : 0;
  while (!StopSignal::requested() && !(want > 0 && got >= want) && !deadline_passed(end)) loop.spin_once(kSpin);
  if (bad < 0) return 2;
  if (got == 0) {
    fdds::SubscriptionMatchedStatus m;
    reader->get_subscription_matched_status(m);
    char within[64] = "";
    if (end > 0) std::snprintf(within, sizeof within, " within %g s", o.timeout_s);
    std::fprintf(stderr, "dtr-monitor: no sample on %s%s (%d writer(s) matched)\n", o.topic.c_str(), within,
                 m.current_count);
    return 1;
  }
  return 0;
}

int cmd_rate(const MonitorOptions& o, bool bandwidth) {
  tools::ToolParticipant p(o.common.dds(identity::kMonitor));
  std::string why;
  const TypeInfo* type = topic_type(p, o, o.config.discovery_wait_s, why);
  if (type == nullptr) return fail(why);
  const int window = o.window > 0 ? o.window : o.config.window;
  fdds::DataReader* reader = p.create_raw_reader(o.topic, *type, tools::tool_reader_qos(p, o.topic, 1024));
  RateWindow rate(static_cast<std::size_t>(window));
  tools::RawReadLoop loop;
  loop.add(reader, [&](const RawSample& s, const fdds::SampleInfo&) { rate.add(now_ns(), s.bytes.size()); });
  const std::int64_t start = now_ns();
  const std::int64_t end = o.duration_s > 0 ? start + static_cast<std::int64_t>(o.duration_s * 1e9) : 0;
  const std::int64_t period = static_cast<std::int64_t>(o.config.report_period_s * 1e9);
  std::int64_t next = start + period;
  char buf[512];
  while (!StopSignal::requested() && !deadline_passed(end)) {
    loop.spin_once(kSpin);
    if (now_ns() < next) continue;
    next += period;
    const RateStats s = rate.stats();
    fdds::SampleLostStatus lost;
    reader->get_sample_lost_status(lost);
    if (o.json) {
      Value v = Value::object();
      v.set("topic", Value::string(o.topic));
      v.set("total", Value::unsigned_integer(s.total));
      v.set("window", Value::unsigned_integer(s.window));
      v.set("rate_hz", Value::real(s.rate_hz));
      v.set("period_mean_s", Value::real(s.period_mean_s));
      v.set("period_min_s", Value::real(s.period_min_s));
      v.set("period_max_s", Value::real(s.period_max_s));
      v.set("period_std_s", Value::real(s.period_std_s));
      v.set("bytes_per_s", Value::real(s.bytes_per_s));
      v.set("size_mean", Value::real(s.size_mean));
      v.set("size_min", Value::unsigned_integer(s.size_min));
      v.set("size_max", Value::unsigned_integer(s.size_max));
      v.set("lost", Value::integer(lost.total_count));
      std::printf("%s\n", v.to_json().c_str());
    } else if (s.window < 2) {
      std::printf("%s: no samples yet (%llu)\n", o.topic.c_str(), static_cast<unsigned long long>(s.total));
    } else if (bandwidth) {
      std::snprintf(buf, sizeof buf,
                    "%s: %.3f MB/s (%.1f kB/s)  size mean %.0f B min %zu max %zu  window %zu  lost %d",
                    o.topic.c_str(), s.bytes_per_s / 1e6, s.bytes_per_s / 1e3, s.size_mean, s.size_min,
                    s.size_max, s.window, lost.total_count);
      std::printf("%s\n", buf);
    } else {
      std::snprintf(buf, sizeof buf,
                    "%s: rate %.3f Hz  period min %.3f ms max %.3f ms std %.3f ms  window %zu  total %llu  lost %d",
                    o.topic.c_str(), s.rate_hz, s.period_min_s * 1e3, s.period_max_s * 1e3,
                    s.period_std_s * 1e3, s.window, static_cast<unsigned long long>(s.total),
                    lost.total_count);
      std::printf("%s\n", buf);
    }
    std::fflush(stdout);
  }
  return rate.total() > 0 || end == 0 ? 0 : 1;
}

int cmd_health(const MonitorOptions& o) {
  tools::ToolParticipant p(o.common.dds(identity::kMonitor));
  const TypeInfo* type = TypeRegistry::instance().by_topic(topics::kHealth.name);
  fdds::DataReader* reader = p.create_raw_reader(topics::kHealth.name, *type,
                                                 tools::tool_reader_qos(p, topics::kHealth.name, 64));
  HealthTable table(o.config.health_stale_s, o.config.rate_tolerance);
  std::map<fdds::InstanceHandle_t, std::string> writers;  // publication handle -> component
  msg::Health h;
  tools::RawReadLoop loop;
  loop.add(reader, [&](const RawSample& s, const fdds::SampleInfo& info) {
    if (!tools::deserialize_payload(s.bytes.data(), s.bytes.size(), h)) {
      spdlog::warn("dtr/health: a sample that does not decode as Health was dropped");
      return;
    }
    writers[info.publication_handle] = h.component_name().to_string();
    table.update(h, now_ns());
  });
  const bool tty = !o.json && isatty(STDOUT_FILENO) == 1;
  const std::int64_t start = now_ns();
  const double duration = o.once ? std::max(o.config.report_period_s, 1.0) : o.duration_s;
  const std::int64_t end = duration > 0 ? start + static_cast<std::int64_t>(duration * 1e9) : 0;
  const std::int64_t period = static_cast<std::int64_t>(o.config.report_period_s * 1e9);
  std::int64_t next = o.once ? end : start + period;
  for (;;) {
    loop.spin_once(kSpin);
    fdds::LivelinessChangedStatus live;
    if (reader->get_liveliness_changed_status(live) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
        (live.not_alive_count_change > 0 || live.alive_count_change > 0)) {
      auto it = writers.find(live.last_publication_handle);
      if (it != writers.end()) table.set_alive(it->second, live.not_alive_count_change <= 0);
    }
    const bool stop = StopSignal::requested() || deadline_passed(end);
    if (now_ns() >= next || stop) {
      next += period;
      const std::int64_t t = now_ns();
      std::string out;
      if (o.json) {
        out = table.render_json(t) + "\n";
      } else {
        // In a terminal the table is redrawn in place; in a pipe each update follows.
        out = (tty ? "\x1b[H\x1b[2J" : "") + std::string("dtr-monitor health (domain ") +
              std::to_string(o.common.domain) + ")\n" + table.render_text(t) + (tty ? "" : "\n");
      }
      std::fwrite(out.data(), 1, out.size(), stdout);
      std::fflush(stdout);
    }
    if (stop) break;
  }
  return 0;
}

// The operator's stop and reset from a terminal (docs/safety.md). The participant is the
// operator's identity: the latches of the components obey a reset from it only. The sample
// is written once the first reader matched and the others had --settle to match, then the
// command waits for every matched reader's acknowledgment (reliable, transient local).
int cmd_stop_request(const MonitorOptions& o, msg::StopCommand command) {
  const char* what = stop_command_name(command);
  const double timeout = o.timeout_s > 0 ? o.timeout_s : 5.0;
  const auto to_ms = [](double s) { return std::chrono::milliseconds(static_cast<long long>(s * 1e3)); };
  char timeout_text[32];
  std::snprintf(timeout_text, sizeof timeout_text, "%g s", timeout);
  const std::string detail =
      !o.detail.empty() ? o.detail
                        : std::string("operator ") + (command == msg::STOP_CMD_RESET ? "reset" : "stop") + " (dtr-monitor)";
  if (detail.size() > 127) return fail("--detail is " + std::to_string(detail.size()) + " characters long, at most 127");
  Participant p(o.common.dds(identity::kOperator));
  Writer<msg::StopRequest> w = p.make_writer<msg::StopRequest>(topics::kOperatorStop);
  const auto t0 = std::chrono::steady_clock::now();
  if (!w.wait_for_readers(1, to_ms(timeout))) {
    return fail(std::string(what) + " not delivered: no reader of " + topics::kOperatorStop.name + " on domain " +
                std::to_string(o.common.domain) + " within " + timeout_text +
                " (is the robot running, with the same --domain and --qos?)");
  }
  std::this_thread::sleep_for(to_ms(o.settle_s));
  msg::StopRequest r;
  r.header().stamp_ns(wall_time_ns());
  r.command(command);
  r.reason(msg::STOP_OPERATOR);
  r.detail(detail);
  if (const char* e = w.write(r)) return fail(std::string(what) + " not sent: " + e);
  const std::size_t readers = w.matched();
  const double left = timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto rc = w.raw()->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(std::max(left, 0.5)));
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return fail(std::string(what) + " sent to " + std::to_string(readers) +
                " reader(s) but not acknowledged by all within " + timeout_text +
                ": delivery unknown, check with `dtr-monitor echo dtr/safety/stop`");
  }
  // A reader drops the samples of a writer that is gone before it handed them on: a moment.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::printf("dtr-monitor: %s delivered to %zu reader(s) of %s as '%s' (%s)\n", what, readers,
              topics::kOperatorStop.name, identity::kOperator, detail.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace dtr::monitor
