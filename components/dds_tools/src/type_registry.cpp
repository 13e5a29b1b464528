#include "dtr/tools/type_registry.hpp"

#include "dtr/common/message_traits.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/tools/cdr_payload.hpp"
#include "dtr/tools/idl_text.hpp"

namespace dtr::tools {
namespace {

template <typename T>
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_type() {
  return std::make_unique<typename MessageTraits<T>::PubSubType>();
}

template <typename T>
const char* validate(const std::uint8_t* data, std::size_t size) {
  thread_local T sample;
  if (!deserialize_payload(data, size, sample)) return "payload does not decode as its type";
  return validate_message(sample);
}

template <typename T>
TypeInfo info(const char* short_name, const topics::TopicSpec& topic, const IdlModel& idl) {
  TypeInfo t;
  t.name = MessageTraits<T>::type_name;
  t.short_name = short_name;
  t.topic = topic;
  t.max_size = typename MessageTraits<T>::PubSubType().m_typeSize;
  t.schema = idl.flattened(t.name);
  t.make_type = &make_type<T>;
  t.validate = &validate<T>;
  return t;
}

}  // namespace

TypeRegistry::TypeRegistry()
    : idl_(IdlModel::parse(dtr_idl_text(), "idl/dtr.idl")), decoder_(idl_) {
  using namespace dtr::msg;
  types_.push_back(info<Wrench>("Wrench", topics::kWrench, idl_));
  types_.push_back(info<JointState>("JointState", topics::kJointState, idl_));
  types_.push_back(info<JointCommand>("JointCommand", topics::kJointCommand, idl_));
  types_.push_back(info<LaserScan>("LaserScan", topics::kLaserScan, idl_));
  types_.push_back(info<LegTracks>("LegTracks", topics::kLegTracks, idl_));
  types_.push_back(info<CoupleState>("CoupleState", topics::kCoupleState, idl_));
  types_.push_back(info<FigureEvent>("FigureEvent", topics::kFigureEvent, idl_));
  types_.push_back(info<AdmittanceGains>("AdmittanceGains", topics::kGains, idl_));
  types_.push_back(info<CoachFeedback>("CoachFeedback", topics::kFeedback, idl_));
  types_.push_back(info<StopRequest>("StopRequest", topics::kStop, idl_));
  types_.push_back(info<Health>("Health", topics::kHealth, idl_));
  types_.push_back(info<SimGroundTruth>("SimGroundTruth", topics::kSimTruth, idl_));
  types_.push_back(info<AdmittanceStepInputs>("AdmittanceStepInputs", topics::kAdmittanceInputs, idl_));
  types_.push_back(info<CoachStepInput>("CoachStepInput", topics::kCoachInputs, idl_));
}

const TypeRegistry& TypeRegistry::instance() {
  static const TypeRegistry registry;
  return registry;
}

const TypeInfo* TypeRegistry::by_name(const std::string& n) const noexcept {
  for (const auto& t : types_) {
    if (t.name == n) return &t;
  }
  return nullptr;
}

const TypeInfo* TypeRegistry::by_topic(const std::string& topic) const noexcept {
  for (const auto& t : types_) {
    if (topic == t.topic.name) return &t;
  }
  return nullptr;
}

const TypeInfo* TypeRegistry::lookup(const std::string& n) const noexcept {
  for (const auto& t : types_) {
    if (t.name == n || t.short_name == n) return &t;
  }
  return nullptr;
}

}  // namespace dtr::tools
