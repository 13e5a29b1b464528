#pragma once
// Maps each IDL type to its generated PubSubType and its registered type name.
#include <dtr/msg/dtr.h>
#include <dtr/msg/dtrPubSubTypes.h>

namespace dtr {

template <typename T>
struct MessageTraits;  // specialised below for every top-level IDL type

#define DTR_MESSAGE_TRAITS(T)                                  \
  template <>                                                  \
  struct MessageTraits<dtr::msg::T> {                          \
    using PubSubType = dtr::msg::T##PubSubType;                \
    static constexpr const char* type_name = "dtr::msg::" #T;  \
  };
DTR_MESSAGE_TRAITS(Wrench)
DTR_MESSAGE_TRAITS(JointState)
DTR_MESSAGE_TRAITS(JointCommand)
DTR_MESSAGE_TRAITS(LaserScan)
DTR_MESSAGE_TRAITS(LegTracks)
DTR_MESSAGE_TRAITS(CoupleState)
DTR_MESSAGE_TRAITS(FigureEvent)
DTR_MESSAGE_TRAITS(AdmittanceGains)
DTR_MESSAGE_TRAITS(CoachFeedback)
DTR_MESSAGE_TRAITS(StopRequest)
DTR_MESSAGE_TRAITS(Health)
DTR_MESSAGE_TRAITS(SimGroundTruth)
DTR_MESSAGE_TRAITS(AdmittanceStepInputs)
DTR_MESSAGE_TRAITS(CoachStepInput)
#undef DTR_MESSAGE_TRAITS

}  // namespace dtr
