#pragma once
// Calls f(Tag<T>{}, topic) for every top-level type of the topic table, with the
// deterministic samples of tests/dds/dds_samples.hpp, and compares decoded values
// semantically (numbers by value whatever their JSON spelling).
#include <cmath>
#include <string>

#include "dds_samples.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/tools/value.hpp"

namespace dtr::testing {

template <typename T>
struct Tag {
  using type = T;
};

template <typename F>
void for_each_type(F&& f) {
  f(Tag<msg::Wrench>{}, topics::kWrench);
  f(Tag<msg::JointState>{}, topics::kJointState);
  f(Tag<msg::JointCommand>{}, topics::kJointCommand);
  f(Tag<msg::LaserScan>{}, topics::kLaserScan);
  f(Tag<msg::LegTracks>{}, topics::kLegTracks);
  f(Tag<msg::CoupleState>{}, topics::kCoupleState);
  f(Tag<msg::FigureEvent>{}, topics::kFigureEvent);
  f(Tag<msg::AdmittanceGains>{}, topics::kGains);
  f(Tag<msg::CoachFeedback>{}, topics::kFeedback);
  f(Tag<msg::StopRequest>{}, topics::kStop);
  f(Tag<msg::Health>{}, topics::kHealth);
  f(Tag<msg::SimGroundTruth>{}, topics::kSimTruth);
  f(Tag<msg::AdmittanceStepInputs>{}, topics::kAdmittanceInputs);
  f(Tag<msg::CoachStepInput>{}, topics::kCoachInputs);
}

inline bool is_number(const tools::Value& v) {
  using K = tools::Value::Kind;
  return v.kind() == K::integer || v.kind() == K::unsigned_integer || v.kind() == K::real;
}

// "" when equal, else the path of the first difference.
inline std::string semantic_difference(const tools::Value& a, const tools::Value& b, const std::string& path = "") {
  using K = tools::Value::Kind;
  if (is_number(a) && is_number(b)) {
    if (a.kind() == K::real || b.kind() == K::real) {
      return a.as_double() == b.as_double() ? "" : path + " (" + a.scalar_text() + " vs " + b.scalar_text() + ")";
    }
    const bool na = a.kind() == K::integer && a.as_int() < 0;
    const bool nb = b.kind() == K::integer && b.as_int() < 0;
    if (na || nb) return a.as_int() == b.as_int() && na == nb ? "" : path;
    return a.as_uint() == b.as_uint() ? "" : path + " (" + a.scalar_text() + " vs " + b.scalar_text() + ")";
  }
  // A non-finite float prints as null.
  if (a.kind() == K::real && !std::isfinite(a.as_double()) && b.is_null()) return "";
  if (b.kind() == K::real && !std::isfinite(b.as_double()) && a.is_null()) return "";
  if (a.kind() != b.kind()) return path + " (kinds differ)";
  if (a.kind() == K::array) {
    if (a.items().size() != b.items().size()) return path + " (lengths differ)";
    for (std::size_t i = 0; i < a.items().size(); ++i) {
      const std::string d = semantic_difference(a.items()[i], b.items()[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.kind() == K::object) {
    if (a.fields().size() != b.fields().size()) return path + " (field counts differ)";
    for (std::size_t i = 0; i < a.fields().size(); ++i) {
      if (a.fields()[i].first != b.fields()[i].first) return path + "." + a.fields()[i].first + " (names differ)";
      const std::string d = semantic_difference(a.fields()[i].second, b.fields()[i].second, path + "." + a.fields()[i].first);
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path;
}

}  // namespace dtr::testing
