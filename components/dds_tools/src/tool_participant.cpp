#include "dtr/tools/tool_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "dtr/tools/raw_pubsub_type.hpp"

namespace dtr::tools {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::mutex g_xml_mutex;
std::set<std::string> g_xml_loaded;

void load_xml(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_xml_mutex);
  if (g_xml_loaded.count(path)) return;
  if (!std::ifstream(path)) throw DdsError(path + ": cannot open the QoS profile file");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(path + ": Fast DDS could not parse the QoS profile file (see its log above)");
  }
  g_xml_loaded.insert(path);
}

template <typename T>
std::string text(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

class ToolParticipant::Listener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const auto& d = info.info;
    std::lock_guard<std::mutex> lock(m_);
    DiscoveredParticipant& p = participants_[text(d.m_guid.guidPrefix)];
    p.guid_prefix = text(d.m_guid.guidPrefix);
    p.name = d.m_participantName.to_string();
    for (auto it = d.m_properties.begin(); it != d.m_properties.end(); ++it) {
      const std::string k = it->first();
      if (k == "fastdds.physical_data.host") p.host = it->second();
      if (k == "fastdds.physical_data.user") p.user = it->second();
      if (k == "fastdds.physical_data.process") p.process = it->second();
    }
    // Without the fastdds.physical_data.* properties (other vendors, statistics off) host and
    // process stay empty and print as "?".
    p.alive = info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
              info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT;
    if (!p.alive) {
      for (auto& [g, e] : endpoints_) {
        if (e.participant == p.guid_prefix) e.alive = false;
      }
    }
  }
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    const auto& d = info.info;
    std::lock_guard<std::mutex> lock(m_);
    DiscoveredEndpoint& e = endpoints_[text(d.guid())];
    e.guid = text(d.guid());
    e.participant = text(d.guid().guidPrefix);
    e.is_writer = true;
    e.topic = d.topicName().to_string();
    e.type = d.typeName().to_string();
    e.qos = QosSummary::from(d.m_qos);
    e.alive = info.status != rtps::WriterDiscoveryInfo::REMOVED_WRITER;
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    const auto& d = info.info;
    std::lock_guard<std::mutex> lock(m_);
    DiscoveredEndpoint& e = endpoints_[text(d.guid())];
    e.guid = text(d.guid());
    e.participant = text(d.guid().guidPrefix);
    e.is_writer = false;
    e.topic = d.topicName().to_string();
    e.type = d.typeName().to_string();
    e.qos = QosSummary::from(d.m_qos);
    e.alive = info.status != rtps::ReaderDiscoveryInfo::REMOVED_READER;
  }

  DiscoverySnapshot snapshot() const {
    std::lock_guard<std::mutex> lock(m_);
    DiscoverySnapshot s;
    for (const auto& [g, p] : participants_) s.participants.push_back(p);
    for (const auto& [g, e] : endpoints_) s.endpoints.push_back(e);
    return s;
  }

 private:
  mutable std::mutex m_;
  std::map<std::string, DiscoveredParticipant> participants_;
  std::map<std::string, DiscoveredEndpoint> endpoints_;
};

ToolParticipant::ToolParticipant(const DdsOptions& options)
    : options_(options), listener_(std::make_unique<Listener>()) {
  if (options_.qos_file.empty()) options_.qos_file = default_qos_path();
  if (options_.domain < 0 || options_.domain > 232) {
    throw DdsError("DDS domain " + std::to_string(options_.domain) + " is out of range; allowed: [0, 232]");
  }
  load_xml(options_.qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no participant profile '" + options_.participant_profile + "'");
  }
  if (!options_.name.empty()) qos.name(options_.name);
  if (!options_.security.empty()) apply_security(qos, options_.security, security_identity_of(options_));
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain), qos,
                                             listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) throw DdsError(participant_failure(options_));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("Fast DDS could not create a publisher/subscriber");
  }
}

ToolParticipant::~ToolParticipant() {
  if (participant_ != nullptr) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::DataReaderQos ToolParticipant::reader_qos(const std::string& profile) const {
  fdds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_reader profile '" + profile + "'");
  }
  return q;
}

fdds::DataWriterQos ToolParticipant::writer_qos(const std::string& profile) const {
  fdds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(profile, q) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_writer profile '" + profile + "'");
  }
  return q;
}

fdds::Topic* ToolParticipant::topic_for(const std::string& topic, const TypeInfo& type) {
  auto it = topics_.find(topic);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.name) {
      throw DdsError("topic '" + topic + "' already used with type " + it->second->get_type_name());
    }
    return it->second;
  }
  if (participant_->find_type(type.name).empty()) {
    fdds::TypeSupport ts(new RawPubSubType(type.name, type.max_size));
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type.name);
    }
  }
  fdds::Topic* t = participant_->create_topic(topic, type.name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic '" + topic + "' of type " + type.name);
  topics_[topic] = t;
  return t;
}

fdds::DataReader* ToolParticipant::create_raw_reader(const std::string& topic, const TypeInfo& type,
                                                     const fdds::DataReaderQos& qos,
                                                     fdds::DataReaderListener* listener) {
  fdds::DataReader* r = subscriber_->create_datareader(topic_for(topic, type), qos, listener,
                                                       listener ? fdds::StatusMask::all() : fdds::StatusMask::none());
  if (r == nullptr) throw DdsError("cannot create the reader of topic '" + topic + "'");
  return r;
}

fdds::DataWriter* ToolParticipant::create_raw_writer(const std::string& topic, const TypeInfo& type,
                                                     const fdds::DataWriterQos& qos,
                                                     fdds::DataWriterListener* listener) {
  fdds::DataWriter* w = publisher_->create_datawriter(topic_for(topic, type), qos, listener,
                                                      listener ? fdds::StatusMask::all() : fdds::StatusMask::none());
  if (w == nullptr) throw DdsError("cannot create the writer of topic '" + topic + "'");
  return w;
}

DiscoverySnapshot ToolParticipant::discovery() const {
  DiscoverySnapshot s = listener_->snapshot();
  const std::string self = guid_prefix();
  bool found = false;
  for (auto& p : s.participants) {
    if (p.guid_prefix == self) p.self = found = true;
  }
  if (!found) {
    DiscoveredParticipant p;
    p.guid_prefix = self;
    p.name = options_.name;
    p.self = true;
    s.participants.push_back(p);
  }
  return s;
}

std::string ToolParticipant::guid_prefix() const { return text(participant_->guid().guidPrefix); }

}  // namespace dtr::tools
