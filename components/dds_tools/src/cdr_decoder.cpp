#include "dtr/tools/cdr_decoder.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

namespace dtr::tools {
namespace {

struct DecodeError {
  std::string what;
};

class Reader {
 public:
  Reader(const IdlModel& m, const std::uint8_t* d, std::size_t n) : m_(m), d_(d), n_(n) {}

  void header() {
    if (n_ < 4) fail("payload of " + std::to_string(n_) + " bytes has no encapsulation header");
    const unsigned id = (static_cast<unsigned>(d_[0]) << 8) | d_[1];
    switch (id) {
      case 0x0000: little_ = false; max_align_ = 8; break;
      case 0x0001: little_ = true; max_align_ = 8; break;
      case 0x0006: little_ = false; max_align_ = 4; break;
      case 0x0007: little_ = true; max_align_ = 4; break;
      default: {
        char b[64];
        std::snprintf(b, sizeof b, "unsupported encapsulation 0x%04x (only CDR / plain XCDR2)", id);
        fail(b);
      }
    }
    pos_ = 4;
  }

  Value structure(const IdlDecl& d) {
    if (++depth_ > kMaxDepth) fail("types nested deeper than " + std::to_string(kMaxDepth) + " levels");
    Value v = Value::object();
    v.fields().reserve(d.members.size());
    for (const IdlMember& mem : d.members) {
      path_.push_back(mem.name);
      std::vector<std::uint32_t> dims = mem.dims;
      const IdlTypeRef t = m_.resolve(mem.type, dims);
      v.fields().emplace_back(mem.name, array(t, dims, 0));
      path_.pop_back();
    }
    --depth_;
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::string p;
    for (const auto& s : path_) {
      if (!s.empty() && s[0] == '[') {
        p += s;
      } else {
        p += (p.empty() ? "" : ".") + s;
      }
    }
    throw DecodeError{(p.empty() ? std::string() : "field '" + p + "' ") + "at byte " +
                      std::to_string(pos_) + ": " + what};
  }
  void align(std::size_t size) {
    const std::size_t a = size < max_align_ ? size : max_align_;
    const std::size_t rel = pos_ - 4;
    pos_ = 4 + (rel + a - 1) / a * a;
  }
  const std::uint8_t* take(std::size_t size) {
    if (pos_ > n_ || n_ - pos_ < size) fail("payload ends (need " + std::to_string(size) + " more bytes)");
    const std::uint8_t* p = d_ + pos_;
    pos_ += size;
    return p;
  }
  std::uint64_t uint(std::size_t size) {
    align(size);
    const std::uint8_t* p = take(size);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t k = little_ ? i : size - 1 - i;
      v |= static_cast<std::uint64_t>(p[k]) << (8 * i);
    }
    return v;
  }
  std::int64_t sint(std::size_t size) {
    const std::uint64_t u = uint(size);
    const unsigned shift = static_cast<unsigned>(64 - 8 * size);
    return static_cast<std::int64_t>(u << shift) >> shift;
  }

  Value array(const IdlTypeRef& t, const std::vector<std::uint32_t>& dims, std::size_t level) {
    if (level == dims.size()) return element(t);
    Value v = Value::array();
    // Reserve no more than the payload could fill (an array of a type that takes no bytes,
    // e.g. an empty struct, is bounded by the element budget in element()).
    v.items().reserve(std::min<std::size_t>(dims[level], n_ - std::min(pos_, n_) + 1));
    for (std::uint32_t i = 0; i < dims[level]; ++i) {
      path_.push_back("[" + std::to_string(i) + "]");
      v.items().push_back(array(t, dims, level + 1));
      path_.pop_back();
    }
    return v;
  }

  Value element(const IdlTypeRef& t) {
    // Every value but an empty struct takes at least a byte: more values than bytes (plus
    // some) means the types, not the payload, are unbounded.
    if (++elements_ > 8 * n_ + 4096) fail("more values than a payload of " + std::to_string(n_) + " bytes holds");
    switch (t.kind) {
      case IdlTypeRef::Kind::primitive: return primitive(t);
      case IdlTypeRef::Kind::sequence: {
        const std::uint32_t count = static_cast<std::uint32_t>(uint(4));
        if (t.bound != 0 && count > t.bound) {
          fail("sequence of " + std::to_string(count) + " exceeds its bound " + std::to_string(t.bound));
        }
        if (count > n_ - pos_ + 1) fail("sequence of " + std::to_string(count) + " longer than the payload");
        std::vector<std::uint32_t> dims;
        const IdlTypeRef e = m_.resolve(*t.element, dims);
        Value v = Value::array();
        v.items().reserve(count);
        for (std::uint32_t i = 0; i < count; ++i) {
          path_.push_back("[" + std::to_string(i) + "]");
          v.items().push_back(array(e, dims, 0));
          path_.pop_back();
        }
        return v;
      }
      case IdlTypeRef::Kind::named: {
        const IdlDecl* d = m_.find(t.name);
        if (d == nullptr) fail("unknown type " + t.name);
        if (d->kind == IdlDecl::Kind::structure) return structure(*d);
        if (d->kind == IdlDecl::Kind::enumeration) {
          const std::uint64_t e = uint(4);
          if (e < d->enumerators.size()) return Value::string(d->enumerators[e]);
          fail("enumerator " + std::to_string(e) + " out of range");
        }
        fail("cannot decode " + t.name);
      }
    }
    fail("bad type");
  }

  Value primitive(const IdlTypeRef& t) {
    switch (t.primitive) {
      case Primitive::boolean: {
        const std::uint8_t b = *take(1);
        if (b > 1) fail("boolean byte " + std::to_string(b));
        return Value::boolean(b != 0);
      }
      case Primitive::octet:
      case Primitive::uint8: return Value::unsigned_integer(*take(1));
      case Primitive::int8: return Value::integer(static_cast<std::int8_t>(*take(1)));
      case Primitive::char8: return Value::string(std::string(1, static_cast<char>(*take(1))));
      case Primitive::int16: return Value::integer(sint(2));
      case Primitive::uint16: return Value::unsigned_integer(uint(2));
      case Primitive::int32: return Value::integer(sint(4));
      case Primitive::uint32: return Value::unsigned_integer(uint(4));
      case Primitive::int64: return Value::integer(sint(8));
      case Primitive::uint64: return Value::unsigned_integer(uint(8));
      case Primitive::float32: {
        const std::uint32_t u = static_cast<std::uint32_t>(uint(4));
        float f;
        std::memcpy(&f, &u, 4);
        return Value::real(static_cast<double>(f));
      }
      case Primitive::float64: {
        const std::uint64_t u = uint(8);
        double f;
        std::memcpy(&f, &u, 8);
        return Value::real(f);
      }
      case Primitive::string: {
        const std::uint32_t len = static_cast<std::uint32_t>(uint(4));
        if (len == 0) return Value::string("");  // some writers send 0 for ""
        const std::uint8_t* s = take(len);
        if (s[len - 1] != 0) fail("string is not NUL-terminated");
        if (t.bound != 0 && len - 1 > t.bound) {
          fail("string of " + std::to_string(len - 1) + " characters exceeds its bound " +
               std::to_string(t.bound));
        }
        return Value::string(std::string(reinterpret_cast<const char*>(s), len - 1));
      }
    }
    fail("bad primitive");
  }

  const IdlModel& m_;
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool little_ = true;
  std::size_t max_align_ = 8;
  std::vector<std::string> path_;
  static constexpr int kMaxDepth = 64;
  int depth_ = 0;
  std::size_t elements_ = 0;
};

}  // namespace

std::string CdrDecoder::decode(const std::string& type, const std::uint8_t* data, std::size_t size,
                               Value& out) const {
  const IdlDecl* d = model_.find(type);
  if (d == nullptr || d->kind != IdlDecl::Kind::structure) return "unknown struct type '" + type + "'";
  try {
    Reader r(model_, data, size);
    r.header();
    out = r.structure(*d);
  } catch (const DecodeError& e) {
    return e.what;
  }
  return "";
}

}  // namespace dtr::tools
