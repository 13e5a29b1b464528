#pragma once
// The DDS samples into the core's inputs (the mirror of output_messages.hpp): used by the
// node (admittance_node.cpp) and dtr-replay's admittance adapter. And what one step used,
// both ways: dtr/admittance/inputs (msg::AdmittanceStepInputs), which dtr-replay
// --regression feeds back into the core.
#include <dtr/msg/dtr.h>

#include "dtr/admittance/core_io.hpp"

namespace dtr::admittance {

JointInput joint_input(const msg::JointState& m) noexcept;
LegsInput legs_input(const msg::LegTracks& m) noexcept;
GainsInput gains_input(const msg::AdmittanceGains& m) noexcept;
StopInput stop_input(const msg::StopRequest& m) noexcept;

// `in` (a step's inputs) into `out`; header.stamp_ns = in.t_ns (the writer sets seq and
// source). No allocation.
void step_inputs_message(const CoreInputs& in, msg::AdmittanceStepInputs& out) noexcept;
// The inverse: exactly the CoreInputs the step used (t_ns = header.stamp_ns). false (and
// `in` untouched) when the sample holds more stop requests than CoreInputs::kMaxStops.
bool core_inputs(const msg::AdmittanceStepInputs& m, CoreInputs& in) noexcept;

}  // namespace dtr::admittance
