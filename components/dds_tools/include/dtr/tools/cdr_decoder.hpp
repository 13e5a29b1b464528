#pragma once
// Generic CDR decoding of our IDL types into Values, driven by the IDL model (the same text
// the MCAP schemas carry, so the monitor shows exactly what Foxglove decodes). Accepts the
// RTPS serialized-payload framing: a 4-byte encapsulation header (CDR_BE 0x0000, CDR_LE
// 0x0001 = XCDR1, 8-byte alignment; CDR2_BE 0x0006, CDR2_LE 0x0007 = plain XCDR2, 4-byte
// maximum alignment), alignment relative to the end of that header. Bounds of strings and
// sequences are checked, reads never pass the end, every error names the field and offset.
#include <cstdint>
#include <string>

#include "dtr/tools/idl_model.hpp"
#include "dtr/tools/value.hpp"

namespace dtr::tools {

class CdrDecoder {
 public:
  explicit CdrDecoder(const IdlModel& model) : model_(model) {}

  // Decodes struct `type` (fully qualified). Returns "" on success, else the problem
  // ("field 'ranges' at byte 52: sequence of 5000 exceeds its bound 1081"). Trailing
  // bytes after the struct (RTPS padding) are allowed.
  std::string decode(const std::string& type, const std::uint8_t* data, std::size_t size,
                     Value& out) const;

 private:
  const IdlModel& model_;
};

}  // namespace dtr::tools
