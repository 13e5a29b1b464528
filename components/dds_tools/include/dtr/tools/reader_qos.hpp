#pragma once
// The QoS a tool reads a topic with: the topic table's profile (so latched topics deliver
// their history), without a deadline (a tool must match any writer, and a requested
// deadline would refuse slower ones), with a history deep enough that a burst is not
// lost. Topics outside the table: best effort, volatile (matches every writer).
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string>

#include "dtr/tools/tool_participant.hpp"

namespace dtr::tools {

eprosima::fastdds::dds::DataReaderQos tool_reader_qos(const ToolParticipant& p,
                                                      const std::string& topic, int min_depth);

// Sets KEEP_LAST `depth` with resource limits that allow it (Fast DDS refuses a depth
// above max_samples_per_instance).
void set_depth(eprosima::fastdds::dds::DataReaderQos& q, int depth);

}  // namespace dtr::tools
