// Files written by the recorder's core, opened with the readers Foxglove Studio uses
// (@mcap/core stream + indexed readers with CRC validation, @mcap/support zstd/lz4,
// @foxglove/omgidl-serialization decoding from the schema IDL): every message of every
// type decodes, and to the same values as our own decoder (dtr-monitor's).
#include <gtest/gtest.h>

#include "dtr/record/recording.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/testing/json_value.hpp"
#include "dtr/tools/qos_summary.hpp"
#include "dtr/tools/type_registry.hpp"
#include "node_checker.hpp"
#include "typed_samples.hpp"

namespace dtr::record {
namespace {

using tools::TypeRegistry;
using tools::Value;

constexpr std::uint32_t kPerType = 20;

// Writes kPerType samples of every type; returns our decoding of each, in order.
std::vector<std::pair<std::string, Value>> write_all_types(const std::string& path, mcap::Compression c) {
  RecordingOptions o;
  o.output = path;
  o.writer.compression = c;
  o.writer.chunk_size = 16384;
  o.attachments.push_back({"record.yaml", "application/yaml", "compression: zstd\n"});
  Recording rec(o);
  rec.open(1);
  const auto& reg = TypeRegistry::instance();
  std::vector<std::pair<std::string, Value>> expected;
  std::uint64_t t = 1700000000000000000ull;
  for (std::uint32_t i = 1; i <= kPerType; ++i) {
    testing::for_each_type([&](auto tag, const topics::TopicSpec& spec) {
      typename decltype(tag)::type m;
      testing::fill(m, i);
      m.header().seq(i);
      m.header().source("test");
      std::vector<std::uint8_t> bytes;
      ASSERT_TRUE(tools::serialize_payload(m, bytes));
      const tools::TypeInfo* type = reg.by_topic(spec.name);
      ASSERT_NE(type, nullptr) << spec.name;
      ChannelSpec ch{spec.name, type->name, type->schema, tools::QosSummary{}.to_metadata()};
      ASSERT_TRUE(rec.add(ch, ++t, t, i, bytes.data(), bytes.size())) << rec.error();
      Value v;
      ASSERT_EQ(reg.decoder().decode(type->name, bytes.data(), bytes.size(), v), "") << spec.name;
      expected.emplace_back(spec.name, std::move(v));
    });
  }
  EXPECT_TRUE(rec.close()) << rec.error();
  return expected;
}

class FoxgloveReaders : public ::testing::TestWithParam<mcap::Compression> {};

TEST_P(FoxgloveReaders, OpenTheFileAndDecodeEveryMessageLikeWeDo) {
  std::string why;
  const std::string checker = testing::mcap_checker(why);
  if (checker.empty()) GTEST_SKIP() << why;
  const std::string dir = testing::temp_dir("foxglove");
  const std::string path = dir + "/all.mcap";
  const auto expected = write_all_types(path, GetParam());
  std::vector<std::string> lines;
  std::string err;
  const int rc = testing::run_checker(checker, {path, "--decode"}, lines, &err);
  ASSERT_FALSE(lines.empty()) << err;
  Value summary;
  std::string perr;
  ASSERT_TRUE(testing::parse_json(lines.back(), summary, perr)) << perr << ": " << lines.back();
  EXPECT_EQ(rc, 0) << lines.back() << "\n" << err;
  ASSERT_NE(summary.find("ok"), nullptr);
  EXPECT_TRUE(summary.find("ok")->as_bool()) << summary.find("errors")->to_json();
  EXPECT_EQ(summary.find("indexed.messages")->as_uint(), expected.size());
  EXPECT_EQ(summary.find("stream.messages")->as_uint(), expected.size());
  EXPECT_TRUE(summary.find("stream.dataEnd")->as_bool());
  EXPECT_TRUE(summary.find("stream.footer")->as_bool());
  EXPECT_EQ(summary.find("indexed.attachments[0]")->as_string(), "record.yaml");
  const Value* channels = summary.find("channels");
  ASSERT_NE(channels, nullptr);
  EXPECT_EQ(channels->fields().size(), 14u);
  for (const auto& [topic, ch] : channels->fields()) {
    EXPECT_EQ(ch.find("count")->as_uint(), kPerType) << topic;
    EXPECT_EQ(ch.find("schemaEncoding")->as_string(), "omgidl");
    EXPECT_EQ(ch.find("messageEncoding")->as_string(), "cdr");
    EXPECT_EQ(ch.find("schema")->as_string(), TypeRegistry::instance().by_topic(topic)->name);
  }
  // The decoded messages, in log-time order, field by field.
  ASSERT_EQ(lines.size(), expected.size() + 1);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    Value line;
    ASSERT_TRUE(testing::parse_json(lines[k], line, perr)) << perr;
    EXPECT_EQ(line.find("topic")->as_string(), expected[k].first);
    const std::string d = testing::semantic_difference(expected[k].second, *line.find("message"));
    EXPECT_EQ(d, "") << expected[k].first << " message " << k << ": " << d << "\n ours:  "
                     << expected[k].second.to_json().substr(0, 400) << "\n node: " << lines[k].substr(0, 400);
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, FoxgloveReaders,
                         ::testing::Values(mcap::Compression::none, mcap::Compression::lz4, mcap::Compression::zstd),
                         [](const auto& info) { return std::string(mcap::compression_name(info.param)); });

}  // namespace
}  // namespace dtr::record
