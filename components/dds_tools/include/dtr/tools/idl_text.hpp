#pragma once
// The text of idl/dtr.idl, embedded at build time (so an installed tool needs no source
// tree).
#include <string>

namespace dtr::tools {
const std::string& dtr_idl_text();
}  // namespace dtr::tools
