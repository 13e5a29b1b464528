#pragma once
// The top-level DTR types known at compile time (every type of topics::kAll; a test
// fails when the topic table grows without this registry): type name, the topic it travels on
// (topics.hpp), a factory of its generated PubSubType, its maximum serialized size, its
// flattened IDL (MCAP schema) and a validator of serialized samples (decode + the same
// validate_message() every writer runs). One registry per process.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dtr/common/topics.hpp"
#include "dtr/tools/cdr_decoder.hpp"
#include "dtr/tools/idl_model.hpp"

namespace dtr::tools {

struct TypeInfo {
  std::string name;           // "dtr::msg::Wrench" (DDS type name = IDL fully qualified name)
  std::string short_name;     // "Wrench"
  topics::TopicSpec topic;    // its topic and QoS profile
  std::uint32_t max_size = 0; // serialized, with the encapsulation header
  std::string schema;         // flattened IDL (schema encoding "omgidl")
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> (*make_type)() = nullptr;
  // nullptr when the payload decodes and passes validate_message(), else the problem.
  const char* (*validate)(const std::uint8_t* data, std::size_t size) = nullptr;
};

class TypeRegistry {
 public:
  // Parses the embedded IDL once. Throws IdlError if it does not parse (a build problem).
  static const TypeRegistry& instance();

  const std::vector<TypeInfo>& types() const noexcept { return types_; }
  const TypeInfo* by_name(const std::string& type_name) const noexcept;
  // By topic name (exact) from the topic table.
  const TypeInfo* by_topic(const std::string& topic) const noexcept;
  // By type name or short name ("Wrench").
  const TypeInfo* lookup(const std::string& name) const noexcept;

  const IdlModel& idl() const noexcept { return idl_; }
  const CdrDecoder& decoder() const noexcept { return decoder_; }

 private:
  TypeRegistry();
  IdlModel idl_;
  CdrDecoder decoder_;
  std::vector<TypeInfo> types_;
};

}  // namespace dtr::tools
