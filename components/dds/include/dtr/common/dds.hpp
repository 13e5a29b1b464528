#pragma once
// DDS shell shared by every executable: a participant from a named XML profile, typed
// writers and readers by topic name and profile name, and a wait-set read loop.
// Construction throws DdsError (set-up); write/take never throw (control loops).
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dtr/common/message_traits.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/common/security.hpp"
#include "dtr/common/topics.hpp"

namespace dtr {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DdsOptions {
  int domain = 0;
  std::string qos_file;                          // Fast DDS XML; empty = default loopback
  std::string participant_profile = "dtr_participant";
  std::string name;                              // participant name (component)
  // DDS Security (docs/security.md): the folder made by scripts/make-pki.sh; empty = off.
  // The participant's identity is DIR/<identity>/, identity = security_identity(name)
  // unless `identity` names it.
  std::string security;
  std::string identity;
};

// The security identity of a participant: options.identity, else security_identity(name).
std::string security_identity_of(const DdsOptions& options);
// The DdsError text when Fast DDS returns no participant (names the identity when secured).
std::string participant_failure(const DdsOptions& options);

// Default QoS file: $DTR_QOS_FILE, else config/qos/loopback.xml.
std::string default_qos_path();

// Time stamps carried in headers: CLOCK_REALTIME in ns (comparable across boards that
// share a time base).
std::int64_t wall_time_ns() noexcept;

// Counters of one endpoint, readable from any thread.
struct EndpointCounters {
  std::atomic<std::uint64_t> samples{0};
  std::atomic<std::uint64_t> rejected{0};         // failed validate_message()
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> lost{0};             // reader: samples lost (sequence gaps)
  std::atomic<std::uint64_t> matched{0};          // current matched peers
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> liveliness_lost{0};  // reader: a writer lost liveliness
  std::atomic<std::int64_t> write_max_ns{0};      // writer: longest DataWriter::write()
};

// How long DataWriter::write() blocked (CLOCK_MONOTONIC around the call), the longest since
// start and since the last take_period(), over every writer of a participant. A blocked
// socket send or a reliable writer waiting for acknowledgements stalls the calling loop:
// SYSTEM.md section 5, docs/deploy.md. record() is lock-free, noexcept, allocation-free.
struct WriteTiming {
  std::atomic<std::int64_t> max_ns{0};
  std::atomic<std::int64_t> period_max_ns{0};
  // Raises `a` to `ns` if larger (one relaxed load when not).
  static void raise(std::atomic<std::int64_t>& a, std::int64_t ns) noexcept {
    std::int64_t cur = a.load(std::memory_order_relaxed);
    while (ns > cur && !a.compare_exchange_weak(cur, ns, std::memory_order_relaxed)) {
    }
  }
  void record(std::int64_t ns) noexcept {
    raise(max_ns, ns);
    raise(period_max_ns, ns);
  }
  // The longest since the previous call, and a new period starts.
  std::int64_t take_period() noexcept { return period_max_ns.exchange(0, std::memory_order_relaxed); }
};

// CLOCK_MONOTONIC in ns (vDSO: no system call).
inline std::int64_t write_clock_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

namespace detail {
class EndpointListener;
}

// Blocks until `count` peers matched or the timeout passes (set-up and tests only).
bool wait_for_matched(const EndpointCounters& c, std::size_t count,
                      std::chrono::milliseconds timeout);

class Participant;

template <typename T>
class Writer {
 public:
  Writer() = default;
  // Validates, stamps header.seq (and header.source), writes. Returns the problem (a
  // static string) or nullptr on success. Never throws, never allocates for bounded types.
  // header.seq counts the samples that passed validation, so a gap at a reader is a sample
  // lost on the way, not one this writer refused.
  const char* write(T& sample) noexcept {
    if (writer_ == nullptr) return "writer not created";
    sample.header().seq(seq_ + 1);
    if (sample.header().source().size() == 0) sample.header().source(source_);
    if (const char* e = validate_message(sample)) {
      counters_->rejected.fetch_add(1, std::memory_order_relaxed);
      return e;
    }
    ++seq_;
    const std::int64_t t0 = write_clock_ns();
    const bool ok = writer_->write(&sample);
    const std::int64_t dt = write_clock_ns() - t0;
    WriteTiming::raise(counters_->write_max_ns, dt);
    if (timing_) timing_->record(dt);
    if (!ok) return "DataWriter::write failed";
    counters_->samples.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  std::size_t matched() const noexcept {
    return static_cast<std::size_t>(counters_ ? counters_->matched.load() : 0);
  }
  bool wait_for_readers(std::size_t count, std::chrono::milliseconds timeout) const {
    return counters_ && wait_for_matched(*counters_, count, timeout);
  }
  const EndpointCounters& counters() const { return *counters_; }
  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

 private:
  friend class Participant;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::shared_ptr<EndpointCounters> counters_;
  std::shared_ptr<WriteTiming> timing_;   // the participant's
  std::uint64_t seq_ = 0;
  std::string source_;
};

template <typename T>
class Reader {
 public:
  Reader() = default;
  // Takes one valid sample into `out`; false when nothing (valid) is available. Invalid
  // samples are counted in counters().rejected and dropped.
  bool take(T& out) noexcept {
    if (reader_ == nullptr) return false;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (validate_message(out) != nullptr) {
        counters_->rejected.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      counters_->samples.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  // Drains the reader keeping the newest valid sample; returns how many were taken.
  std::size_t take_latest(T& out) noexcept {
    std::size_t n = 0;
    while (take(scratch_)) {
      out = scratch_;
      ++n;
    }
    return n;
  }
  std::size_t matched() const noexcept {
    return static_cast<std::size_t>(counters_ ? counters_->matched.load() : 0);
  }
  bool wait_for_writers(std::size_t count, std::chrono::milliseconds timeout) const {
    return counters_ && wait_for_matched(*counters_, count, timeout);
  }
  const EndpointCounters& counters() const { return *counters_; }
  eprosima::fastdds::dds::DataReader* raw() const { return reader_; }
  // For ReadLoop: triggers on DATA_AVAILABLE.
  eprosima::fastdds::dds::StatusCondition& condition() const {
    return reader_->get_statuscondition();
  }

 private:
  friend class Participant;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::shared_ptr<EndpointCounters> counters_;
  T scratch_{};
};

class Participant {
 public:
  // Loads the XML profiles (once per process and file) and creates the participant from
  // the named profile. Throws DdsError naming the file or the profile.
  explicit Participant(const DdsOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <typename T>
  Writer<T> make_writer(const topics::TopicSpec& spec) {
    return make_writer<T>(spec.name, spec.profile);
  }
  template <typename T>
  Writer<T> make_writer(const std::string& topic, const std::string& profile) {
    Writer<T> w;
    w.counters_ = std::make_shared<EndpointCounters>();
    w.writer_ = create_writer(topic, profile, register_type<T>(), w.counters_);
    w.source_ = options_.name.substr(0, 31);
    w.timing_ = write_timing_;
    return w;
  }
  template <typename T>
  Reader<T> make_reader(const topics::TopicSpec& spec) {
    return make_reader<T>(spec.name, spec.profile);
  }
  template <typename T>
  Reader<T> make_reader(const std::string& topic, const std::string& profile) {
    Reader<T> r;
    r.counters_ = std::make_shared<EndpointCounters>();
    r.reader_ = create_reader(topic, profile, register_type<T>(), r.counters_);
    return r;
  }

  eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }
  const DdsOptions& options() const { return options_; }
  // The write() durations of every Writer made here (HealthReporter reports them).
  const std::shared_ptr<WriteTiming>& write_timing() const noexcept { return write_timing_; }

 private:
  template <typename T>
  std::string register_type() {
    eprosima::fastdds::dds::TypeSupport type(new typename MessageTraits<T>::PubSubType());
    return register_type_support(type);
  }
  std::string register_type_support(eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::Topic* topic_for(const std::string& topic, const std::string& type);
  eprosima::fastdds::dds::DataWriter* create_writer(const std::string& topic,
                                                    const std::string& profile,
                                                    const std::string& type,
                                                    std::shared_ptr<EndpointCounters> counters);
  eprosima::fastdds::dds::DataReader* create_reader(const std::string& topic,
                                                    const std::string& profile,
                                                    const std::string& type,
                                                    std::shared_ptr<EndpointCounters> counters);

  DdsOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<std::unique_ptr<detail::EndpointListener>> listeners_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::shared_ptr<WriteTiming> write_timing_ = std::make_shared<WriteTiming>();
};

// A wait-set loop: handlers run on the caller's thread when their reader has data, or
// on timeout. Stop with request_stop() from any thread (or a signal via StopFlag).
class ReadLoop {
 public:
  ReadLoop();
  ~ReadLoop();
  template <typename T>
  void on_data(Reader<T>& reader, std::function<void()> handler) {
    add_condition(reader.condition(), std::move(handler));
  }
  // Runs until stop is requested or `keep_running()` returns false; `on_idle` runs after
  // every wake-up (data or timeout), with the wake-up period at most `timeout`.
  void run(std::chrono::milliseconds timeout, const std::function<bool()>& keep_running,
           const std::function<void()>& on_idle = {});
  void request_stop() noexcept;

 private:
  void add_condition(eprosima::fastdds::dds::StatusCondition& condition,
                     std::function<void()> handler);
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_guard_;
  std::vector<std::pair<eprosima::fastdds::dds::Condition*, std::function<void()>>> handlers_;
  std::atomic<bool> stop_{false};
};

}  // namespace dtr
