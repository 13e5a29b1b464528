#pragma once
// The DDS samples into the core's inputs (the mirror of output_messages.hpp): used by the
// node (admittance_node.cpp) and dtr-replay's admittance adapter, so both feed the
// InputScheduler the same values.
#include <dtr/msg/dtr.h>

#include "dtr/admittance/core_io.hpp"

namespace dtr::admittance {

JointInput joint_input(const msg::JointState& m) noexcept;
LegsInput legs_input(const msg::LegTracks& m) noexcept;
GainsInput gains_input(const msg::AdmittanceGains& m) noexcept;
StopInput stop_input(const msg::StopRequest& m) noexcept;

}  // namespace dtr::admittance
