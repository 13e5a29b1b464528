#pragma once
// The topic table (SYSTEM.md section 3): name, type and QoS profile of every topic. The
// profiles are in config/qos/*.xml; README.md shows the same table.
#include <dtr/msg/dtr.h>

namespace dtr::topics {

struct TopicSpec {
  const char* name;
  const char* profile;  // data_writer / data_reader profile name in the QoS XML
};

inline constexpr TopicSpec kWrench{"dtr/ft/wrench", "dtr_stream_5ms"};
inline constexpr TopicSpec kJointState{"dtr/joints/state", "dtr_stream_20ms"};
inline constexpr TopicSpec kJointCommand{"dtr/joints/command", "dtr_stream_5ms"};
inline constexpr TopicSpec kLaserScan{"dtr/laser/scan", "dtr_stream"};
inline constexpr TopicSpec kLegTracks{"dtr/legs", "dtr_stream_100ms"};
inline constexpr TopicSpec kCoupleState{"dtr/couple/state", "dtr_stream"};
inline constexpr TopicSpec kFigureEvent{"dtr/lesson/figure", "dtr_events"};
// The coach's latched outputs keep a history of 8: a recorder that matches a restarted coach
// late still gets its first samples (docs/fault-matrix.md kill_coach).
inline constexpr TopicSpec kGains{"dtr/coach/gains", "dtr_latched_history"};
inline constexpr TopicSpec kFeedback{"dtr/coach/feedback", "dtr_latched_history"};
inline constexpr TopicSpec kStop{"dtr/safety/stop", "dtr_latched"};
inline constexpr TopicSpec kHealth{"dtr/health", "dtr_health"};
inline constexpr TopicSpec kSimTruth{"dtr/sim/truth", "dtr_stream"};
// Diagnostics for dtr-replay --regression: what each core used at each step (recorded).
inline constexpr TopicSpec kAdmittanceInputs{"dtr/admittance/inputs", "dtr_step_inputs"};
inline constexpr TopicSpec kCoachInputs{"dtr/coach/inputs", "dtr_step_inputs"};

// The operator's stop requests (StopRequest, the same QoS as kStop): on a secured domain
// only the operator's certificate may write it, which is what makes a reset the operator's
// (dtr/common/security.hpp, docs/security.md). Not in kAll: the tables keyed by type keep one
// topic per type.
inline constexpr TopicSpec kOperatorStop{"dtr/safety/operator", "dtr_latched"};

inline constexpr TopicSpec kAll[] = {kWrench,      kJointState,  kJointCommand, kLaserScan,
                                     kLegTracks,   kCoupleState, kFigureEvent,  kGains,
                                     kFeedback,    kStop,        kHealth,       kSimTruth,
                                     kAdmittanceInputs, kCoachInputs};

}  // namespace dtr::topics
