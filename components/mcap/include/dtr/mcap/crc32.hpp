#pragma once
// CRC-32 as MCAP uses it (the zlib / IEEE 802.3 CRC: reflected polynomial 0xEDB88320,
// initial value and final XOR 0xFFFFFFFF), incremental so a writer can checksum a section
// while it streams it.
#include <cstddef>
#include <cstdint>

namespace dtr::mcap {

class Crc32 {
 public:
  void update(const void* data, std::size_t size) noexcept;
  std::uint32_t value() const noexcept { return state_ ^ 0xFFFFFFFFu; }
  void reset() noexcept { state_ = 0xFFFFFFFFu; }
  // As if the `length` bytes whose CRC is `crc` were passed to update() (zlib's
  // crc32_combine): a streamed chunk's body is checksummed apart from its patched header.
  void append(std::uint32_t crc, std::uint64_t length) noexcept;

  // One-shot CRC of a buffer.
  static std::uint32_t of(const void* data, std::size_t size) noexcept;

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

}  // namespace dtr::mcap
