#include "dtr/joint_servo/boot_sequencer.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "dtr/canopen/nmt.hpp"
#include "dtr/canopen/object_ids.hpp"

namespace dtr::joint_servo {

using namespace dtr::canopen;

namespace {
constexpr std::int64_t kMs = 1000000;
}

BootSequencer::BootSequencer(const JointServoConfig& config, const AxisConfig& axis)
    : config_(&config),
      axis_(&axis),
      plan_(build_boot_plan(config, axis)),
      sdo_(axis.node_id, static_cast<std::int64_t>(config.sdo_timeout_s * 1e9), config.sdo_retries) {}

void BootSequencer::start(std::int64_t now_ns, FrameQueue& out, ServoSink& sink) noexcept {
  state_ = State::kWaitBootUp;
  deadline_ns_ = now_ns + static_cast<std::int64_t>(config_->bootup_timeout_s * 1e9);
  sdo_.reset();
  if (!out.push(encode_nmt(NmtCommand::kResetNode, axis_->node_id))) ++sink.counters().tx_overflow;
}

void BootSequencer::on_boot_up(std::int64_t now_ns, FrameQueue& out, ServoSink& sink) noexcept {
  const bool awaited = awaiting_boot_up();
  state_ = State::kConfiguring;
  step_ = 0;
  sdo_.reset();
  if (awaited) sink.logf(ServoEvent::Level::kInfo, "%s: boot-up, configuring", sink.label(*axis_));
  issue(now_ns, out, sink);
}

void BootSequencer::on_operational(ServoSink& sink) noexcept {
  state_ = State::kReady;
  sink.logf(ServoEvent::Level::kInfo, "%s: operational", sink.label(*axis_));
}

BootSequencer::Result BootSequencer::on_sdo_response(const CanFrame& f, std::int64_t now_ns, FrameQueue& out,
                                                     ServoSink& sink) noexcept {
  if (!sdo_.on_frame(f, now_ns, out)) return Result::kNone;
  return advance(now_ns, out, sink);
}

BootSequencer::Result BootSequencer::step(std::int64_t now_ns, bool have_status, FrameQueue& out,
                                          ServoSink& sink) noexcept {
  switch (state_) {
    case State::kWaitBootUp:
      if (now_ns > deadline_ns_) {
        std::snprintf(failure_, sizeof failure_,
                      "no boot-up message within %.1f s after NMT reset (drive off, wrong node id or bus?)",
                      config_->bootup_timeout_s);
        return fail();
      }
      return Result::kNone;
    case State::kConfiguring:
      sdo_.step(now_ns, out);
      return advance(now_ns, out, sink);
    case State::kStarting:
      if (have_status) {  // TPDOs flow: it is operational
        on_operational(sink);
        return Result::kOperational;
      }
      if (now_ns > deadline_ns_) {
        std::snprintf(failure_, sizeof failure_, "%s", "no heartbeat in state operational and no TPDO after NMT start");
        return fail();
      }
      return Result::kNone;
    default:
      return Result::kNone;
  }
}

BootSequencer::Result BootSequencer::fail() noexcept {
  state_ = State::kFailed;
  return Result::kFailed;
}

void BootSequencer::issue(std::int64_t now_ns, FrameQueue& out, ServoSink& sink) noexcept {
  verifying_ = false;
  if (step_ >= plan_.size()) {
    state_ = State::kStarting;
    deadline_ns_ = now_ns + 3 * static_cast<std::int64_t>(config_->heartbeat_ms) * kMs + 100 * kMs;
    if (!out.push(encode_nmt(NmtCommand::kStart, axis_->node_id))) ++sink.counters().tx_overflow;
    return;
  }
  const BootStep& s = plan_[step_];
  if (s.op == BootStep::Op::kWrite) {
    sdo_.download(s.index, s.subindex, s.value, s.size, now_ns, out);
  } else {
    sdo_.upload(s.index, s.subindex, now_ns, out);
  }
}

// After an SDO answer and every cycle (timeouts). A write is followed by the upload of the
// same object (verifying_) and the comparison.
BootSequencer::Result BootSequencer::advance(std::int64_t now_ns, FrameQueue& out, ServoSink& sink) noexcept {
  if (state_ != State::kConfiguring) return Result::kNone;
  const SdoClient::Status st = sdo_.status();
  if (st == SdoClient::Status::kBusy || st == SdoClient::Status::kIdle) return Result::kNone;
  const BootStep& s = plan_[step_];
  const std::uint32_t size_mask = s.size >= 4 || s.size == 0 ? 0xFFFFFFFFu : (1u << (8 * s.size)) - 1u;
  const char* label = sink.label(*axis_);
  if (st == SdoClient::Status::kFailed) {
    if (s.op == BootStep::Op::kRead) {
      sink.logf(ServoEvent::Level::kDebug, "%s: %s not readable: %s", label, s.what, sdo_.error());
    } else if (s.op == BootStep::Op::kWrite && !verifying_ && s.skip_if_absent &&
               is_absent_abort(sdo_.abort_code())) {
      sink.logf(ServoEvent::Level::kInfo,
                "%s: %s skipped: the drive has no 0x%04X:%02X (abort 0x%08X), nothing to disable", label, s.what,
                s.index, s.subindex, sdo_.abort_code());
    } else if (verifying_) {
      std::snprintf(failure_, sizeof failure_, "%s: written, but the read back failed: %s", s.what, sdo_.error());
      return fail();
    } else {
      std::snprintf(failure_, sizeof failure_, "%s: %s%s", s.what, sdo_.error(),
                    is_absent_abort(sdo_.abort_code()) ? s.if_absent : "");
      return fail();
    }
  } else if (s.op == BootStep::Op::kWrite && !verifying_) {
    // Written: read it back.
    sdo_.reset();
    sdo_.upload(s.index, s.subindex, now_ns, out);
    verifying_ = true;
    return Result::kNone;
  } else if (s.op == BootStep::Op::kWrite) {
    const std::uint32_t mask = size_mask & s.compare_mask;
    const std::uint32_t got = sdo_.value() & size_mask;
    if ((got & mask) != (s.value & mask)) {
      std::snprintf(failure_, sizeof failure_,
                    "%s: wrote %u (0x%08X) to 0x%04X:%02X, read back %u (0x%08X): the drive did not take the value",
                    s.what, s.value & size_mask, s.value & size_mask, s.index, s.subindex, got, got);
      return fail();
    }
  } else if (s.op == BootStep::Op::kCheck) {
    const std::uint32_t got = sdo_.value() & size_mask;
    if (got != s.value) {
      std::snprintf(failure_, sizeof failure_,
                    "%s is 0x%08X, the configuration expects 0x%08X (wrong drive or node id?)", s.what, got, s.value);
      return fail();
    }
  } else if (s.op == BootStep::Op::kRead) {
    if (s.index == od::kDeviceName) {
      char name[SdoClient::kMaxUpload + 1];
      const std::size_t n = std::min(sdo_.size(), SdoClient::kMaxUpload);
      std::memcpy(name, sdo_.data(), n);
      name[n] = '\0';
      sink.logf(ServoEvent::Level::kInfo, "%s: device name '%s'", label, name);
    } else {
      sink.logf(ServoEvent::Level::kDebug, "%s: %s 0x%08X", label, s.what, sdo_.value());
    }
  }
  sdo_.reset();
  ++step_;
  issue(now_ns, out, sink);
  return Result::kNone;
}

}  // namespace dtr::joint_servo
