#pragma once
// The core's outputs as the DDS samples dtr-admittance publishes (header stamp = the step's
// time; seq and source are the writer's). One mapping for the executable and for
// dtr-replay --regression, so the replayed samples cannot drift from the published ones.
// noexcept, allocation-free (fixed-size messages).
#include <dtr/msg/dtr.h>

#include <cstdint>

#include "dtr/admittance/core_io.hpp"

namespace dtr::admittance {

void fill_joint_command(const CoreOutputs& out, std::int64_t t_ns, msg::JointCommand& cmd) noexcept;
void fill_figure_event(const FigureEventData& e, std::int64_t t_ns, msg::FigureEvent& m) noexcept;
// The controller's own stop request (out.publish_stop).
void fill_stop_request(const CoreOutputs& out, std::int64_t t_ns, msg::StopRequest& s) noexcept;
void fill_couple_state(const CoreOutputs& out, std::int64_t t_ns, msg::CoupleState& c) noexcept;

}  // namespace dtr::admittance
