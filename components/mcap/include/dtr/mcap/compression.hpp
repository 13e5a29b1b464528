#pragma once
// Chunk compression of MCAP: "" (none), "lz4" (LZ4 frame format) and "zstd" (Zstandard
// frame). A Codec keeps its compression contexts between chunks.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dtr::mcap {

enum class Compression { none, lz4, zstd };

// The string written in Chunk.compression: "", "lz4", "zstd".
const char* compression_field(Compression c) noexcept;
// Command-line / YAML names: "none", "lz4", "zstd".
const char* compression_name(Compression c) noexcept;
std::optional<Compression> parse_compression(std::string_view name) noexcept;

class Codec {
 public:
  Codec();
  ~Codec();
  Codec(const Codec&) = delete;
  Codec& operator=(const Codec&) = delete;

  // Compresses `in` into `out` (replaced). `level`: zstd level (1..19); lz4 ignores it.
  // Returns nullptr or a description of the failure.
  const char* compress(Compression c, int level, const std::uint8_t* in, std::size_t size,
                       std::vector<std::uint8_t>& out);
  // Decompresses a chunk's records given its compression field; `expected` is the
  // uncompressed_size of the chunk. Returns "" on success, else what went wrong. Nothing is
  // allocated before `expected` is found plausible: at most `max_size`, no more than `size`
  // compressed bytes can expand to (max_expansion()), and, for zstd, the size the frame
  // header declares when it declares one.
  std::string decompress(const std::string& field, const std::uint8_t* in, std::size_t size,
                         std::uint64_t expected, std::vector<std::uint8_t>& out,
                         std::uint64_t max_size = std::uint64_t{2} << 30);
  // The most `compressed` bytes of `field` can decompress to (a bound, not an estimate):
  // lz4 writes at most 255 bytes of a match length per byte; a zstd block of 3 header bytes
  // and one RLE byte expands to at most 128 KiB (a generous 1/4 of that per byte, plus one
  // block). Unknown compression: 0.
  static std::uint64_t max_expansion(const std::string& field, std::uint64_t compressed) noexcept;

  // Streaming compression of one chunk whose records go into the file as they arrive
  // (McapWriter::commit): stream_begin() starts a frame, stream_flush() appends to `out`
  // every byte needed to decompress all input so far (zstd ZSTD_e_flush, lz4 autoFlush),
  // stream_end() the frame's end. What the three append is one frame of `c`, as compress()
  // would write (without the content size, unknown when the frame starts). Not for none.
  const char* stream_begin(Compression c, int level, std::vector<std::uint8_t>& out);
  const char* stream_flush(const std::uint8_t* in, std::size_t size, std::vector<std::uint8_t>& out);
  const char* stream_end(const std::uint8_t* in, std::size_t size, std::vector<std::uint8_t>& out);
  // Recovery of a frame cut short (the chunk a killed writer had open): every byte its
  // complete blocks hold, at most `max_size`. Returns "" or what went wrong (`out` then
  // holds what was decoded before the damage).
  std::string decompress_prefix(const std::string& field, const std::uint8_t* in, std::size_t size,
                                std::vector<std::uint8_t>& out, std::uint64_t max_size);

 private:
  struct Contexts;
  std::unique_ptr<Contexts> ctx_;
};

}  // namespace dtr::mcap
