#pragma once
// The DDS participant of the tools (monitor, recorder, replayer): created from the same
// XML profile as every component, with a discovery listener installed at creation so no
// participant or endpoint announced before the first wait is missed, and raw (serialized
// payload) readers and writers for any of our types. Types are registered without type
// information, like dtr::Participant does.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dtr/common/dds.hpp"
#include "dtr/tools/qos_summary.hpp"
#include "dtr/tools/type_registry.hpp"

namespace dtr::tools {

struct DiscoveredParticipant {
  std::string guid_prefix;  // "01.0f.a3.5c.…"
  std::string name;
  std::string host;         // fastdds.physical_data.* properties when announced
  std::string user;
  std::string process;      // (empty when the participant does not announce them)
  bool alive = true;
  bool self = false;
};

struct DiscoveredEndpoint {
  std::string guid;
  std::string participant;  // guid prefix
  bool is_writer = true;
  std::string topic;
  std::string type;
  QosSummary qos;
  bool alive = true;
};

struct DiscoverySnapshot {
  std::vector<DiscoveredParticipant> participants;
  std::vector<DiscoveredEndpoint> endpoints;
};

class ToolParticipant {
 public:
  // Throws DdsError (profile file, profile name, domain).
  explicit ToolParticipant(const DdsOptions& options);
  ~ToolParticipant();
  ToolParticipant(const ToolParticipant&) = delete;
  ToolParticipant& operator=(const ToolParticipant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* raw() const noexcept { return participant_; }
  const DdsOptions& options() const noexcept { return options_; }

  // QoS of a data_reader / data_writer profile of the XML file. Throws DdsError.
  eprosima::fastdds::dds::DataReaderQos reader_qos(const std::string& profile) const;
  eprosima::fastdds::dds::DataWriterQos writer_qos(const std::string& profile) const;

  // Raw endpoints on `topic` for `type`. Throws DdsError.
  eprosima::fastdds::dds::DataReader* create_raw_reader(
      const std::string& topic, const TypeInfo& type, const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr);
  eprosima::fastdds::dds::DataWriter* create_raw_writer(
      const std::string& topic, const TypeInfo& type, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr);

  // Everything discovered so far (remote participants and endpoints, and ours).
  DiscoverySnapshot discovery() const;
  std::string guid_prefix() const;

 private:
  class Listener;
  eprosima::fastdds::dds::Topic* topic_for(const std::string& topic, const TypeInfo& type);

  DdsOptions options_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace dtr::tools
