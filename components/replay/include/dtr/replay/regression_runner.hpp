#pragma once
// Regression mode: streams a recording through the cores as fast as possible and compares
// every output they produce with the recorded output of the same topic, in order. Stops at
// the first difference and names its time, topic, output number and field.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dtr/mcap/mcap_reader.hpp"
#include "dtr/replay/regression_core.hpp"

namespace dtr::replay {

struct RegressionResult {
  bool identical = false;
  std::string difference;          // first difference, one line ("" when identical)
  std::string file_problem;        // truncated / corrupt recording ("" when clean)
  std::uint64_t inputs = 0;        // recorded inputs fed
  std::uint64_t compared = 0;      // outputs compared
  std::uint64_t skipped_startup = 0;
  std::uint64_t skipped_other = 0; // recorded samples of other writers on an output topic
  std::map<std::string, std::uint64_t> compared_per_topic;
  double recording_s = 0.0;        // span of the recording's log times
  std::vector<std::string> notes;  // per core
  // With keep_going: outputs that differed (the first is `difference`) and how many were
  // compared identical before it.
  std::uint64_t differing = 0;
  std::uint64_t before_difference = 0;
};

class RegressionRunner {
 public:
  RegressionRunner(std::vector<std::unique_ptr<RegressionCore>> cores,
                   std::vector<std::string> ignore_fields);
  RegressionResult run(mcap::McapReader& reader);
  // Compare every output instead of stopping at the first difference (the run then takes a
  // full pass: how far the outputs diverge, and the speed of a pass).
  void keep_going(bool on) noexcept { keep_going_ = on; }

 private:
  struct Recorded {
    std::vector<std::uint8_t> payload;
    std::uint64_t log_time;
    std::uint64_t key = 0;  // header.seq on a keyed stream
  };
  struct Produced {
    std::vector<std::uint8_t> payload;
    std::uint64_t after_log_time;  // the input that caused it
    std::uint64_t key = 0;
  };
  struct Stream {  // one output topic of one core
    RegressionCore* core;
    std::string topic;
    std::vector<Recorded> recorded;   // FIFO (head index below)
    std::vector<Produced> produced;
    std::size_t rec_head = 0;
    std::size_t prod_head = 0;
    std::uint64_t matched = 0;
    bool produced_any = false;
    bool keyed = false;               // matched by header.seq (RegressionCore::keyed_outputs)
    bool by_stamp = false;            // ... by header.stamp_ns (RegressionCore::key_by_stamp)
    std::uint64_t repeats = 0;        // keyed: recorded repeats of the last compared key
    std::uint64_t unrecorded = 0;     // keyed: produced outputs the recording lacks (lost by the recorder)
    std::uint64_t before_first = 0;   // keyed: recorded outputs before the first produced one
    std::uint64_t last_key = 0;       // keyed: key of the last compared output
  };
  bool match(Stream& s, RegressionResult& r);
  static std::uint64_t key_of(const std::vector<std::uint8_t>& payload, bool by_stamp);
  bool equal_fast(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) const;

  std::vector<std::unique_ptr<RegressionCore>> cores_;
  std::vector<std::string> ignore_;
  bool ignore_seq_ = false;
  bool ignore_source_ = false;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::uint64_t first_log_ = 0;
  bool keep_going_ = false;
};

}  // namespace dtr::replay
