#pragma once
// Typed <-> serialized payload (encapsulation header + CDR) through the generated
// PubSubType, exactly as Fast DDS puts it on the wire.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

#include "dtr/common/message_traits.hpp"

namespace dtr::tools {

namespace detail {
// One type support and one payload buffer per type and thread, reused (no allocation per
// sample once the buffer has its size: the regression mode decodes millions of samples).
template <typename T>
struct PayloadCodec {
  typename MessageTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload{type.m_typeSize};
  static PayloadCodec& get() {
    thread_local PayloadCodec codec;
    return codec;
  }
};
}  // namespace detail

template <typename T>
bool serialize_payload(const T& sample, std::vector<std::uint8_t>& out) {
  auto& c = detail::PayloadCodec<T>::get();
  c.payload.length = 0;
  c.payload.pos = 0;
  if (!c.type.serialize(const_cast<T*>(&sample), &c.payload)) return false;
  out.assign(c.payload.data, c.payload.data + c.payload.length);
  return true;
}

// The largest payload deserialize_payload() takes: Fast DDS sizes a payload in 32 bits, and
// no type of ours comes near (a LaserScan is ~9 KiB); a recorded message larger than this is
// refused before any buffer is sized or any byte copied.
inline constexpr std::size_t kMaxPayloadSize = std::size_t{64} << 20;

// False for a payload that is too large (kMaxPayloadSize) or does not decode as T (short,
// a sequence beyond its bound, ...): the Fast DDS type support throws for some of these and
// the exception is turned into false here.
template <typename T>
bool deserialize_payload(const std::uint8_t* data, std::size_t size, T& out) {
  // The size is checked before any narrowing: a size of 2^32 + 10 once became a 10-byte
  // buffer into which the full size was copied.
  if (size > kMaxPayloadSize) return false;
  auto& c = detail::PayloadCodec<T>::get();
  const auto size32 = static_cast<std::uint32_t>(size);
  if (size32 > c.payload.max_size) c.payload.reserve(size32);
  if (size32 > 0) std::memcpy(c.payload.data, data, size32);
  c.payload.length = size32;
  c.payload.pos = 0;
  try {
    return c.type.deserialize(&c.payload, &out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace dtr::tools
