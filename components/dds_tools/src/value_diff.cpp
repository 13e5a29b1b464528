#include "dtr/tools/value_diff.hpp"

#include <algorithm>

namespace dtr::tools {
namespace {

std::string brief(const Value& v) {
  std::string s = v.kind() == Value::Kind::string ? v.to_json() : v.kind() == Value::Kind::real ? v.scalar_text() : v.to_json();
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

bool ignored(const std::string& plain, const std::vector<std::string>& ignore) {
  return std::find(ignore.begin(), ignore.end(), plain) != ignore.end();
}

std::optional<ValueDifference> diff(const Value& a, const Value& b, const std::string& path,
                                    const std::string& plain, const std::vector<std::string>& ignore) {
  if (!plain.empty() && ignored(plain, ignore)) return std::nullopt;
  if (a.kind() == Value::Kind::object && b.kind() == Value::Kind::object) {
    for (const auto& [name, va] : a.fields()) {
      const std::string p = path.empty() ? name : path + "." + name;
      const std::string q = plain.empty() ? name : plain + "." + name;
      const Value* vb = b.get(name);
      if (vb == nullptr) {
        if (ignored(q, ignore)) continue;
        return ValueDifference{p, brief(va), "<missing>"};
      }
      if (auto d = diff(va, *vb, p, q, ignore)) return d;
    }
    for (const auto& [name, vb] : b.fields()) {
      if (a.get(name) == nullptr) {
        const std::string q = plain.empty() ? name : plain + "." + name;
        if (ignored(q, ignore)) continue;
        return ValueDifference{path.empty() ? name : path + "." + name, "<missing>", brief(vb)};
      }
    }
    return std::nullopt;
  }
  if (a.kind() == Value::Kind::array && b.kind() == Value::Kind::array) {
    const std::size_t n = std::min(a.items().size(), b.items().size());
    for (std::size_t i = 0; i < n; ++i) {
      if (auto d = diff(a.items()[i], b.items()[i], path + "[" + std::to_string(i) + "]", plain, ignore)) {
        return d;
      }
    }
    if (a.items().size() != b.items().size()) {
      return ValueDifference{path + ".length", std::to_string(a.items().size()),
                             std::to_string(b.items().size())};
    }
    return std::nullopt;
  }
  if (a != b) return ValueDifference{path, brief(a), brief(b)};
  return std::nullopt;
}

}  // namespace

std::optional<ValueDifference> first_difference(const Value& left, const Value& right,
                                                const std::vector<std::string>& ignore) {
  return diff(left, right, "", "", ignore);
}

}  // namespace dtr::tools
