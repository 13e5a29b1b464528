#pragma once
// A decoded sample as a tree: structs are objects (fields in IDL order), arrays and
// sequences are arrays, numbers keep their IDL kind (signed, unsigned, floating). Printed
// as one-line JSON (the monitor's --json, the IDL field names) or as indented text.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtr::tools {

class Value {
 public:
  enum class Kind { null, boolean, integer, unsigned_integer, real, string, array, object };

  Value() = default;
  static Value boolean(bool v);
  static Value integer(std::int64_t v);
  static Value unsigned_integer(std::uint64_t v);
  static Value real(double v);
  static Value string(std::string v);
  static Value array();
  static Value object();

  Kind kind() const noexcept { return kind_; }
  bool is_null() const noexcept { return kind_ == Kind::null; }
  bool as_bool() const noexcept { return b_; }
  std::int64_t as_int() const noexcept;    // integer kinds (and real, truncated)
  std::uint64_t as_uint() const noexcept;
  double as_double() const noexcept;       // any number
  const std::string& as_string() const noexcept { return s_; }

  // Arrays.
  std::vector<Value>& items() noexcept { return items_; }
  const std::vector<Value>& items() const noexcept { return items_; }
  Value& push(Value v);
  // Objects.
  std::vector<std::pair<std::string, Value>>& fields() noexcept { return fields_; }
  const std::vector<std::pair<std::string, Value>>& fields() const noexcept { return fields_; }
  Value& set(std::string name, Value v);
  const Value* get(std::string_view name) const noexcept;
  // Path of fields and indexes: "header.stamp_ns", "force[2]", "counters[0].name".
  // nullptr when any step is missing.
  const Value* find(std::string_view path) const noexcept;

  // One-line JSON. Non-finite floating values print as null (JSON has no NaN).
  std::string to_json() const;
  void append_json(std::string& out) const;
  // Indented "name: value" text (YAML-like), numeric arrays on one line.
  std::string to_text() const;
  // Scalars as JSON text without quotes for strings (for messages: `cps = 1.2`).
  std::string scalar_text() const;

  // Exact equality (numbers by kind and value; NaN equals NaN, so a replayed NaN matches
  // the recorded one).
  bool operator==(const Value& o) const noexcept;
  bool operator!=(const Value& o) const noexcept { return !(*this == o); }

 private:
  void append_text(std::string& out, int indent, bool in_list) const;
  Kind kind_ = Kind::null;
  bool b_ = false;
  std::int64_t i_ = 0;
  std::uint64_t u_ = 0;
  double d_ = 0.0;
  std::string s_;
  std::vector<Value> items_;
  std::vector<std::pair<std::string, Value>> fields_;
};

// Shortest text that reads back to the same double ("0.1", "1e-07", "123.675").
std::string format_double(double v);
// JSON string literal with escapes (nlohmann::json; bytes that are not UTF-8 become U+FFFD).
void append_json_string(std::string& out, std::string_view s);

}  // namespace dtr::tools
