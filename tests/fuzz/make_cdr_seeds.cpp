// Writes the CDR seeds of tests/fuzz/corpus/cdr (docs/fuzzing.md): one serialized sample of
// every type (tests/dds/dds_samples.hpp fill()), for both modes of cdr_fuzz.cpp. Not
// built by CMake; from a default build:
//   g++ -std=c++17 -Icomponents/dds_tools/include -Icomponents/common/include -Icomponents/dds/include -Itests/dds \
//     -Ibuild/default/idl/gen -Ibuild/default/idl/gen/dtr/msg tests/fuzz/make_cdr_seeds.cpp \
//     components/dds_tools/src/idl_model.cpp build/default/components/dds_tools/dtr_idl_text.cpp \
//     build/default/idl/libdtr_idl.a build/default/idl/libdtr_msg.a -lfastrtps -lfastcdr -o /tmp/mkcdr && /tmp/mkcdr tests/fuzz/corpus/cdr
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "dds_samples.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/idl_model.hpp"
#include "dtr/tools/idl_text.hpp"

using namespace dtr;

template <typename T>
void write(const std::string& dir, int typed_index, const char* name) {
  static const tools::IdlModel model = tools::IdlModel::parse(tools::dtr_idl_text(), "idl/dtr.idl");
  static const std::vector<std::string> structs = model.struct_names();
  T sample;
  testing::fill(sample, 3);
  std::vector<std::uint8_t> b;
  if (!tools::serialize_payload(sample, b)) return;
  const auto it = std::find(structs.begin(), structs.end(), std::string("dtr::msg::") + name);
  const int generic = static_cast<int>(it - structs.begin());
  for (int typed = 0; typed < 2; ++typed) {
    std::ofstream out(dir + "/" + name + (typed ? "_typed" : "_generic"), std::ios::binary);
    const char sel = static_cast<char>(typed ? (0x80 | typed_index) : generic);
    out.put(sel);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
}

int main(int, char** argv) {
  const std::string d = argv[1];
  write<msg::Wrench>(d, 0, "Wrench");
  write<msg::JointState>(d, 1, "JointState");
  write<msg::JointCommand>(d, 2, "JointCommand");
  write<msg::LaserScan>(d, 3, "LaserScan");
  write<msg::LegTracks>(d, 4, "LegTracks");
  write<msg::CoupleState>(d, 5, "CoupleState");
  write<msg::FigureEvent>(d, 6, "FigureEvent");
  write<msg::AdmittanceGains>(d, 7, "AdmittanceGains");
  write<msg::CoachFeedback>(d, 8, "CoachFeedback");
  write<msg::StopRequest>(d, 9, "StopRequest");
  write<msg::Health>(d, 10, "Health");
  write<msg::SimGroundTruth>(d, 11, "SimGroundTruth");
}
