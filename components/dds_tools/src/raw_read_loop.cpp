#include "dtr/tools/raw_read_loop.hpp"

namespace dtr::tools {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawReadLoop::~RawReadLoop() {
  for (auto& e : entries_) waitset_.detach_condition(e->reader->get_statuscondition());
}

void RawReadLoop::add(fdds::DataReader* reader, Handler handler) {
  fdds::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(c);
  entries_.push_back(std::make_unique<Entry>(Entry{reader, std::move(handler), RawSample{}}));
}

std::size_t RawReadLoop::spin_once(std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  const auto ms = timeout.count();
  const eprosima::fastrtps::Duration_t wait(static_cast<std::int32_t>(ms / 1000),
                                            static_cast<std::uint32_t>((ms % 1000) * 1000000));
  waitset_.wait(active, wait);
  std::size_t n = 0;
  // Take from every reader (cheap when empty): a wake-up for one reader should not delay
  // the others.
  for (auto& e : entries_) {
    fdds::SampleInfo info;
    while (e->reader->take_next_sample(&e->sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      e->handler(e->sample, info);
      ++n;
    }
  }
  return n;
}

}  // namespace dtr::tools
