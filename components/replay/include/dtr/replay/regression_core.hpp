#pragma once
// A core as the regression mode drives it: recorded inputs in (serialized payloads, in
// recording order), the samples the core would publish out. Implementations wrap the
// functional cores of the components (the coach's CoachNode, the admittance controller's
// AdmittanceCore), never their DDS shells.
#include <cstdint>
#include <string>
#include <vector>

#include "dtr/tools/value.hpp"

namespace dtr::replay {

struct CoreOutput {
  std::string topic;
  std::vector<std::uint8_t> payload;  // serialized like the component's writer would
};

class RegressionCore {
 public:
  virtual ~RegressionCore() = default;
  virtual const char* name() const noexcept = 0;
  virtual const std::vector<std::string>& input_topics() const noexcept = 0;
  virtual const std::vector<std::string>& output_topics() const noexcept = 0;
  // Feeds one recorded input; appends what the core publishes in response.
  virtual void feed(const std::string& topic, std::uint64_t log_time_ns, const std::uint8_t* data,
                    std::size_t size, std::vector<CoreOutput>& out) = 0;
  // True for a recorded output the component publishes at start-up (its latched initial
  // state) rather than in response to an input: skipped while the core has produced
  // nothing on that topic yet.
  virtual bool startup_output(const std::string& topic, const tools::Value& recorded) const {
    (void)topic;
    (void)recorded;
    return false;
  }
  // False for a recorded sample on an output topic that another component wrote (e.g. the
  // stop requests of others on dtr/safety/stop): not compared.
  virtual bool own_output(const std::string& topic, const std::uint8_t* data, std::size_t size) const {
    (void)topic;
    (void)data;
    (void)size;
    return true;
  }
  // True: the outputs on `topic` are matched to the recorded ones by their header.seq (the
  // core gives its outputs the seq the live writer gave them) instead of in order: a recorded
  // output the replay has no counterpart for (before the first replayed step, after the last)
  // and a produced one the recording lacks (a best-effort sample the recorder lost) are
  // counted and noted, not compared.
  virtual bool keyed_outputs(const std::string& topic) const noexcept {
    (void)topic;
    return false;
  }
  // With keyed_outputs: the key is header.stamp_ns instead of header.seq (outputs whose writer
  // also republishes, like the coach's latched answers; a recorded repeat of the last compared
  // key is skipped).
  virtual bool key_by_stamp(const std::string& topic) const noexcept {
    (void)topic;
    return false;
  }
  // Called once after the last recorded message: outputs the core still holds back.
  virtual void finish(std::vector<CoreOutput>& out) { (void)out; }
  // False when the recording gave the core nothing to run on (its recorded outputs are then
  // noted, not compared).
  virtual bool ran() const noexcept { return true; }
  // Non-empty: the recording cannot be replayed through this core (why); the run stops.
  virtual const std::string& problem() const noexcept {
    static const std::string none;
    return none;
  }
  // One line about inputs the core rejected (empty: none).
  virtual std::string notes() const { return ""; }
};

}  // namespace dtr::replay
