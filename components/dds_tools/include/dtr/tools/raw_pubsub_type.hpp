#pragma once
// A Fast DDS type that carries a sample as its serialized payload (encapsulation header +
// CDR) without decoding it: the recorder stores what arrived byte for byte, the replayer
// publishes recorded bytes as they were. It registers under the real type's name and
// maximum size, so it matches our typed writers and readers (discovery without type
// information matches by name).
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace dtr::tools {

struct RawSample {
  std::vector<std::uint8_t> bytes;
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawPubSubType(const std::string& type_name, std::uint32_t max_size);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
};

}  // namespace dtr::tools
