#pragma once
// The first field where two decoded samples differ (depth first, in IDL order), for the
// replayer's regression mode: "cps: recorded 1.2, replayed 1.6".
#include <optional>
#include <string>
#include <vector>

#include "dtr/tools/value.hpp"

namespace dtr::tools {

struct ValueDifference {
  std::string path;    // "kd[2]", "header.stamp_ns", "" for the whole value
  std::string left;    // the values as text ("<missing>" for an absent field)
  std::string right;
};

// `ignore` holds paths to skip ("header.seq"; an index-free path skips the field in every
// element of an array).
std::optional<ValueDifference> first_difference(const Value& left, const Value& right,
                                                const std::vector<std::string>& ignore = {});

}  // namespace dtr::tools
