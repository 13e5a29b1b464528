#include "dtr/common/dds.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <ctime>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "dtr/common/config.hpp"

namespace dtr {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;
namespace fdds = eprosima::fastdds::dds;

std::string default_qos_path() {
  if (const char* env = std::getenv("DTR_QOS_FILE")) {
    if (*env != '\0') return env;
  }
  return default_config_path("qos/loopback.xml");
}

std::int64_t wall_time_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

namespace detail {

// One listener per endpoint keeps the counters the monitor and the health topic show.
class EndpointListener : public fdds::DataWriterListener, public fdds::DataReaderListener {
 public:
  explicit EndpointListener(std::shared_ptr<EndpointCounters> c) : c_(std::move(c)) {}

  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& s) override {
    c_->matched.store(static_cast<std::uint64_t>(s.current_count));
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus&) override {
    c_->deadline_missed.fetch_add(1);
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus&) override {
    c_->incompatible_qos.fetch_add(1);
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    c_->matched.store(static_cast<std::uint64_t>(s.current_count));
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    c_->deadline_missed.fetch_add(1);
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus&) override {
    c_->incompatible_qos.fetch_add(1);
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    c_->lost.store(static_cast<std::uint64_t>(s.total_count));
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (s.not_alive_count_change > 0) c_->liveliness_lost.fetch_add(1);
  }

 private:
  std::shared_ptr<EndpointCounters> c_;
};

}  // namespace detail

namespace {

std::mutex g_xml_mutex;
std::set<std::string> g_loaded_xml;

void load_profiles(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_xml_mutex);
  if (g_loaded_xml.count(path)) return;
  if (!std::ifstream(path)) throw DdsError(path + ": cannot open the QoS profile file");
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(path + ": Fast DDS could not parse the QoS profile file (see its log above)");
  }
  g_loaded_xml.insert(path);
}

bool wait_count(const std::atomic<std::uint64_t>& matched, std::size_t count,
                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched.load() < count) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

std::string security_identity_of(const DdsOptions& o) {
  return o.identity.empty() ? security_identity(o.name) : o.identity;
}

std::string participant_failure(const DdsOptions& o) {
  std::string m = o.qos_file + ": Fast DDS could not create the participant from profile '" +
                  o.participant_profile + "' on domain " + std::to_string(o.domain);
  if (!o.security.empty()) {
    m += " with the security identity '" + security_identity_of(o) + "' of " + o.security +
         " (refused: a certificate not signed by the CA, permissions or governance whose "
         "signature does not verify or whose grant does not name the certificate; Fast DDS "
         "logs the cause above)";
  }
  return m;
}

Participant::Participant(const DdsOptions& options) : options_(options) {
  if (options_.qos_file.empty()) options_.qos_file = default_qos_path();
  if (options_.domain < 0 || options_.domain > 232) {
    throw DdsError("DDS domain " + std::to_string(options_.domain) + " is out of range; allowed: [0, 232]");
  }
  load_profiles(options_.qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no participant profile '" +
                   options_.participant_profile + "'");
  }
  if (!options_.name.empty()) qos.name(options_.name);
  if (!options_.security.empty()) {
    apply_security(qos, options_.security, security_identity_of(options_));
  }
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain), qos);
  if (participant_ == nullptr) throw DdsError(participant_failure(options_));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("Fast DDS could not create a publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

std::string Participant::register_type_support(fdds::TypeSupport type) {
  // Plain discovery for other vendors (SYSTEM.md section 2): no XTypes type information.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  const std::string name = type.get_type_name();
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + name);
  }
  return name;
}

fdds::Topic* Participant::topic_for(const std::string& topic, const std::string& type) {
  auto it = topics_.find(topic);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type) {
      throw DdsError("topic '" + topic + "' already used with type " + it->second->get_type_name() +
                     ", not " + type);
    }
    return it->second;
  }
  fdds::Topic* t = participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic '" + topic + "' of type " + type);
  topics_[topic] = t;
  return t;
}

fdds::DataWriter* Participant::create_writer(const std::string& topic, const std::string& profile,
                                             const std::string& type,
                                             std::shared_ptr<EndpointCounters> counters) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_writer profile '" + profile + "' (topic '" +
                   topic + "')");
  }
  listeners_.push_back(std::make_unique<detail::EndpointListener>(counters));
  fdds::DataWriter* w =
      publisher_->create_datawriter(topic_for(topic, type), qos, listeners_.back().get());
  if (w == nullptr) {
    throw DdsError("cannot create the writer of topic '" + topic + "' with profile '" + profile +
                   "'");
  }
  return w;
}

fdds::DataReader* Participant::create_reader(const std::string& topic, const std::string& profile,
                                             const std::string& type,
                                             std::shared_ptr<EndpointCounters> counters) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_reader profile '" + profile + "' (topic '" +
                   topic + "')");
  }
  listeners_.push_back(std::make_unique<detail::EndpointListener>(counters));
  fdds::DataReader* r =
      subscriber_->create_datareader(topic_for(topic, type), qos, listeners_.back().get());
  if (r == nullptr) {
    throw DdsError("cannot create the reader of topic '" + topic + "' with profile '" + profile +
                   "'");
  }
  return r;
}

bool wait_for_matched(const EndpointCounters& c, std::size_t count,
                      std::chrono::milliseconds timeout) {
  return wait_count(c.matched, count, timeout);
}

ReadLoop::ReadLoop() { waitset_.attach_condition(stop_guard_); }

ReadLoop::~ReadLoop() {
  for (auto& h : handlers_) waitset_.detach_condition(*h.first);
  waitset_.detach_condition(stop_guard_);
}

void ReadLoop::add_condition(fdds::StatusCondition& condition, std::function<void()> handler) {
  condition.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(condition);
  handlers_.emplace_back(&condition, std::move(handler));
}

void ReadLoop::request_stop() noexcept {
  stop_.store(true);
  stop_guard_.set_trigger_value(true);
}

void ReadLoop::run(std::chrono::milliseconds timeout, const std::function<bool()>& keep_running,
                   const std::function<void()>& on_idle) {
  fdds::ConditionSeq active;
  const eprosima::fastrtps::Duration_t wait_time(static_cast<std::int32_t>(timeout.count() / 1000),
                                   static_cast<std::uint32_t>((timeout.count() % 1000) * 1000000));
  while (!stop_.load() && (!keep_running || keep_running())) {
    active.clear();
    waitset_.wait(active, wait_time);
    for (auto& h : handlers_) {
      // Run every handler whose reader may have data; take() is non-blocking, so a
      // spurious call costs one empty take.
      for (auto* c : active) {
        if (c == h.first) {
          h.second();
          break;
        }
      }
    }
    if (on_idle) on_idle();
  }
}

}  // namespace dtr
