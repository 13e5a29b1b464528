// dtr-replay: publishes an MCAP recording back onto DDS (--rate, --start-offset,
// --end-offset, --time-range, --topics/--exclude, --loop; each topic's QoS from its
// channel metadata), prints a recording's summary (--info), or runs the regression mode
// (--regression): the recorded inputs of a lesson through the cores as fast as possible,
// their outputs compared with the recorded ones, the first difference printed (time,
// topic, field), exit 1 on a difference. A truncated or damaged file is read up to its
// last good record with a message saying where it ends.
#include <CLI/CLI.hpp>

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>

#include "dtr/common/identity.hpp"
#include "dtr/coach/coach_config.hpp"
#include "dtr/common/cli.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/progress_line.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/mcap/recording_set.hpp"
#include "dtr/record/topic_filter.hpp"
#include "dtr/replay/admittance_regression_core.hpp"
#include "dtr/replay/coach_regression_core.hpp"
#include "dtr/replay/regression_runner.hpp"
#include "dtr/replay/replay_clock.hpp"
#include "dtr/replay/replay_config.hpp"
#include "dtr/tools/qos_summary.hpp"
#include "dtr/tools/raw_pubsub_type.hpp"
#include "dtr/tools/tool_participant.hpp"
#include "dtr/tools/type_registry.hpp"

namespace dtr::replay {
namespace {

namespace fdds = eprosima::fastdds::dds;
using tools::TypeRegistry;

struct Options {
  CommonOptions common;
  std::string file;
  double rate = 1.0;
  double start_offset_s = 0.0;
  double end_offset_s = -1.0;
  std::string time_range;     // "T0:T1" log time in ns
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  bool loop = false;
  bool info = false;
  bool regression = false;
  bool keep_going = false;
  std::vector<std::string> cores;
  std::string coach_config;
  std::string coach_mode;
  std::string admittance_config;
  std::string lesson;
};

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f s", s);
  return b;
}

void warn_problem(const mcap::ReadReport& rep, const std::string& what) {
  if (rep.problem.empty()) return;
  std::fprintf(stderr, "dtr-replay: warning: %s\n  %s %llu message(s) up to byte %llu (the last good record).\n",
               rep.problem.c_str(), what.c_str(), static_cast<unsigned long long>(rep.messages),
               static_cast<unsigned long long>(rep.good_bytes));
}

// --info: what the recording holds (summary if complete, else a linear read).
int info(const Options& o) {
  mcap::McapReader r;
  r.open(o.file);
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t first = 0, last = 0;
  const mcap::ReadReport rep = r.read([&](const mcap::MessageView& m) {
    if (counts.empty() && first == 0) first = m.log_time;
    last = m.log_time;
    ++counts[m.channel->id];
    return true;
  });
  std::printf("file:        %s (%llu bytes)\n", o.file.c_str(), static_cast<unsigned long long>(r.file_size()));
  std::printf("library:     %s\n", r.header().library.c_str());
  std::printf("status:      %s\n", rep.ok() && r.has_summary() ? "complete (summary, CRCs checked)"
                                  : rep.ok() ? ("data complete, no usable summary: " + r.summary_problem()).c_str()
                                             : rep.problem.c_str());
  std::printf("messages:    %llu in %llu chunk(s)\n", static_cast<unsigned long long>(rep.messages),
              static_cast<unsigned long long>(rep.chunks));
  std::printf("duration:    %s\n", seconds_text(static_cast<double>(last - first) * 1e-9).c_str());
  if (r.has_summary()) {
    std::uint64_t c = 0, u = 0;
    std::set<std::string> kinds;
    for (const auto& ci : r.chunk_indexes()) {
      c += ci.compressed_size;
      u += ci.uncompressed_size;
      kinds.insert(ci.compression.empty() ? "none" : ci.compression);
    }
    std::string k;
    for (const auto& s : kinds) k += (k.empty() ? "" : ", ") + s;
    std::printf("compression: %s, %llu -> %llu bytes (%.1f %%)\n", k.c_str(), static_cast<unsigned long long>(u),
                static_cast<unsigned long long>(c), u ? 100.0 * static_cast<double>(c) / static_cast<double>(u) : 0.0);
  }
  std::printf("channels:\n");
  for (const auto& [id, ch] : r.channels()) {
    const auto sit = r.schemas().find(ch.schema_id);
    const std::string type = sit == r.schemas().end() ? "?" : sit->second.name + " (" + sit->second.encoding + ")";
    tools::QosSummary q;
    const std::string bad = q.from_metadata(ch.metadata);
    std::printf("  %-22s %8llu  %s  %s  qos: %s\n", ch.topic.c_str(), static_cast<unsigned long long>(counts[id]),
                type.c_str(), ch.message_encoding.c_str(), bad.empty() ? q.text().c_str() : ("bad " + bad).c_str());
  }
  for (const auto& a : r.attachments()) {
    std::printf("attachment:  %s (%s, %zu bytes)\n", a.name.c_str(), a.media_type.c_str(), a.data.size());
  }
  for (const auto& m : r.metadata()) {
    std::string kv;
    for (const auto& [k, v] : m.metadata) kv += (kv.empty() ? "" : ", ") + k + "=" + v;
    std::printf("metadata:    %s: %s\n", m.name.c_str(), kv.c_str());
  }
  return rep.ok() ? 0 : 3;
}

coach::CoachConfig coach_config_for(const Options& o, const ReplayConfig& cfg, mcap::McapReader& reader,
                                    std::string& source) {
  std::string path = !o.coach_config.empty() ? o.coach_config : cfg.regression.coach_config;
  if (path.empty()) {
    for (const auto& a : reader.attachments()) {
      if (a.name == "coach.yaml") {
        // The configuration the recorded run used (dtr-record --attach config/coach.yaml).
        char tmpl[] = "/tmp/dtr-replay-coach-yaml-XXXXXX";
        const int fd = mkstemp(tmpl);
        if (fd < 0) throw std::runtime_error("cannot create a temporary file");
        ::close(fd);
        std::ofstream(tmpl, std::ios::binary) << a.data;
        coach::CoachConfig c = coach::CoachConfig::load_file(tmpl);
        ::unlink(tmpl);
        source = o.file + " (attachment coach.yaml)";
        return c;
      }
    }
    path = default_config_path("coach.yaml");
  }
  source = path;
  return coach::CoachConfig::load_file(path);
}

// The admittance core's configuration and lesson: options, then replay.yaml, then the
// recording's lesson.yaml attachment (a lesson plan names no files), then the defaults.
AdmittanceSetup admittance_setup_for(const Options& o, const ReplayConfig& cfg, mcap::McapReader& reader,
                                     std::string& source) {
  std::string path = !o.admittance_config.empty() ? o.admittance_config : cfg.regression.admittance_config;
  if (path.empty()) path = default_config_path("admittance.yaml");
  std::string lesson = !o.lesson.empty() ? o.lesson : cfg.regression.admittance_lesson;
  std::string tmp;
  if (lesson.empty()) {
    for (const auto& a : reader.attachments()) {
      if (a.name == "lesson.yaml") {
        char tmpl[] = "/tmp/dtr-replay-lesson-yaml-XXXXXX";
        const int fd = mkstemp(tmpl);
        if (fd < 0) throw std::runtime_error("cannot create a temporary file");
        ::close(fd);
        std::ofstream(tmpl, std::ios::binary) << a.data;
        tmp = lesson = tmpl;
        break;
      }
    }
  }
  AdmittanceSetup s;
  try {
    s = AdmittanceSetup::load(path, lesson);
  } catch (...) {
    if (!tmp.empty()) ::unlink(tmp.c_str());
    throw;
  }
  if (!tmp.empty()) ::unlink(tmp.c_str());
  source = path + ", lesson " + (tmp.empty() ? s.lesson_path : o.file + " (attachment lesson.yaml)");
  return s;
}

int regression(const Options& o, const ReplayConfig& cfg) {
  mcap::McapReader reader;
  reader.open(o.file);
  // Attachments live at the start of the file: a read that stops at once collects them.
  reader.read([](const mcap::MessageView&) { return false; });
  const std::vector<std::string> names = o.cores.empty() ? cfg.regression.cores : o.cores;
  std::unique_ptr<coach::CoachConfig> coach_cfg;
  std::unique_ptr<AdmittanceSetup> adm_setup;
  for (const auto& n : names) {
    if (n == "coach") {
      std::string source;
      coach_cfg = std::make_unique<coach::CoachConfig>(coach_config_for(o, cfg, reader, source));
      const std::string mode = !o.coach_mode.empty() ? o.coach_mode : cfg.regression.coach_mode;
      if (mode == "pt") coach_cfg->mode = coach::CoachMode::pt;
      if (mode == "constant") coach_cfg->mode = coach::CoachMode::constant;
      spdlog::info("coach core: configuration {}, mode {}", source, coach::mode_name(coach_cfg->mode));
    } else if (n == "admittance") {
      std::string source;
      adm_setup = std::make_unique<AdmittanceSetup>(admittance_setup_for(o, cfg, reader, source));
      spdlog::info("admittance core: configuration {}", source);
    } else {
      throw std::runtime_error("unknown core '" + n + "'; known: coach, admittance");
    }
  }
  if (!coach_cfg && !adm_setup) throw std::runtime_error("no core to run (--cores or regression.cores)");
  const std::int64_t t0 = monotonic_ns();
  std::vector<std::unique_ptr<RegressionCore>> cores;
  for (const auto& n : names) {
    if (n == "coach") cores.push_back(std::make_unique<CoachRegressionCore>(*coach_cfg, cfg.regression.student));
    if (n == "admittance") {
      cores.push_back(std::make_unique<AdmittanceRegressionCore>(*adm_setup));
    }
  }
  mcap::McapReader rd;
  rd.open(o.file);
  RegressionRunner runner(std::move(cores), cfg.regression.ignore_fields);
  runner.keep_going(o.keep_going);
  const RegressionResult r = runner.run(rd);
  const double took = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  if (!r.file_problem.empty()) {
    std::fprintf(stderr, "dtr-replay: warning: %s\n  compared the outputs up to the last good record.\n",
                 r.file_problem.c_str());
  }
  for (const auto& n : r.notes) std::fprintf(stderr, "dtr-replay: note: %s\n", n.c_str());
  std::string per;
  for (const auto& [t, n] : r.compared_per_topic) per += (per.empty() ? "" : ", ") + t + " " + std::to_string(n);
  if (!r.identical) {
    std::printf("regression: DIFFERENT: %s\n", r.difference.c_str());
    if (o.keep_going && r.differing > 0) {
      std::printf("regression: %llu output(s) identical before it; %llu of %llu output(s) compared differ (%s), "
                  "%llu input(s) fed; %.3f s of recording in %.3f s (%.0fx real time)\n",
                  static_cast<unsigned long long>(r.before_difference), static_cast<unsigned long long>(r.differing),
                  static_cast<unsigned long long>(r.compared), per.empty() ? "none" : per.c_str(),
                  static_cast<unsigned long long>(r.inputs), r.recording_s, took,
                  took > 0 ? r.recording_s / took : 0.0);
    } else {
      std::printf("regression: %llu output(s) identical before it (%s), %llu input(s) fed\n",
                  static_cast<unsigned long long>(r.compared), per.empty() ? "none" : per.c_str(),
                  static_cast<unsigned long long>(r.inputs));
    }
    return 1;
  }
  std::printf("regression: identical: %llu output(s) compared (%s), %llu start-up output(s) skipped, %llu input(s) fed; "
              "%.3f s of recording in %.3f s (%.0fx real time)\n",
              static_cast<unsigned long long>(r.compared), per.empty() ? "none" : per.c_str(),
              static_cast<unsigned long long>(r.skipped_startup), static_cast<unsigned long long>(r.inputs),
              r.recording_s, took, took > 0 ? r.recording_s / took : 0.0);
  if (r.compared == 0) {
    std::fprintf(stderr, "dtr-replay: error: nothing was compared: the recording has no output of the cores' topics\n");
    return 1;
  }
  return 0;
}

// Publishing: a Component (DDS set-up may throw; the loop does not).
class ReplayNode : public Component {
 public:
  ReplayNode(Options o, ReplayConfig cfg) : o_(std::move(o)), cfg_(std::move(cfg)), clock_(o_.rate) {}
  const char* name() const noexcept override { return "replay"; }

  void configure() override {
    reader_.open(o_.file);
    filter_ = record::TopicFilter(o_.topics, o_.exclude);
    if (!reader_.has_summary()) {
      std::fprintf(stderr, "dtr-replay: warning: %s: %s; reading the data section linearly\n", o_.file.c_str(),
                   reader_.summary_problem().c_str());
      // Channels appear only while reading: a first pass collects them (and finds the end).
      ReadOptions_ none;
      none.channel_filter = [](const mcap::Channel&) { return false; };
      const mcap::ReadReport rep = reader_.read({}, none);
      if (!rep.problem.empty()) std::fprintf(stderr, "dtr-replay: warning: %s\n", rep.problem.c_str());
    }
    // Start of the recording: the first message.
    first_log_ = reader_.has_summary() ? reader_.summary_statistics().message_start_time : 0;
    if (first_log_ == 0) {
      reader_.read([this](const mcap::MessageView& m) {
        first_log_ = m.log_time;
        return false;
      });
    }
    range_start_ = first_log_ + static_cast<std::uint64_t>(o_.start_offset_s * 1e9);
    range_end_ = o_.end_offset_s >= 0 ? first_log_ + static_cast<std::uint64_t>(o_.end_offset_s * 1e9) : UINT64_MAX;
    if (!o_.time_range.empty()) {
      const std::size_t colon = o_.time_range.find(':');
      try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        if (colon > 0) range_start_ = std::max<std::uint64_t>(range_start_, std::stoull(o_.time_range.substr(0, colon)));
        if (colon + 1 < o_.time_range.size()) range_end_ = std::min<std::uint64_t>(range_end_, std::stoull(o_.time_range.substr(colon + 1)));
      } catch (const std::exception&) {
        throw ConfigError("--time-range " + o_.time_range + ": expected T0:T1 (log time in ns; either may be empty)");
      }
    }
    if (range_end_ < range_start_) throw ConfigError("the time range is empty (end before start)");
  }

  void activate() override {
    participant_ = std::make_unique<tools::ToolParticipant>(o_.common.dds(identity::kReplay));
    for (const auto& [id, ch] : reader_.channels()) make_writer(ch);
    if (writers_.empty()) throw std::runtime_error(o_.file + ": no channel to publish (filters, or no known type)");
    // Give readers time to match so the first samples are not lost.
    const std::int64_t until = monotonic_ns() + static_cast<std::int64_t>(cfg_.wait_for_readers_s * 1e9);
    while (monotonic_ns() < until && !StopSignal::requested()) {
      bool all = true;
      for (const auto& [id, w] : writers_) {
        fdds::PublicationMatchedStatus st;
        w.writer->get_publication_matched_status(st);
        if (st.current_count == 0) all = false;
      }
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  int run() override {
    std::uint64_t published = 0;
    std::uint64_t invalid = 0;
    std::uint64_t last_log = first_log_;
    const std::int64_t start = monotonic_ns();
    clock_.start(start, range_start_);
    mcap::ReadOptions ro;
    ro.start_time = range_start_;
    ro.end_time = range_end_;
    ro.channel_filter = [this](const mcap::Channel& c) { return writers_.count(c.id) > 0; };
    tools::RawSample raw;
    mcap::ReadReport rep;
    // On a terminal: where the playback is (log time from the start of the range).
    ProgressLine progress;
    double total_s = 0;
    if (reader_.has_summary()) {
      const std::uint64_t end = std::min(range_end_, reader_.summary_statistics().message_end_time);
      if (end > range_start_) total_s = static_cast<double>(end - range_start_) * 1e-9;
    }
    for (int pass = 0;; ++pass) {
      rep = reader_.read(
          [&](const mcap::MessageView& m) {
            if (StopSignal::requested()) return false;
            Out& w = writers_.at(m.channel->id);
            if (const char* why = w.type->validate(m.data, m.size)) {
              if (invalid++ < 10) spdlog::warn("{}: recorded sample not replayed: {}", m.channel->topic, why);
              return true;
            }
            if (clock_.paced()) {
              const std::int64_t due = clock_.due_ns(m.log_time);
              timespec ts{static_cast<time_t>(due / 1000000000LL), static_cast<long>(due % 1000000000LL)};
              while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
                if (StopSignal::requested()) return false;
              }
            }
            raw.bytes.assign(m.data, m.data + m.size);
            if (w.writer->write(&raw)) ++published;
            last_log = m.log_time;
            if (const std::int64_t now = monotonic_ns(); progress.due(now)) {
              const double at = static_cast<double>(m.log_time - range_start_) * 1e-9;
              char b[160];
              std::snprintf(b, sizeof b, "dtr-replay: %s", ProgressLine::hms(at).c_str());
              std::string line = b;
              if (total_s > 0) {
                std::snprintf(b, sizeof b, " / %s (%.0f%%)", ProgressLine::hms(total_s).c_str(), 100.0 * at / total_s);
                line += b;
              }
              std::snprintf(b, sizeof b, " | %llu samples | pass %d | rate %.2fx", static_cast<unsigned long long>(published),
                            pass + 1, o_.rate);
              progress.draw(now, line + b);
            }
            return true;
          },
          ro);
      if (pass == 0) warn_problem(rep, "replayed the");
      if (!o_.loop || StopSignal::requested() || rep.corrupt) break;
      clock_.next_loop(last_log - range_start_, static_cast<std::uint64_t>(cfg_.loop_gap_s * 1e9));
    }
    // Let reliable readers receive and acknowledge the tail.
    for (auto& [id, w] : writers_) {
      const auto ms = static_cast<std::int32_t>(cfg_.linger_s * 1000);
      w.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(ms / 1000, static_cast<std::uint32_t>(ms % 1000) * 1000000u));
    }
    progress.finish();
    std::fprintf(stderr, "dtr-replay: published %llu sample(s) on %zu topic(s) in %.3f s%s\n",
                 static_cast<unsigned long long>(published), writers_.size(),
                 static_cast<double>(monotonic_ns() - start) * 1e-9,
                 invalid ? (" (" + std::to_string(invalid) + " invalid sample(s) not replayed)").c_str() : "");
    return 0;
  }

  void deactivate() noexcept override {}

 private:
  using ReadOptions_ = mcap::ReadOptions;
  struct Out {
    const tools::TypeInfo* type;
    fdds::DataWriter* writer;
  };

  void make_writer(const mcap::Channel& ch) {
    if (!filter_.accepts(ch.topic)) return;
    const auto sit = reader_.schemas().find(ch.schema_id);
    const tools::TypeInfo* type = sit == reader_.schemas().end() ? nullptr : TypeRegistry::instance().by_name(sit->second.name);
    // The recorder's Foxglove schema channels (dtr/foxglove/*) are views of recorded topics,
    // not DDS topics: a live dtr-foxglove makes them again from the replayed samples.
    if (ch.metadata.count("foxglove.derived_from")) return;
    if (type == nullptr || ch.message_encoding != "cdr") {
      std::fprintf(stderr, "dtr-replay: warning: %s: schema %s / encoding %s is not one of our types; skipped\n",
                   ch.topic.c_str(), sit == reader_.schemas().end() ? "?" : sit->second.name.c_str(),
                   ch.message_encoding.c_str());
      return;
    }
    // The topic's QoS as recorded (channel metadata), on the default writer QoS.
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    tools::QosSummary s;
    const std::string bad = s.from_metadata(ch.metadata);
    if (!bad.empty()) throw std::runtime_error(o_.file + ": channel " + ch.topic + ": bad QoS metadata " + bad);
    s.apply(q);
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    q.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
    if (q.history().kind == fdds::KEEP_LAST_HISTORY_QOS) {
      q.resource_limits().max_samples_per_instance = std::max(q.history().depth, 1);
      q.resource_limits().max_samples = std::max(q.history().depth, 1);
      q.resource_limits().max_instances = 1;
    }
    spdlog::debug("{}: {}", ch.topic, s.text());
    if (!o_.common.security.empty()) {
      // On a secured domain the replayer's permissions never grant the command topics
      // (joint command, stop, operator, gains, feedback): those channels are not replayed.
      try {
        writers_[ch.id] = Out{type, participant_->create_raw_writer(ch.topic, *type, q)};
      } catch (const DdsError&) {
        std::fprintf(stderr, "dtr-replay: warning: %s: not permitted to the replay identity on a secured "
                     "domain (docs/security.md); skipped\n", ch.topic.c_str());
      }
      return;
    }
    writers_[ch.id] = Out{type, participant_->create_raw_writer(ch.topic, *type, q)};
  }

  Options o_;
  ReplayConfig cfg_;
  ReplayClock clock_;
  mcap::McapReader reader_;
  record::TopicFilter filter_;
  std::unique_ptr<tools::ToolParticipant> participant_;
  std::map<std::uint16_t, Out> writers_;
  std::uint64_t first_log_ = 0;
  std::uint64_t range_start_ = 0;
  std::uint64_t range_end_ = UINT64_MAX;
};

}  // namespace
}  // namespace dtr::replay

int main(int argc, char** argv) {
  using namespace dtr::replay;
  CLI::App app{"dtr-replay: publish an MCAP recording on DDS, or run it through the cores (--regression)", "dtr-replay"};
  Options o;
  dtr::add_common_options(app, o.common, "replay.yaml");
  app.add_option("file", o.file,
                 "MCAP file (dtr-record -o FILE; with the files FILE_NNN of a split or restarted recorder: "
                 "read as one recording)")
      ->required();
  app.add_option("--rate", o.rate, "Speed factor (2 = twice real time; 0 = as fast as possible)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--start-offset", o.start_offset_s, "Start this many seconds into the recording")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--end-offset", o.end_offset_s, "Stop this many seconds into the recording")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-range", o.time_range, "Only messages with log time in T0:T1 (ns; either may be empty)");
  app.add_option("--topics", o.topics, "Allow list of topic patterns (globs), comma separated")->delimiter(',');
  app.add_option("--exclude", o.exclude, "Block list of topic patterns (globs), comma separated")->delimiter(',');
  app.add_flag("--loop", o.loop, "Start again at the end until SIGINT/SIGTERM");
  app.add_flag("--info", o.info, "Print what the recording holds and exit (status 3 if it is damaged)");
  app.add_flag("--regression", o.regression,
               "Feed the recorded inputs through the cores and compare their outputs with the recorded ones");
  app.add_flag("--keep-going", o.keep_going,
               "--regression: compare every output instead of stopping at the first difference (prints the first "
               "and how many differ)");
  app.add_option("--cores", o.cores, "Cores for --regression (coach, admittance; default: config)")->delimiter(',');
  app.add_option("--coach-config", o.coach_config, "Coach configuration for --regression (default: the "
                                                   "recording's coach.yaml attachment, else config/coach.yaml)");
  app.add_option("--coach-mode", o.coach_mode, "pt or constant (default: the coach configuration's)")
      ->check(CLI::IsMember({"pt", "constant"}));
  app.add_option("--admittance-config", o.admittance_config,
                 "Admittance configuration for --regression (default: config/admittance.yaml)");
  app.add_option("--lesson", o.lesson, "Lesson plan of the admittance core for --regression (default: the "
                                       "recording's lesson.yaml attachment, else the configuration's lesson)");
  if (const int rc = dtr::parse_command_line(app, argc, argv, o.common); rc >= 0) return rc;
  // The recording's set (dtr/mcap/recording_set.hpp): FILE, then FILE_NNN by number.
  const std::vector<std::string> set = dtr::mcap::recording_set_paths(o.file);
  if (set.empty()) {
    std::fprintf(stderr, "dtr-replay: error: %s: no such file (nor numbered files %s of a recording)\n", o.file.c_str(),
                 dtr::mcap::numbered_name(o.file, 0).c_str());
    return 2;
  }
  struct TempFile {
    std::string path;
    ~TempFile() {
      if (!path.empty()) std::remove(path.c_str());
    }
  } merged;
  try {
    ReplayConfig cfg = ReplayConfig::load_file(o.common.config);
    if (o.info) {
      if (set.size() == 1) {
        o.file = set.front();
        return info(o);
      }
      std::printf("recording:   %s: %zu files (a split or restarted recorder), in this order\n", o.file.c_str(),
                  set.size());
      int rc = 0;
      for (const std::string& f : set) {
        std::printf("\n");
        Options one = o;
        one.file = f;
        rc = std::max(rc, info(one));
      }
      return rc;
    }
    if (set.size() > 1) {
      // Playback and --regression read one file: the set's messages merged, in order.
      char tmpl[] = "/tmp/dtr-replay-set-XXXXXX";
      const int fd = mkstemp(tmpl);
      if (fd < 0) throw std::runtime_error("cannot make a temporary file for the recording set");
      close(fd);
      merged.path = tmpl;
      const dtr::mcap::MergeReport mr = dtr::mcap::merge_recording_set(set, merged.path);
      std::string names;
      for (const auto& f : set) names += (names.empty() ? "" : ", ") + f;
      std::fprintf(stderr, "dtr-replay: note: %s is a recording of %zu files (%s): %llu message(s) read as one\n",
                   o.file.c_str(), set.size(), names.c_str(), static_cast<unsigned long long>(mr.messages));
      for (const auto& p : mr.problems) std::fprintf(stderr, "dtr-replay: warning: %s\n", p.c_str());
      o.file = merged.path;
    } else {
      o.file = set.front();
    }
    if (o.regression) return regression(o, cfg);
    ReplayNode node(std::move(o), std::move(cfg));
    return dtr::run_component(node);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtr-replay: error: %s\n", e.what());
    return 1;
  }
}
