// The IDL parser (components/dds_tools idl_model.cpp): the text of an MCAP schema or of
// idl/dtr.idl. Property: a clear IdlError or a model whose every struct can be flattened and
// its members resolved; never a crash, an overflow or unbounded recursion.
#include <string>
#include <vector>

#include "dtr/tools/idl_model.hpp"
#include "fuzz_common.hpp"

using namespace dtr::tools;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const IdlModel m = IdlModel::parse(text, "<fuzz>");
    for (const std::string& s : m.struct_names()) {
      const IdlDecl* d = m.find(s);
      DTR_FUZZ_CHECK(d != nullptr);
      for (const IdlMember& mem : d->members) {
        std::vector<std::uint32_t> dims = mem.dims;
        (void)m.resolve(mem.type, dims);
      }
      const std::string flat = m.flattened(s);
      // The flattened text is itself valid IDL that declares the type again.
      const IdlModel again = IdlModel::parse(flat, "<flattened>");
      DTR_FUZZ_CHECK(again.find(s) != nullptr);
    }
  } catch (const IdlError&) {
  }
  return 0;
}
