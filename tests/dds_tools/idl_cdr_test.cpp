// The IDL model and the generic CDR decoder the tools read our types with: the embedded
// IDL parses, every type's flattened IDL is self-contained, every type's fields match its
// generated TypeObject (name and order), every sample decodes to the values it was filled
// with, and broken payloads are refused with the field and offset.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <dtr/msg/dtrTypeObject.h>

#include <fstream>
#include <limits>
#include <sstream>

#include "dtr/tools/cdr_decoder.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/idl_model.hpp"
#include "dtr/tools/idl_text.hpp"
#include "dtr/testing/json_value.hpp"
#include "dtr/tools/type_registry.hpp"
#include "typed_samples.hpp"

namespace dtr::tools {
namespace {

TEST(IdlModel, TheEmbeddedIdlIsTheSourceFileAndParses) {
  std::ifstream in(std::string(DTR_SOURCE_DIR) + "/idl/dtr.idl");
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_EQ(dtr_idl_text(), s.str()) << "rebuild: the embedded IDL is stale";
  const IdlModel& m = TypeRegistry::instance().idl();
  const IdlDecl* axes = m.find("dtr::msg::MAX_SCAN_POINTS");
  ASSERT_NE(axes, nullptr);
  EXPECT_EQ(axes->value, 1081);
  const IdlDecl* scan = m.find("dtr::msg::LaserScan");
  ASSERT_NE(scan, nullptr);
  const IdlMember& ranges = scan->members.back();
  EXPECT_EQ(ranges.name, "ranges");
  EXPECT_EQ(ranges.type.kind, IdlTypeRef::Kind::sequence);
  EXPECT_EQ(ranges.type.bound, 1081u);
  EXPECT_EQ(ranges.type.element->primitive, Primitive::float32);
  const IdlDecl* js = m.find("dtr::msg::JointState");
  std::vector<std::uint32_t> dims = js->members[4].dims;
  const IdlTypeRef t = m.resolve(js->members[4].type, dims);  // DriveState drive_state[7]
  EXPECT_EQ(t.primitive, Primitive::octet);
  ASSERT_EQ(dims.size(), 1u);
  EXPECT_EQ(dims[0], 7u);
}

TEST(IdlModel, EachTypesFlattenedIdlHoldsWhatItNeedsAndParsesAlone) {
  for (const TypeInfo& t : TypeRegistry::instance().types()) {
    SCOPED_TRACE(t.name);
    const IdlModel alone = IdlModel::parse(t.schema, t.name);
    ASSERT_NE(alone.find(t.name), nullptr);
    EXPECT_NE(alone.find("dtr::msg::SampleHeader"), nullptr);
    EXPECT_EQ(t.schema.rfind("module dtr {", 0), 0u) << t.schema.substr(0, 80);
  }
  const std::string& wrench = TypeRegistry::instance().lookup("Wrench")->schema;
  EXPECT_EQ(wrench.find("struct LaserScan"), std::string::npos);  // only what it uses
  EXPECT_NE(TypeRegistry::instance().lookup("Health")->schema.find("struct Counter"), std::string::npos);
  EXPECT_NE(TypeRegistry::instance().lookup("JointState")->schema.find("typedef octet DriveState;"), std::string::npos);
}

TEST(IdlModel, ParseErrorsNameTheLine) {
  const auto error = [](const std::string& text) {
    try {
      IdlModel::parse(text, "x.idl");
    } catch (const IdlError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("module a {\n struct S { long x; };\n};\n"), "");
  EXPECT_EQ(error("module a {\n struct S { Unknown x; };\n};\n"), "x.idl:2: unknown name 'Unknown'");
  EXPECT_EQ(error("struct S { long x[0]; };"), "x.idl:1: bound must be a positive integer");
  EXPECT_NE(error("struct S { long x; }"), "");  // missing ';'
  EXPECT_NE(error("union U switch (long) { case 1: long a; };").find("unsupported declaration 'union'"), std::string::npos);
  const IdlModel m = IdlModel::parse(
      "module m { const long N = 2 * 3 + 1; typedef double V[N]; /* c */ @final struct S { V v; "
      "sequence<double, 4> q; string<8> s; }; };",
      "y.idl");
  ASSERT_NE(m.find("m::N"), nullptr);
  EXPECT_EQ(m.find("m::N")->value, 7);
  const IdlDecl* st = m.find("m::S");
  ASSERT_NE(st, nullptr);
  ASSERT_EQ(st->members.size(), 3u);
  std::vector<std::uint32_t> dims;
  EXPECT_EQ(m.resolve(st->members[0].type, dims).primitive, Primitive::float64);
  ASSERT_EQ(dims.size(), 1u);
  EXPECT_EQ(dims[0], 7u);
  EXPECT_EQ(st->members[2].type.bound, 8u);
  EXPECT_TRUE(st->deps.count("m::V"));
}

TEST(TypeRegistry, CoversEveryTopicOfTheTopicTable) {
  const auto& reg = TypeRegistry::instance();
  for (const auto& spec : topics::kAll) {
    const TypeInfo* t = reg.by_topic(spec.name);
    ASSERT_NE(t, nullptr) << spec.name << " has no entry in the tools' type registry";
    EXPECT_STREQ(t->topic.profile, spec.profile);
    EXPECT_NE(reg.idl().find(t->name), nullptr) << t->name;
  }
  // Every struct of the IDL that starts with a SampleHeader is a registered top-level type.
  for (const auto& d : reg.idl().decls()) {
    if (d.kind == IdlDecl::Kind::structure && !d.members.empty() && d.members[0].type.name == "dtr::msg::SampleHeader") {
      EXPECT_NE(reg.by_name(d.name), nullptr) << d.name << " is missing from the registry";
    }
  }
  EXPECT_EQ(reg.lookup("Wrench"), reg.by_name("dtr::msg::Wrench"));
}

// Member names from the generated TypeObject, as fastddsgen -typeobject wrote them.
std::vector<std::string> type_object_members(const eprosima::fastrtps::types::TypeObject* o) {
  std::vector<std::string> out;
  for (const auto& m : o->complete().struct_type().member_seq()) out.push_back(m.detail().name());
  return out;
}

TEST(TypeRegistry, TheIdlModelAgreesWithTheGeneratedTypeObjects) {
  using namespace dtr::msg;
  registerdtrTypes();
  const std::vector<std::pair<std::string, const eprosima::fastrtps::types::TypeObject*>> objects = {
      {"dtr::msg::SampleHeader", GetCompleteSampleHeaderObject()}, {"dtr::msg::Wrench", GetCompleteWrenchObject()},
      {"dtr::msg::JointState", GetCompleteJointStateObject()},     {"dtr::msg::JointCommand", GetCompleteJointCommandObject()},
      {"dtr::msg::LaserScan", GetCompleteLaserScanObject()},       {"dtr::msg::LegTrack", GetCompleteLegTrackObject()},
      {"dtr::msg::LegTracks", GetCompleteLegTracksObject()},       {"dtr::msg::CoupleState", GetCompleteCoupleStateObject()},
      {"dtr::msg::FigureEvent", GetCompleteFigureEventObject()},   {"dtr::msg::AdmittanceGains", GetCompleteAdmittanceGainsObject()},
      {"dtr::msg::CoachFeedback", GetCompleteCoachFeedbackObject()}, {"dtr::msg::StopRequest", GetCompleteStopRequestObject()},
      {"dtr::msg::Counter", GetCompleteCounterObject()},           {"dtr::msg::Health", GetCompleteHealthObject()},
      {"dtr::msg::SimGroundTruth", GetCompleteSimGroundTruthObject()},
      {"dtr::msg::StepWrench", GetCompleteStepWrenchObject()},     {"dtr::msg::StepJoints", GetCompleteStepJointsObject()},
      {"dtr::msg::StepGains", GetCompleteStepGainsObject()},       {"dtr::msg::StepLegs", GetCompleteStepLegsObject()},
      {"dtr::msg::StepStop", GetCompleteStepStopObject()},
      {"dtr::msg::AdmittanceStepInputs", GetCompleteAdmittanceStepInputsObject()},
      {"dtr::msg::CoachStepInput", GetCompleteCoachStepInputObject()}};
  const IdlModel& m = TypeRegistry::instance().idl();
  EXPECT_EQ(objects.size(), m.struct_names().size()) << "a struct was added to the IDL: list its TypeObject here";
  for (const auto& [name, obj] : objects) {
    ASSERT_NE(obj, nullptr) << name;
    const IdlDecl* d = m.find(name);
    ASSERT_NE(d, nullptr) << name;
    std::vector<std::string> ours;
    for (const auto& mem : d->members) ours.push_back(mem.name);
    EXPECT_EQ(ours, type_object_members(obj)) << name;
  }
}

TEST(CdrDecoder, EverySampleOfEveryTypeDecodesToItsValues) {
  const auto& reg = TypeRegistry::instance();
  testing::for_each_type([&](auto tag, const topics::TopicSpec& spec) {
    using T = typename decltype(tag)::type;
    for (std::uint32_t i : {1u, 7u, 1000u}) {
      T m;
      testing::fill(m, i);
      m.header().seq(i * 3);
      m.header().source("src");
      std::vector<std::uint8_t> bytes;
      ASSERT_TRUE(serialize_payload(m, bytes));
      const TypeInfo* t = reg.by_topic(spec.name);
      Value v;
      ASSERT_EQ(reg.decoder().decode(t->name, bytes.data(), bytes.size(), v), "") << spec.name;
      EXPECT_EQ(v.find("header.stamp_ns")->as_int(), m.header().stamp_ns()) << spec.name;
      EXPECT_EQ(v.find("header.seq")->as_uint(), i * 3u) << spec.name;
      EXPECT_EQ(v.find("header.source")->as_string(), "src") << spec.name;
      // The JSON line reads back to the same values.
      Value back;
      std::string err;
      ASSERT_TRUE(testing::parse_json(v.to_json(), back, err)) << err;
      EXPECT_EQ(testing::semantic_difference(v, back), "") << spec.name;
      EXPECT_EQ(t->validate(bytes.data(), bytes.size()), nullptr) << spec.name;
    }
  });
  msg::Wrench w;
  testing::fill(w, 5);
  std::vector<std::uint8_t> b;
  ASSERT_TRUE(serialize_payload(w, b));
  Value v;
  ASSERT_EQ(reg.decoder().decode("dtr::msg::Wrench", b.data(), b.size(), v), "");
  EXPECT_EQ(v.find("frame_id")->as_string(), w.frame_id().to_string());
  EXPECT_EQ(v.find("force[2]")->as_double(), w.force()[2]);
  EXPECT_EQ(v.find("torque")->items().size(), 3u);
  EXPECT_EQ(v.find("fault")->as_bool(), w.fault());
  msg::LaserScan s;
  testing::fill(s, 3);
  ASSERT_TRUE(serialize_payload(s, b));
  ASSERT_EQ(reg.decoder().decode("dtr::msg::LaserScan", b.data(), b.size(), v), "");
  ASSERT_EQ(v.find("ranges")->items().size(), s.ranges().size());
  EXPECT_EQ(v.find("ranges[100]")->as_double(), static_cast<double>(s.ranges()[100]));
  msg::Health h;
  testing::fill(h, 2);
  ASSERT_TRUE(serialize_payload(h, b));
  ASSERT_EQ(reg.decoder().decode("dtr::msg::Health", b.data(), b.size(), v), "");
  ASSERT_EQ(v.find("counters")->items().size(), h.counters().size());
  if (!h.counters().empty()) {
    EXPECT_EQ(v.find("counters[0].name")->as_string(), h.counters()[0].name().to_string());
  }
  // A component may report MAX_COUNTERS counters (HealthReporter's two and its own): the
  // sequence's bound in the IDL is MAX_COUNTERS, so the generic decoder takes them all.
  h.counters().resize(msg::MAX_COUNTERS);
  for (std::size_t k = 0; k < h.counters().size(); ++k) h.counters()[k].name("c" + std::to_string(k));
  ASSERT_TRUE(serialize_payload(h, b));
  ASSERT_EQ(reg.decoder().decode("dtr::msg::Health", b.data(), b.size(), v), "");
  EXPECT_EQ(v.find("counters")->items().size(), static_cast<std::size_t>(msg::MAX_COUNTERS));
}

TEST(Value, JsonLinesStayValidJsonWhateverTheStringsBytes) {
  // A DDS string carries any octets: quotes, control characters and bytes that are not
  // UTF-8 must still give a line a strict parser (nlohmann::json) reads.
  Value v = Value::object();
  v.set("detail", Value::string(std::string("a \"quote\" \\ tab\t nl\n bell\x07 end")));
  v.set("raw", Value::string(std::string("ok \xff\xfe \xc3 bad")));
  v.set("utf8", Value::string("caf\xc3\xa9"));
  v.set("nan", Value::real(std::numeric_limits<double>::quiet_NaN()));
  Value back;
  std::string err;
  ASSERT_TRUE(testing::parse_json(v.to_json(), back, err)) << err << ": " << v.to_json();
  EXPECT_EQ(back.find("detail")->as_string(), v.find("detail")->as_string());
  EXPECT_EQ(back.find("raw")->as_string(), "ok \xef\xbf\xbd\xef\xbf\xbd \xef\xbf\xbd bad");  // U+FFFD each
  EXPECT_EQ(back.find("utf8")->as_string(), "caf\xc3\xa9");
  EXPECT_TRUE(back.find("nan")->is_null());
}

TEST(CdrDecoder, BigEndianPayloadsDecodeToo) {
  msg::JointState m;
  testing::fill(m, 9);
  std::vector<char> buf(4096);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  m.serialize(ser);
  const auto* p = reinterpret_cast<const std::uint8_t*>(buf.data());
  ASSERT_EQ(p[1], 0x00);  // CDR_BE
  Value v;
  ASSERT_EQ(TypeRegistry::instance().decoder().decode("dtr::msg::JointState", p, ser.getSerializedDataLength(), v), "");
  EXPECT_EQ(v.find("velocity[3]")->as_double(), m.velocity()[3]);
  EXPECT_EQ(v.find("statusword[6]")->as_uint(), m.statusword()[6]);
}

TEST(CdrDecoder, BrokenPayloadsAreRefusedWithFieldAndOffset) {
  const auto& reg = TypeRegistry::instance();
  msg::LaserScan s;
  testing::fill(s, 3);
  std::vector<std::uint8_t> b;
  ASSERT_TRUE(serialize_payload(s, b));
  Value v;
  std::string e = reg.decoder().decode("dtr::msg::LaserScan", b.data(), b.size() / 2, v);
  EXPECT_NE(e.find("field 'ranges["), std::string::npos) << e;
  EXPECT_NE(e.find("payload ends"), std::string::npos) << e;
  // Sequence length over its bound (1081): the count sits right before the ranges.
  std::vector<std::uint8_t> big = b;
  const std::size_t count_at = b.size() - 4 * s.ranges().size() - 4;
  big[count_at] = 0xFF;
  big[count_at + 1] = 0xFF;
  e = reg.decoder().decode("dtr::msg::LaserScan", big.data(), big.size(), v);
  EXPECT_NE(e.find("exceeds its bound 1081"), std::string::npos) << e;
  e = reg.decoder().decode("dtr::msg::LaserScan", b.data(), 2, v);
  EXPECT_NE(e.find("no encapsulation header"), std::string::npos) << e;
  std::vector<std::uint8_t> pl = b;
  pl[1] = 0x03;  // PL_CDR_LE: not ours
  e = reg.decoder().decode("dtr::msg::LaserScan", pl.data(), pl.size(), v);
  EXPECT_NE(e.find("unsupported encapsulation 0x0003"), std::string::npos) << e;
  EXPECT_NE(reg.decoder().decode("dtr::msg::Nope", b.data(), b.size(), v), "");
}


// issue 18: the IDL text comes from MCAP schemas too (hostile files). Constant arithmetic
// was done in unchecked int64 (signed overflow: undefined behaviour) and the recursive
// descent had no depth limit (a stack overflow from a few kilobytes of '(' or '-').
std::string idl_error(const std::string& text) {
  try {
    IdlModel::parse(text, "x.idl");
  } catch (const IdlError& e) {
    return e.what();
  }
  return "";
}

TEST(IdlModel, ConstantArithmeticThatOverflowsIsAnError) {
  EXPECT_EQ(idl_error("const long long A = 9223372036854775807 + 1;"),
            "x.idl:1: constant expression overflows 64 bits: 9223372036854775807 + 1");
  EXPECT_NE(idl_error("const long long A = 4294967296 * 4294967296;").find("overflows 64 bits"),
            std::string::npos);
  EXPECT_NE(idl_error("const long long A = -9223372036854775807 - 2;").find("overflows"),
            std::string::npos);
  EXPECT_NE(idl_error("const long long A = (-9223372036854775807 - 1) / -1;").find("overflows"),
            std::string::npos);
  EXPECT_NE(idl_error("const long long A = 1 << 64;").find("shift count 64 out of range"),
            std::string::npos);
  EXPECT_NE(idl_error("const long long A = 3 << 62;").find("overflows"), std::string::npos);
  EXPECT_NE(idl_error("const long long A = -1 << 2;").find("shift of the negative value"),
            std::string::npos);
  EXPECT_NE(idl_error("const long long A = 99999999999999999999;").find("does not fit 64 bits"),
            std::string::npos);
  // What fits still computes.
  const IdlModel m = IdlModel::parse("const long long A = 1 << 62; const long B = -(2 - 5) * 4 % 5;", "x.idl");
  EXPECT_EQ(m.find("A")->value, std::int64_t{1} << 62);
  EXPECT_EQ(m.find("B")->value, 2);
}

TEST(IdlModel, NestingIsBoundedWithAClearError) {
  const std::string parens = "const long A = " + std::string(100000, '(') + "1" + std::string(100000, ')') + ";";
  EXPECT_EQ(idl_error(parens),
            "x.idl:1: nesting deeper than 64 levels (modules, sequences, parentheses or signs)");
  EXPECT_NE(idl_error("const long A = " + std::string(100000, '-') + "1;").find("nesting deeper"),
            std::string::npos);
  std::string seq = "struct S { ";
  for (int i = 0; i < 100000; ++i) seq += "sequence<";
  EXPECT_NE(idl_error(seq + "long").find("nesting deeper"), std::string::npos);
  std::string mods;
  for (int i = 0; i < 100000; ++i) mods += "module m" + std::to_string(i) + " { ";
  EXPECT_NE(idl_error(mods).find("nesting deeper"), std::string::npos);
  // 60 levels are fine.
  EXPECT_EQ(idl_error("const long A = " + std::string(60, '(') + "1" + std::string(60, ')') + ";"), "");
}

TEST(IdlModel, HugeArraysAndUnterminatedCommentsAreErrors) {
  EXPECT_NE(idl_error("struct S { double x[65536][65536]; };").find("array of 4294967296 elements"),
            std::string::npos);
  EXPECT_EQ(idl_error("struct S { long x; };\n/* open"), "x.idl:2: unterminated comment");
}

TEST(CdrDecoder, TypesNestedTooDeeplyAreRefusedNotAStackOverflow) {
  std::string text = "struct T0 { long x; };";
  for (int i = 1; i <= 200; ++i) {
    text += " struct T" + std::to_string(i) + " { T" + std::to_string(i - 1) + " x; };";
  }
  const IdlModel m = IdlModel::parse(text, "deep.idl");
  CdrDecoder d(m);
  const std::vector<std::uint8_t> payload{0x00, 0x01, 0x00, 0x00, 1, 0, 0, 0};
  Value v;
  EXPECT_EQ(d.decode("T10", payload.data(), payload.size(), v), "");
  EXPECT_NE(d.decode("T200", payload.data(), payload.size(), v).find("nested deeper than 64"),
            std::string::npos);
}

// issue 18: deserialize_payload cast the size to 32 bits for the buffer and then copied the
// full size (a 4 GiB + 10 size: a 10-byte reservation and a 4 GiB memcpy).
TEST(CdrPayload, ASizeBeyond32BitsIsRefusedBeforeAnyCopy) {
  std::vector<std::uint8_t> small(16, 0);
  msg::Wrench w;
  EXPECT_FALSE(deserialize_payload(small.data(), (std::size_t{1} << 32) + 10, w));
  EXPECT_FALSE(deserialize_payload(small.data(), kMaxPayloadSize + 1, w));
}

TEST(CdrPayload, APayloadTheTypeSupportThrowsOnIsFalseNotAnException) {
  msg::LaserScan s;
  testing::fill(s, 3);
  std::vector<std::uint8_t> b;
  ASSERT_TRUE(serialize_payload(s, b));
  const std::size_t count_at = b.size() - 4 * s.ranges().size() - 4;
  b[count_at] = 0xFF;  // 5000-odd ranges: beyond the bound 1081 and the payload
  b[count_at + 1] = 0xFF;
  msg::LaserScan out;
  bool ok = true;
  EXPECT_NO_THROW(ok = deserialize_payload(b.data(), b.size(), out));
  EXPECT_FALSE(ok);
  // Truncated anywhere: false, never an exception.
  for (std::size_t n = 0; n < b.size(); n += 7) {
    EXPECT_NO_THROW((void)deserialize_payload(b.data(), n, out)) << n;
  }
}

}  // namespace
}  // namespace dtr::tools
