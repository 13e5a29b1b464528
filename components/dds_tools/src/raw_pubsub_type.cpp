#include "dtr/tools/raw_pubsub_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace dtr::tools {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const std::string& type_name, std::uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size;
  m_isGetKeyDefined = false;  // our types have no key
  // Plain discovery, like every DTR participant (README: no type information).
  auto_fill_type_information(false);
  auto_fill_type_object(false);
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* s = static_cast<RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<std::uint32_t>(s->bytes.size());
  // Representation identifier: byte 1 = 1 little endian (CDR_LE / CDR2_LE), 0 big endian.
  payload->encapsulation = (s->bytes[1] & 1u) ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }

void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace dtr::tools
