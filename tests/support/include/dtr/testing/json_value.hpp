#pragma once
// JSON text read with nlohmann::json (Debian nlohmann-json3-dev) into a tools::Value, so a
// test compares what a tool printed with what it decoded (object members stay in text
// order; integers keep their sign: unsigned when nlohmann reads them so, real with a
// fraction or exponent). Link dtr::testing_json.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "dtr/tools/value.hpp"

namespace dtr::testing {

inline tools::Value to_value(const nlohmann::ordered_json& j) {
  using tools::Value;
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return Value::boolean(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return Value::integer(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return Value::unsigned_integer(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return Value::real(j.get<double>());
    case nlohmann::json::value_t::string: return Value::string(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value a = Value::array();
      for (const auto& e : j) a.push(to_value(e));
      return a;
    }
    case nlohmann::json::value_t::object: {
      Value o = Value::object();
      for (const auto& [k, v] : j.items()) o.set(k, to_value(v));
      return o;
    }
    default: return Value();  // null (and discarded)
  }
}

// False with `error` (nlohmann's message: byte offset and what) on malformed text.
inline bool parse_json(std::string_view text, tools::Value& out, std::string& error) {
  try {
    out = to_value(nlohmann::ordered_json::parse(text));
    return true;
  } catch (const nlohmann::json::parse_error& e) {
    error = e.what();
    return false;
  }
}

}  // namespace dtr::testing
