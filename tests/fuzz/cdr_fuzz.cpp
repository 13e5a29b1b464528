// CDR decoding of the project's types (components/dds_tools): the generic IDL-driven decoder
// (cdr_decoder.cpp, what dtr-monitor and the MCAP schemas use) over every struct of
// idl/dtr.idl, and the Fast DDS type support through deserialize_payload (cdr_payload.hpp,
// what dtr-replay uses on recorded messages).
//   byte 0: bit 7 set = deserialize_payload, else the generic decoder; the low 7 bits pick the
//   type (make_cdr_seeds.cpp). The rest is the serialized payload (4-byte encapsulation header + CDR).
#include <string>
#include <vector>

#include "dtr/tools/cdr_decoder.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/idl_model.hpp"
#include "dtr/tools/idl_text.hpp"
#include "fuzz_common.hpp"

using namespace dtr::tools;

namespace {

template <typename T>
void typed(const std::uint8_t* p, std::size_t n) {
  T sample;
  if (!deserialize_payload(p, n, sample)) return;
  std::vector<std::uint8_t> again;
  DTR_FUZZ_CHECK(serialize_payload(sample, again));
  T back;
  DTR_FUZZ_CHECK(deserialize_payload(again.data(), again.size(), back));
  std::vector<std::uint8_t> twice;  // bytes, not ==: NaN != NaN
  DTR_FUZZ_CHECK(serialize_payload(back, twice));
  DTR_FUZZ_CHECK(twice == again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const IdlModel model = IdlModel::parse(dtr_idl_text(), "idl/dtr.idl");
  static const std::vector<std::string> structs = model.struct_names();
  if (size == 0) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  if (data[0] & 0x80) {
    switch ((data[0] & 0x7F) % 12) {
      case 0: typed<dtr::msg::Wrench>(p, n); break;
      case 1: typed<dtr::msg::JointState>(p, n); break;
      case 2: typed<dtr::msg::JointCommand>(p, n); break;
      case 3: typed<dtr::msg::LaserScan>(p, n); break;
      case 4: typed<dtr::msg::LegTracks>(p, n); break;
      case 5: typed<dtr::msg::CoupleState>(p, n); break;
      case 6: typed<dtr::msg::FigureEvent>(p, n); break;
      case 7: typed<dtr::msg::AdmittanceGains>(p, n); break;
      case 8: typed<dtr::msg::CoachFeedback>(p, n); break;
      case 9: typed<dtr::msg::StopRequest>(p, n); break;
      case 10: typed<dtr::msg::Health>(p, n); break;
      default: typed<dtr::msg::SimGroundTruth>(p, n); break;
    }
    return 0;
  }
  const std::string& type = structs[(data[0] & 0x7F) % structs.size()];
  CdrDecoder decoder(model);
  Value v;
  const std::string err = decoder.decode(type, p, n, v);
  (void)err;
  return 0;
}
