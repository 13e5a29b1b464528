#pragma once
// A wait-set over raw readers: spin_once() waits for data on any of them (or the timeout)
// and takes every available sample, handing each to its reader's callback on the caller's
// thread. The sample buffer is reused (no allocation per sample once it has grown).
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "dtr/tools/raw_pubsub_type.hpp"

namespace dtr::tools {

class RawReadLoop {
 public:
  using Handler = std::function<void(const RawSample&, const eprosima::fastdds::dds::SampleInfo&)>;

  RawReadLoop() = default;
  ~RawReadLoop();
  RawReadLoop(const RawReadLoop&) = delete;
  RawReadLoop& operator=(const RawReadLoop&) = delete;

  void add(eprosima::fastdds::dds::DataReader* reader, Handler handler);
  // Returns the number of samples handled (valid data only).
  std::size_t spin_once(std::chrono::milliseconds timeout);

 private:
  struct Entry {
    eprosima::fastdds::dds::DataReader* reader;
    Handler handler;
    RawSample sample;
  };
  eprosima::fastdds::dds::WaitSet waitset_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

}  // namespace dtr::tools
