// dtr-record: records DDS topics into MCAP files (chunked, indexed, CRCs, zstd/lz4),
// schema encoding omgidl (flattened IDL of each type), message encoding cdr (the
// serialized payload exactly as received), channel metadata with the topic's QoS. Counts
// every sample and every sequence gap; survives kill -9 without losing a sample it took:
// each record of the open chunk also goes into FILE.wal as it arrives (a shared mapping:
// the page cache holds it), and McapReader reads it after the file's last complete chunk. Also records the Foxglove schema channels of the 3D picture
// (dtr/foxglove/*: frame transforms, laser scans, legs, desired path; dtr::foxglove_scene),
// made from the recorded samples, subject to the same --topics / --exclude.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <spdlog/spdlog.h>

#include "dtr/common/dds.hpp"
#include "dtr/common/identity.hpp"
#include "dtr/common/cli.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/lifecycle.hpp"
#include "dtr/common/progress_line.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/foxglove/scene.hpp"
#include "dtr/record/record_config.hpp"
#include "dtr/record/recording.hpp"
#include "dtr/record/topic_filter.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/raw_read_loop.hpp"
#include "dtr/tools/reader_qos.hpp"
#include "dtr/tools/sample_header.hpp"
#include "dtr/tools/tool_participant.hpp"
#include "dtr/tools/type_registry.hpp"

namespace dtr::record {
namespace {

namespace fdds = eprosima::fastdds::dds;
using tools::TypeInfo;
using tools::TypeRegistry;

struct Options {
  CommonOptions common;
  std::string output;
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  std::string compression;
  double split_size_mb = -1;
  double split_duration_s = -1;
  double duration_s = 0;
  std::vector<std::string> attach;
  std::string urdf;
};

std::string default_output() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[64];
  std::strftime(b, sizeof b, "dtr-%Y%m%d-%H%M%S.mcap", &tm);
  return b;
}

std::uint64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  if (t.seconds() < 0) return 0;
  return static_cast<std::uint64_t>(t.seconds()) * 1000000000ull + t.nanosec();
}

class RecordNode : public Component {
 public:
  explicit RecordNode(Options o) : o_(std::move(o)) {}
  const char* name() const noexcept override { return "record"; }

  void configure() override {
    cfg_ = RecordConfig::load_file(o_.common.config);
    if (!o_.compression.empty()) {
      const auto c = mcap::parse_compression(o_.compression);
      if (!c || o_.compression.empty()) {
        throw ConfigError("--compression " + o_.compression + ": allowed: none, lz4, zstd");
      }
      cfg_.compression = *c;
    }
    if (!o_.topics.empty()) cfg_.topics = o_.topics;
    if (!o_.exclude.empty()) cfg_.exclude = o_.exclude;
    if (o_.split_size_mb >= 0) cfg_.split_size_mb = o_.split_size_mb;
    if (o_.split_duration_s >= 0) cfg_.split_duration_s = o_.split_duration_s;
    cfg_.validate(o_.common.config + " + command line");
    filter_ = TopicFilter(cfg_.topics, cfg_.exclude);
    configure_foxglove();

    RecordingOptions ro;
    ro.output = o_.output.empty() ? default_output() : o_.output;
    ro.writer.compression = cfg_.compression;
    ro.writer.zstd_level = cfg_.zstd_level;
    ro.writer.chunk_size = cfg_.chunk_size_kb * 1024;
    ro.writer.max_chunk_duration_ns = static_cast<std::uint64_t>(cfg_.chunk_max_duration_s * 1e9);
    ro.writer.library = "dtr-record 0.1";
    ro.writer.wal = true;  // every record into the page cache as it arrives (a memcpy, no system call)
    ro.split_bytes = static_cast<std::uint64_t>(cfg_.split_size_mb * 1e6);
    ro.split_duration_ns = static_cast<std::uint64_t>(cfg_.split_duration_s * 1e9);
    for (const auto& path : o_.attach) {
      std::ifstream in(path, std::ios::binary);
      if (!in) throw ConfigError("--attach " + path + ": cannot read the file");
      std::ostringstream s;
      s << in.rdbuf();
      const std::size_t slash = path.find_last_of('/');
      const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
      const bool yaml = base.size() > 5 && (base.rfind(".yaml") == base.size() - 5 || base.rfind(".yml") == base.size() - 4);
      ro.attachments.push_back({base, yaml ? "application/yaml" : "application/octet-stream", s.str()});
    }
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    ro.file_metadata["host"] = host;
    ro.file_metadata["domain"] = std::to_string(o_.common.domain);
    ro.file_metadata["qos_file"] = o_.common.qos.empty() ? default_qos_path() : o_.common.qos;
    ro.file_metadata["compression"] = mcap::compression_name(cfg_.compression);
    recording_ = std::make_unique<Recording>(std::move(ro));
  }

  void activate() override {
    participant_ = std::make_unique<tools::ToolParticipant>(o_.common.dds(identity::kRecorder));
    recording_->open(static_cast<std::uint64_t>(wall_time_ns()));
    if (recording_->resumed_set()) {
      spdlog::warn("{}: files of this recording exist (a restarted recorder?): recording into {}; "
                   "nothing is overwritten (dtr-replay {} reads the whole set)",
                   o_.output.empty() ? recording_->files().front() : o_.output, recording_->files().front(),
                   o_.output.empty() ? recording_->files().front() : o_.output);
    }
    for (const TypeInfo& t : TypeRegistry::instance().types()) {
      if (filter_.accepts(t.topic.name)) subscribe(t.topic.name, t, nullptr);
    }
    const TypeInfo* health = TypeRegistry::instance().by_topic(topics::kHealth.name);
    health_writer_ = participant_->create_raw_writer(topics::kHealth.name, *health,
                                                     participant_->writer_qos(topics::kHealth.profile));
    spdlog::info("recording {} topic(s) into {}", subs_.size(), recording_->files().front());
  }

  int run() override {
    const std::int64_t start = wall_time_ns();
    const std::int64_t end = o_.duration_s > 0 ? start + static_cast<std::int64_t>(o_.duration_s * 1e9) : 0;
    std::int64_t next_discovery = start;
    std::int64_t next_health = start;
    ProgressLine progress;  // on a terminal only
    while (!StopSignal::requested() && !(end > 0 && wall_time_ns() >= end)) {
      loop_.spin_once(std::chrono::milliseconds(20));
      if (!error_.empty()) break;
      const std::int64_t now = wall_time_ns();
      if (!recording_->tick(static_cast<std::uint64_t>(now))) {
        error_ = recording_->error();
        break;
      }
      if (now >= next_discovery) {
        next_discovery = now + static_cast<std::int64_t>(cfg_.discovery_period_s * 1e9);
        discover();
      }
      if (now >= next_health) {
        next_health = now + static_cast<std::int64_t>(cfg_.health_period_s * 1e9);
        publish_health(now, msg::LC_ACTIVE);
      }
      if (progress.due(now)) {
        const TopicCounts t = counts_.total();
        char b[200];
        std::snprintf(b, sizeof b, "dtr-record: %s | %llu samples on %zu topic(s) | %llu lost | %.1f MB | %zu file(s)",
                      ProgressLine::hms(static_cast<double>(now - start) * 1e-9).c_str(),
                      static_cast<unsigned long long>(t.received), counts_.topics().size(),
                      static_cast<unsigned long long>(t.lost), static_cast<double>(recording_->bytes()) / 1e6,
                      recording_->files().size());
        progress.draw(now, b);
      }
    }
    progress.finish();
    // Drain what is already here before closing, for at most 0.5 s: while the robot runs a
    // round always finds new samples, and an unbounded drain never let the recorder stop
    // (--duration or SIGINT) before the traffic did.
    const std::int64_t drain_end = wall_time_ns() + 500'000'000;
    while (error_.empty() && wall_time_ns() < drain_end && loop_.spin_once(std::chrono::milliseconds(0)) > 0) {
    }
    if (!error_.empty()) {
      std::fprintf(stderr, "dtr-record: error: %s\n", error_.c_str());
      return 1;
    }
    return 0;
  }

  void deactivate() noexcept override {
    if (recording_) {
      if (!recording_->close()) std::fprintf(stderr, "dtr-record: error: %s\n", recording_->error().c_str());
      std::uint64_t dds_lost = 0;
      for (const auto& s : subs_) {
        fdds::SampleLostStatus st;
        s->reader->get_sample_lost_status(st);
        dds_lost += static_cast<std::uint64_t>(st.total_count);
      }
      const TopicCounts t = counts_.total();
      std::string files;
      for (const auto& f : recording_->files()) files += (files.empty() ? "" : ", ") + f;
      // One summary line on stderr; per-topic lines at info level.
      for (const auto& [topic, c] : counts_.topics()) {
        spdlog::info("{}: {} samples, {} lost (sequence gaps), {} writer restarts", topic, c.received, c.lost, c.restarts);
      }
      std::fprintf(stderr, "dtr-record: %s: %llu samples on %zu topic(s), %llu lost (sequence gaps), %llu lost (DDS), %.3f MB\n",
                   files.c_str(), static_cast<unsigned long long>(t.received), counts_.topics().size(),
                   static_cast<unsigned long long>(t.lost), static_cast<unsigned long long>(dds_lost),
                   static_cast<double>(recording_->bytes()) / 1e6);
    }
    if (health_writer_) publish_health(wall_time_ns(), msg::LC_FINALIZED);
  }

 private:
  struct Sub {
    std::string topic;
    const TypeInfo* type;
    mcap::StringMap metadata;
    fdds::DataReader* reader;
    ChannelSpec channel;  // built once: the schema text is not copied per sample
    LossCounter::Topic* counts;
  };

  void subscribe(const std::string& topic, const TypeInfo& type, const tools::DiscoveredEndpoint* writer) {
    fdds::DataReaderQos q = tools::tool_reader_qos(*participant_, topic, cfg_.history_depth);
    if (writer != nullptr) {
      // Outside the topic table: request no more than the writer offers.
      q.reliability().kind = writer->qos.reliability == tools::QosSummary::Reliability::reliable
                                 ? fdds::RELIABLE_RELIABILITY_QOS
                                 : fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = writer->qos.durability == tools::QosSummary::Durability::volatile_
                                ? fdds::VOLATILE_DURABILITY_QOS
                                : fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    }
    auto s = std::make_unique<Sub>();
    s->topic = topic;
    s->type = &type;
    // Channel metadata: the topic's QoS as its writers use it (the profile's writer QoS),
    // which dtr-replay re-creates.
    tools::QosSummary qos;
    if (writer != nullptr) {
      qos = writer->qos;
    } else {
      qos = tools::QosSummary::from(participant_->writer_qos(type.topic.profile));
      s->metadata["dds.qos.profile"] = type.topic.profile;
    }
    for (const auto& [k, v] : qos.to_metadata()) s->metadata[k] = v;
    s->metadata["dds.type"] = type.name;
    s->channel = ChannelSpec{topic, type.name, type.schema, s->metadata};
    s->counts = &counts_.topic(topic);
    s->reader = participant_->create_raw_reader(topic, type, q);
    Sub* raw = s.get();
    subs_.push_back(std::move(s));
    subscribed_.insert(topic);
    loop_.add(raw->reader, [this, raw](const tools::RawSample& sample, const fdds::SampleInfo& info) {
      on_sample(*raw, sample, info);
    });
  }

  void discover() {
    for (const auto& e : participant_->discovery().endpoints) {
      if (!e.is_writer || !e.alive || subscribed_.count(e.topic) || !filter_.accepts(e.topic)) continue;
      const TypeInfo* t = TypeRegistry::instance().by_name(e.type);
      if (t == nullptr) {
        if (warned_.insert(e.topic).second) {
          spdlog::warn("{}: type {} is not one of ours; not recorded", e.topic, e.type);
        }
        continue;
      }
      spdlog::info("{}: discovered (type {}), recording it", e.topic, e.type);
      subscribe(e.topic, *t, &e);
    }
  }

  void on_sample(const Sub& s, const tools::RawSample& sample, const fdds::SampleInfo& info) {
    if (!error_.empty()) return;
    const std::uint64_t log = static_cast<std::uint64_t>(wall_time_ns());
    std::uint64_t pub = to_ns(info.source_timestamp);
    if (pub == 0) pub = log;
    if (scene_ && scene_->is_input(s.topic)) {
      scene_->on_sample(s.topic, sample.bytes.data(), sample.bytes.size(), static_cast<std::int64_t>(log),
                        [this](std::size_t d, std::int64_t t, const std::vector<std::uint8_t>& b) {
                          if (!error_.empty() || !derived_[d].accepted) return;
                          const auto ts = static_cast<std::uint64_t>(t);
                          if (!recording_->add(derived_[d].channel, ts, ts, ++derived_[d].sequence, b.data(), b.size())) {
                            error_ = recording_->error();
                          }
                        });
    }
    tools::SampleHeaderView h;
    const bool has_header = tools::read_sample_header(sample.bytes.data(), sample.bytes.size(), h);
    const TopicCounts& c = counts_.add(*s.counts, has_header ? h.source : std::string_view(),
                                       has_header ? h.seq : 0, sample.bytes.size());
    const std::uint32_t seq = static_cast<std::uint32_t>(c.received);
    if (!recording_->add(s.channel, log, pub, seq, sample.bytes.data(), sample.bytes.size())) {
      error_ = recording_->error();
    }
  }

  // The Foxglove channels the filter accepts (none: no robot model needed).
  void configure_foxglove() {
    model_ = std::make_unique<RobotModel>(RobotModel::load(o_.urdf));
    scene_ = std::make_unique<foxglove::SceneBuilder>(*model_);
    bool any = false;
    for (const auto& d : scene_->channels()) {
      Derived x;
      x.accepted = filter_.accepts(d.topic);
      x.channel = ChannelSpec{d.topic, d.schema.name, d.schema.text, {{"foxglove.derived_from", ""}}};
      for (const auto& in : d.inputs) {
        auto& v = x.channel.metadata["foxglove.derived_from"];
        v += (v.empty() ? "" : ",") + in;
      }
      any = any || x.accepted;
      derived_.push_back(std::move(x));
    }
    if (!any) scene_.reset();
  }

  void publish_health(std::int64_t now, msg::LifecycleState state) noexcept {
    msg::Health h;
    h.header().stamp_ns(now);
    h.header().seq(++health_seq_);
    h.header().source(identity::kRecorder);
    h.component_name(identity::kRecorder);
    h.state(state);
    const TopicCounts t = counts_.total();
    const double dt = last_health_ns_ > 0 ? static_cast<double>(now - last_health_ns_) * 1e-9 : 0.0;
    h.loop_rate_hz(dt > 0 ? static_cast<double>(t.received - last_received_) / dt : 0.0);
    last_health_ns_ = now;
    last_received_ = t.received;
    h.expected_rate_hz(0.0);
    auto add = [&](const char* n, double v) {
      msg::Counter c;
      c.name(n);
      c.value(v);
      h.counters().push_back(c);
    };
    // As HealthReporter's first two (its only writer is this one).
    add("write_block_max_ms", static_cast<double>(write_timing_.max_ns.load()) * 1e-6);
    add("write_block_period_ms", static_cast<double>(write_timing_.take_period()) * 1e-6);
    add("samples", static_cast<double>(t.received));
    add("lost", static_cast<double>(t.lost));
    add("topics", static_cast<double>(counts_.topics().size()));
    add("files", static_cast<double>(recording_ ? recording_->files().size() : 0));
    add("megabytes", recording_ ? static_cast<double>(recording_->bytes()) / 1e6 : 0.0);
    h.last_error(error_.substr(0, 127));
    tools::RawSample raw;
    if (!tools::serialize_payload(h, raw.bytes)) return;
    const std::int64_t t0 = write_clock_ns();
    health_writer_->write(&raw);
    write_timing_.record(write_clock_ns() - t0);
  }

  struct Derived {
    bool accepted = false;
    ChannelSpec channel;
    std::uint32_t sequence = 0;
  };

  Options o_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<foxglove::SceneBuilder> scene_;
  std::vector<Derived> derived_;
  RecordConfig cfg_;
  TopicFilter filter_;
  std::unique_ptr<Recording> recording_;
  std::unique_ptr<tools::ToolParticipant> participant_;
  std::vector<std::unique_ptr<Sub>> subs_;
  std::set<std::string> subscribed_;
  std::set<std::string> warned_;
  tools::RawReadLoop loop_;
  LossCounter counts_;
  fdds::DataWriter* health_writer_ = nullptr;
  WriteTiming write_timing_;
  std::uint64_t health_seq_ = 0;
  std::int64_t last_health_ns_ = 0;
  std::uint64_t last_received_ = 0;
  std::string error_;
};

}  // namespace
}  // namespace dtr::record

int main(int argc, char** argv) {
  using namespace dtr::record;
  CLI::App app{"dtr-record: record DDS topics into MCAP files", "dtr-record"};
  Options o;
  dtr::add_common_options(app, o.common, "record.yaml");
  app.add_option("-o,--output", o.output, "Output file (default dtr-YYYYmmdd-HHMMSS.mcap); split files get _000, _001...");
  app.add_option("--topics", o.topics, "Allow list of topic patterns (globs), comma separated")->delimiter(',');
  app.add_option("--exclude", o.exclude, "Block list of topic patterns (globs), comma separated")->delimiter(',');
  app.add_option("--compression", o.compression, "Chunk compression: none, lz4, zstd (default: config)")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  app.add_option("--split-size", o.split_size_mb, "Start a new file past this many MB (0 = never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--split-duration", o.split_duration_s, "Start a new file past this many seconds (0 = never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration_s, "Stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  o.urdf = dtr::default_config_path("robot.urdf");
  app.add_option("--urdf", o.urdf, "Robot model for the Foxglove frame transforms (dtr/foxglove/tf)")->capture_default_str();
  app.add_option("--attach", o.attach, "Attach a file (e.g. the configuration of the run); repeatable");
  if (const int rc = dtr::parse_command_line(app, argc, argv, o.common); rc >= 0) return rc;
  RecordNode node(std::move(o));
  return dtr::run_component(node);
}
