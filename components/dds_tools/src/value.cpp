#include "dtr/tools/value.hpp"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

namespace dtr::tools {

Value Value::boolean(bool v) {
  Value x;
  x.kind_ = Kind::boolean;
  x.b_ = v;
  return x;
}
Value Value::integer(std::int64_t v) {
  Value x;
  x.kind_ = Kind::integer;
  x.i_ = v;
  return x;
}
Value Value::unsigned_integer(std::uint64_t v) {
  Value x;
  x.kind_ = Kind::unsigned_integer;
  x.u_ = v;
  return x;
}
Value Value::real(double v) {
  Value x;
  x.kind_ = Kind::real;
  x.d_ = v;
  return x;
}
Value Value::string(std::string v) {
  Value x;
  x.kind_ = Kind::string;
  x.s_ = std::move(v);
  return x;
}
Value Value::array() {
  Value x;
  x.kind_ = Kind::array;
  return x;
}
Value Value::object() {
  Value x;
  x.kind_ = Kind::object;
  return x;
}

std::int64_t Value::as_int() const noexcept {
  switch (kind_) {
    case Kind::integer: return i_;
    case Kind::unsigned_integer: return static_cast<std::int64_t>(u_);
    case Kind::real: return static_cast<std::int64_t>(d_);
    case Kind::boolean: return b_ ? 1 : 0;
    default: return 0;
  }
}
std::uint64_t Value::as_uint() const noexcept {
  switch (kind_) {
    case Kind::integer: return static_cast<std::uint64_t>(i_);
    case Kind::unsigned_integer: return u_;
    case Kind::real: return static_cast<std::uint64_t>(d_);
    case Kind::boolean: return b_ ? 1 : 0;
    default: return 0;
  }
}
double Value::as_double() const noexcept {
  switch (kind_) {
    case Kind::integer: return static_cast<double>(i_);
    case Kind::unsigned_integer: return static_cast<double>(u_);
    case Kind::real: return d_;
    case Kind::boolean: return b_ ? 1.0 : 0.0;
    default: return 0.0;
  }
}

Value& Value::push(Value v) {
  items_.push_back(std::move(v));
  return items_.back();
}

Value& Value::set(std::string name, Value v) {
  for (auto& f : fields_) {
    if (f.first == name) {
      f.second = std::move(v);
      return f.second;
    }
  }
  fields_.emplace_back(std::move(name), std::move(v));
  return fields_.back().second;
}

const Value* Value::get(std::string_view name) const noexcept {
  for (const auto& f : fields_) {
    if (f.first == name) return &f.second;
  }
  return nullptr;
}

const Value* Value::find(std::string_view path) const noexcept {
  const Value* v = this;
  std::size_t i = 0;
  while (i < path.size() && v != nullptr) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos || v->kind_ != Kind::array) return nullptr;
      std::size_t index = 0;
      const auto r = std::from_chars(path.data() + i + 1, path.data() + close, index);
      if (r.ec != std::errc() || r.ptr != path.data() + close || index >= v->items_.size()) {
        return nullptr;
      }
      v = &v->items_[index];
      i = close + 1;
      continue;
    }
    std::size_t end = path.find_first_of(".[", i);
    if (end == std::string_view::npos) end = path.size();
    if (v->kind_ != Kind::object) return nullptr;
    v = v->get(path.substr(i, end - i));
    i = end;
  }
  return v;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  return s;
}

void append_json_string(std::string& out, std::string_view s) {
  // nlohmann's serializer: every escape JSON needs, and bytes that are not UTF-8 (a DDS
  // string carries any octets) become U+FFFD instead of an invalid line.
  out += nlohmann::json(std::string(s)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void Value::append_json(std::string& out) const {
  switch (kind_) {
    case Kind::null: out += "null"; break;
    case Kind::boolean: out += b_ ? "true" : "false"; break;
    case Kind::integer: out += std::to_string(i_); break;
    case Kind::unsigned_integer: out += std::to_string(u_); break;
    case Kind::real:
      if (std::isfinite(d_)) {
        std::string s = format_double(d_);
        out += s;
      } else {
        out += "null";
      }
      break;
    case Kind::string: append_json_string(out, s_); break;
    case Kind::array: {
      out.push_back('[');
      bool first = true;
      for (const Value& v : items_) {
        if (!first) out.push_back(',');
        first = false;
        v.append_json(out);
      }
      out.push_back(']');
      break;
    }
    case Kind::object: {
      out.push_back('{');
      bool first = true;
      for (const auto& [k, v] : fields_) {
        if (!first) out.push_back(',');
        first = false;
        append_json_string(out, k);
        out.push_back(':');
        v.append_json(out);
      }
      out.push_back('}');
      break;
    }
  }
}

std::string Value::to_json() const {
  std::string out;
  append_json(out);
  return out;
}

std::string Value::scalar_text() const {
  switch (kind_) {
    case Kind::string: return s_;
    case Kind::real: return format_double(d_);
    default: return to_json();
  }
}

namespace {
bool scalar_array(const std::vector<Value>& items) {
  for (const Value& v : items) {
    if (v.kind() == Value::Kind::array || v.kind() == Value::Kind::object) return false;
  }
  return true;
}
}  // namespace

void Value::append_text(std::string& out, int indent, bool in_list) const {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  if (kind_ == Kind::object) {
    bool first = true;
    for (const auto& [k, v] : fields_) {
      if (!(first && in_list)) out += pad;
      first = false;
      out += k;
      out += ':';
      if (v.kind_ == Kind::object && !v.fields_.empty()) {
        out += '\n';
        v.append_text(out, indent + 1, false);
      } else if (v.kind_ == Kind::array && !scalar_array(v.items_)) {
        out += '\n';
        v.append_text(out, indent + 1, false);
      } else {
        out += ' ';
        v.append_text(out, 0, false);
        out += '\n';
      }
    }
    return;
  }
  if (kind_ == Kind::array) {
    if (scalar_array(items_)) {
      out += '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += ", ";
        out += items_[i].kind_ == Kind::string ? items_[i].to_json() : items_[i].scalar_text();
      }
      out += ']';
      return;
    }
    for (const Value& v : items_) {
      out += pad;
      out += "- ";
      if (v.kind_ == Kind::object) {
        v.append_text(out, indent + 1, true);
      } else {
        v.append_text(out, indent + 1, false);
        out += '\n';
      }
    }
    return;
  }
  out += kind_ == Kind::string ? to_json() : scalar_text();
}

std::string Value::to_text() const {
  std::string out;
  append_text(out, 0, false);
  return out;
}

bool Value::operator==(const Value& o) const noexcept {
  if (kind_ != o.kind_) return false;
  switch (kind_) {
    case Kind::null: return true;
    case Kind::boolean: return b_ == o.b_;
    case Kind::integer: return i_ == o.i_;
    case Kind::unsigned_integer: return u_ == o.u_;
    case Kind::real: return d_ == o.d_ || (std::isnan(d_) && std::isnan(o.d_));
    case Kind::string: return s_ == o.s_;
    case Kind::array: return items_ == o.items_;
    case Kind::object: return fields_ == o.fields_;
  }
  return false;
}

}  // namespace dtr::tools
