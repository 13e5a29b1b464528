#include "dtr/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>

namespace dtr::mcap {

const char* compression_field(Compression c) noexcept {
  switch (c) {
    case Compression::none: return "";
    case Compression::lz4: return "lz4";
    case Compression::zstd: return "zstd";
  }
  return "";
}

const char* compression_name(Compression c) noexcept {
  return c == Compression::none ? "none" : compression_field(c);
}

std::optional<Compression> parse_compression(std::string_view name) noexcept {
  if (name == "none" || name.empty()) return Compression::none;
  if (name == "lz4") return Compression::lz4;
  if (name == "zstd") return Compression::zstd;
  return std::nullopt;
}

struct Codec::Contexts {
  ZSTD_CCtx* zc = nullptr;
  ZSTD_DCtx* zd = nullptr;
  LZ4F_dctx* ld = nullptr;
  LZ4F_cctx* lc = nullptr;
  Compression stream = Compression::none;  // the frame stream_begin() started
  ~Contexts() {
    if (zc) ZSTD_freeCCtx(zc);
    if (lc) LZ4F_freeCompressionContext(lc);
    if (zd) ZSTD_freeDCtx(zd);
    if (ld) LZ4F_freeDecompressionContext(ld);
  }
};

Codec::Codec() : ctx_(std::make_unique<Contexts>()) {}
Codec::~Codec() = default;

const char* Codec::compress(Compression c, int level, const std::uint8_t* in, std::size_t size,
                            std::vector<std::uint8_t>& out) {
  switch (c) {
    case Compression::none:
      out.assign(in, in + size);
      return nullptr;
    case Compression::zstd: {
      if (!ctx_->zc && !(ctx_->zc = ZSTD_createCCtx())) return "zstd: cannot create a context";
      out.resize(ZSTD_compressBound(size));
      const std::size_t n = ZSTD_compressCCtx(ctx_->zc, out.data(), out.size(), in, size, level);
      if (ZSTD_isError(n)) return ZSTD_getErrorName(n);
      out.resize(n);
      return nullptr;
    }
    case Compression::lz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = size;
      out.resize(LZ4F_compressFrameBound(size, &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in, size, &prefs);
      if (LZ4F_isError(n)) return LZ4F_getErrorName(n);
      out.resize(n);
      return nullptr;
    }
  }
  return "unknown compression";
}

namespace {

// Appends to `out` what one ZSTD_compressStream2 call sequence makes of `in` with `mode`.
const char* zstd_stream(ZSTD_CCtx* zc, const std::uint8_t* in, std::size_t size, ZSTD_EndDirective mode,
                        std::vector<std::uint8_t>& out) {
  const std::size_t base = out.size();
  std::size_t cap = ZSTD_compressBound(size) + 64;
  out.resize(base + cap);
  ZSTD_inBuffer ib{in, size, 0};
  ZSTD_outBuffer ob{out.data() + base, cap, 0};
  for (;;) {
    const std::size_t left = ZSTD_compressStream2(zc, &ob, &ib, mode);
    if (ZSTD_isError(left)) {
      out.resize(base);
      return ZSTD_getErrorName(left);
    }
    if (left == 0 && ib.pos == ib.size) break;
    cap += ZSTD_CStreamOutSize();
    out.resize(base + cap);
    ob.dst = out.data() + base;
    ob.size = cap;
  }
  out.resize(base + ob.pos);
  return nullptr;
}

LZ4F_preferences_t lz4_stream_prefs() {
  LZ4F_preferences_t prefs;
  std::memset(&prefs, 0, sizeof(prefs));
  prefs.autoFlush = 1;  // every update ends in complete blocks (nothing held back)
  prefs.frameInfo.blockMode = LZ4F_blockLinked;  // small blocks refer to the earlier ones
  return prefs;
}

}  // namespace

const char* Codec::stream_begin(Compression c, int level, std::vector<std::uint8_t>& out) {
  ctx_->stream = c;
  switch (c) {
    case Compression::none:
      return "stream_begin: no frame for an uncompressed chunk";
    case Compression::zstd: {
      if (!ctx_->zc && !(ctx_->zc = ZSTD_createCCtx())) return "zstd: cannot create a context";
      ZSTD_CCtx_reset(ctx_->zc, ZSTD_reset_session_and_parameters);
      const std::size_t r = ZSTD_CCtx_setParameter(ctx_->zc, ZSTD_c_compressionLevel, level);
      if (ZSTD_isError(r)) return ZSTD_getErrorName(r);
      return nullptr;  // the frame header comes with the first flush
    }
    case Compression::lz4: {
      if (!ctx_->lc && LZ4F_isError(LZ4F_createCompressionContext(&ctx_->lc, LZ4F_VERSION))) {
        return "lz4: cannot create a context";
      }
      const LZ4F_preferences_t prefs = lz4_stream_prefs();
      const std::size_t base = out.size();
      out.resize(base + LZ4F_HEADER_SIZE_MAX);
      const std::size_t n = LZ4F_compressBegin(ctx_->lc, out.data() + base, LZ4F_HEADER_SIZE_MAX, &prefs);
      if (LZ4F_isError(n)) {
        out.resize(base);
        return LZ4F_getErrorName(n);
      }
      out.resize(base + n);
      return nullptr;
    }
  }
  return "unknown compression";
}

const char* Codec::stream_flush(const std::uint8_t* in, std::size_t size, std::vector<std::uint8_t>& out) {
  if (size == 0) return nullptr;
  switch (ctx_->stream) {
    case Compression::none:
      return "stream_flush: no frame started";
    case Compression::zstd:
      return zstd_stream(ctx_->zc, in, size, ZSTD_e_flush, out);
    case Compression::lz4: {
      const LZ4F_preferences_t prefs = lz4_stream_prefs();
      const std::size_t base = out.size();
      const std::size_t cap = LZ4F_compressBound(size, &prefs);
      out.resize(base + cap);
      const std::size_t n = LZ4F_compressUpdate(ctx_->lc, out.data() + base, cap, in, size, nullptr);
      if (LZ4F_isError(n)) {
        out.resize(base);
        return LZ4F_getErrorName(n);
      }
      out.resize(base + n);
      return nullptr;
    }
  }
  return "unknown compression";
}

const char* Codec::stream_end(const std::uint8_t* in, std::size_t size, std::vector<std::uint8_t>& out) {
  switch (ctx_->stream) {
    case Compression::none:
      return "stream_end: no frame started";
    case Compression::zstd:
      return zstd_stream(ctx_->zc, in, size, ZSTD_e_end, out);
    case Compression::lz4: {
      if (const char* e = stream_flush(in, size, out)) return e;
      const LZ4F_preferences_t prefs = lz4_stream_prefs();
      const std::size_t base = out.size();
      const std::size_t cap = LZ4F_compressBound(0, &prefs);
      out.resize(base + cap);
      const std::size_t n = LZ4F_compressEnd(ctx_->lc, out.data() + base, cap, nullptr);
      if (LZ4F_isError(n)) {
        out.resize(base);
        return LZ4F_getErrorName(n);
      }
      out.resize(base + n);
      return nullptr;
    }
  }
  return "unknown compression";
}

std::string Codec::decompress_prefix(const std::string& field, const std::uint8_t* in, std::size_t size,
                                     std::vector<std::uint8_t>& out, std::uint64_t max_size) {
  out.clear();
  if (field.empty()) {
    const std::size_t n = size < max_size ? size : static_cast<std::size_t>(max_size);
    out.assign(in, in + n);
    return n < size ? "more than the reader's maximum of " + std::to_string(max_size) + " bytes" : "";
  }
  const std::uint64_t bound = max_expansion(field, size);
  const std::size_t limit = static_cast<std::size_t>(bound < max_size ? bound : max_size);
  constexpr std::size_t kStep = 256u * 1024u;
  if (field == "zstd") {
    if (!ctx_->zd && !(ctx_->zd = ZSTD_createDCtx())) return "zstd: cannot create a context";
    ZSTD_DCtx_reset(ctx_->zd, ZSTD_reset_session_only);
    ZSTD_inBuffer ib{in, size, 0};
    std::size_t done = 0;
    while (ib.pos < ib.size) {
      if (out.size() - done < ZSTD_BLOCKSIZE_MAX) {
        if (out.size() >= limit) return "more than the reader's maximum of " + std::to_string(limit) + " bytes";
        out.resize(std::min(limit, out.size() + kStep + ZSTD_BLOCKSIZE_MAX));
      }
      ZSTD_outBuffer ob{out.data(), out.size(), done};
      const std::size_t before = ib.pos;
      const std::size_t r = ZSTD_decompressStream(ctx_->zd, &ob, &ib);
      done = ob.pos;
      if (ZSTD_isError(r)) {
        out.resize(done);
        return std::string("zstd: ") + ZSTD_getErrorName(r);
      }
      if (r == 0) break;  // frame complete
      if (ib.pos == before && ob.pos < ob.size) break;  // needs input it does not have
    }
    out.resize(done);
    return "";
  }
  if (field == "lz4") {
    if (!ctx_->ld && LZ4F_isError(LZ4F_createDecompressionContext(&ctx_->ld, LZ4F_VERSION))) {
      return "lz4: cannot create a context";
    }
    LZ4F_resetDecompressionContext(ctx_->ld);
    std::size_t done = 0;
    std::size_t used = 0;
    while (used < size) {
      if (out.size() - done < 64u * 1024u) {
        if (out.size() >= limit) return "more than the reader's maximum of " + std::to_string(limit) + " bytes";
        out.resize(std::min(limit, out.size() + kStep));
      }
      std::size_t dst = out.size() - done;
      std::size_t src = size - used;
      const std::size_t hint = LZ4F_decompress(ctx_->ld, out.data() + done, &dst, in + used, &src, nullptr);
      if (LZ4F_isError(hint)) {
        out.resize(done);
        return std::string("lz4: ") + LZ4F_getErrorName(hint);
      }
      done += dst;
      used += src;
      if (hint == 0) break;
      if (src == 0 && dst == 0) break;
    }
    out.resize(done);
    return "";
  }
  return "unsupported chunk compression '" + field + "'";
}

std::uint64_t Codec::max_expansion(const std::string& field, std::uint64_t compressed) noexcept {
  constexpr std::uint64_t kBlock = 128u * 1024u;  // zstd's largest block
  if (compressed > (std::uint64_t{1} << 40)) compressed = std::uint64_t{1} << 40;  // no overflow
  if (field.empty()) return compressed;
  if (field == "lz4") return compressed * 255u + 64u;
  if (field == "zstd") return compressed * (kBlock / 4u) + kBlock;
  return 0;
}

std::string Codec::decompress(const std::string& field, const std::uint8_t* in, std::size_t size,
                              std::uint64_t expected, std::vector<std::uint8_t>& out,
                              std::uint64_t max_size) {
  // A corrupt (or hostile) size field must not make us allocate more than the file holds:
  // every check comes before the buffer is sized.
  if (expected > max_size) {
    return "uncompressed size " + std::to_string(expected) + " exceeds the reader's maximum of " +
           std::to_string(max_size) + " bytes";
  }
  if (field.empty()) {
    if (size != expected) {
      return "uncompressed chunk holds " + std::to_string(size) + " bytes, header says " +
             std::to_string(expected);
    }
    out.assign(in, in + size);
    return "";
  }
  if (field != "zstd" && field != "lz4") return "unsupported chunk compression '" + field + "'";
  const std::uint64_t bound = max_expansion(field, size);
  if (expected > bound) {
    return field + ": uncompressed size " + std::to_string(expected) + " is implausible: " +
           std::to_string(size) + " compressed bytes expand to at most " + std::to_string(bound);
  }
  if (field == "zstd") {
    // The sum over the frames (a writer may write several), when they all declare it.
    unsigned long long declared = 0;
    for (std::size_t at = 0; at < size;) {
      const unsigned long long n = ZSTD_getFrameContentSize(in + at, size - at);
      const std::size_t frame = ZSTD_findFrameCompressedSize(in + at, size - at);
      if (n == ZSTD_CONTENTSIZE_ERROR || ZSTD_isError(frame) || frame == 0) {
        return "zstd: not a sequence of zstd frames";
      }
      if (n == ZSTD_CONTENTSIZE_UNKNOWN || declared == ZSTD_CONTENTSIZE_UNKNOWN) {
        declared = ZSTD_CONTENTSIZE_UNKNOWN;
      } else if (n > expected || declared + n > expected) {
        declared = n > expected ? n : declared + n;  // already more than the header says
        break;
      } else {
        declared += n;
      }
      at += frame;
    }
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != expected) {
      return "zstd: the frames declare " + std::to_string(declared) +
             " bytes, the chunk header " + std::to_string(expected);
    }
  }
  out.resize(static_cast<std::size_t>(expected));
  if (field == "zstd") {
    if (!ctx_->zd && !(ctx_->zd = ZSTD_createDCtx())) return "zstd: cannot create a context";
    const std::size_t n = ZSTD_decompressDCtx(ctx_->zd, out.data(), out.size(), in, size);
    if (ZSTD_isError(n)) return std::string("zstd: ") + ZSTD_getErrorName(n);
    if (n != expected) {
      return "zstd: " + std::to_string(n) + " bytes decompressed, header says " +
             std::to_string(expected);
    }
    return "";
  }
  if (field == "lz4") {
    if (!ctx_->ld && LZ4F_isError(LZ4F_createDecompressionContext(&ctx_->ld, LZ4F_VERSION))) {
      return "lz4: cannot create a context";
    }
    LZ4F_resetDecompressionContext(ctx_->ld);
    std::size_t done = 0;
    std::size_t used = 0;
    while (used < size) {
      std::size_t dst = out.size() - done;
      std::size_t src = size - used;
      const std::size_t hint = LZ4F_decompress(ctx_->ld, out.data() + done, &dst, in + used, &src, nullptr);
      if (LZ4F_isError(hint)) return std::string("lz4: ") + LZ4F_getErrorName(hint);
      done += dst;
      used += src;
      if (hint == 0) break;                 // frame complete
      if (src == 0 && dst == 0) return "lz4: truncated frame";
    }
    if (done != expected) {
      return "lz4: " + std::to_string(done) + " bytes decompressed, header says " +
             std::to_string(expected);
    }
    return "";
  }
  return "unsupported chunk compression '" + field + "'";  // not reached (checked above)
}

}  // namespace dtr::mcap
