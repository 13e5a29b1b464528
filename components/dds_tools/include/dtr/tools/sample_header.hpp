#pragma once
// Reads the SampleHeader (stamp_ns, seq, source) at the start of any of our serialized
// samples without decoding the rest: every top-level type begins with it (idl/dtr.idl).
// XCDR1 layout after the 4-byte encapsulation: int64 at 0, uint64 at 8, string at 16.
#include <cstdint>
#include <cstring>
#include <string_view>

namespace dtr::tools {

struct SampleHeaderView {
  std::int64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::string_view source;
};

// false when the payload is too short or not CDR/XCDR1 (the view is then untouched).
inline bool read_sample_header(const std::uint8_t* data, std::size_t size, SampleHeaderView& out) noexcept {
  if (size < 24 || data[0] != 0 || data[1] > 1) return false;
  const bool little = data[1] == 1;
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      v |= static_cast<std::uint64_t>(data[at + (little ? i : 7 - i)]) << (8 * i);
    }
    return v;
  };
  std::uint32_t len = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    len |= static_cast<std::uint32_t>(data[20 + (little ? i : 3 - i)]) << (8 * i);
  }
  out.stamp_ns = static_cast<std::int64_t>(u64(4));
  out.seq = u64(12);
  if (len > 0 && len <= size - 24) {
    out.source = std::string_view(reinterpret_cast<const char*>(data + 24), len - 1);
  } else {
    out.source = std::string_view();
  }
  return true;
}

}  // namespace dtr::tools
