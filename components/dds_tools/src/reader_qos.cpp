#include "dtr/tools/reader_qos.hpp"

#include <algorithm>

namespace dtr::tools {
namespace fdds = eprosima::fastdds::dds;

void set_depth(fdds::DataReaderQos& q, int depth) {
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = depth;
  q.resource_limits().allocated_samples = std::min(depth, 64);
}

fdds::DataReaderQos tool_reader_qos(const ToolParticipant& p, const std::string& topic, int min_depth) {
  fdds::DataReaderQos q;
  if (const TypeInfo* t = TypeRegistry::instance().by_topic(topic)) {
    q = p.reader_qos(t->topic.profile);
  } else {
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  }
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  const int depth = std::max(min_depth, q.history().kind == fdds::KEEP_LAST_HISTORY_QOS ? q.history().depth : 1);
  set_depth(q, depth);
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

}  // namespace dtr::tools
