#pragma once
// In-process test bench of the servo core: ServoMaster and the emulated drives (SimDriveBus)
// on one virtual bus with virtual time, no sockets. Every frame a node sends is delivered to
// every node (the master also sees its own frames, as on the UDP bus). Time advances in 1 ms
// steps: drives every step, the master every cycle (4 ms at 250 Hz), commands at 1 kHz while
// streaming is on.
#include <dtr/msg/dtr.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dtr/joint_servo/joint_servo_config.hpp"
#include "dtr/joint_servo/servo_master.hpp"
#include "dtr/sim_drives/sim_drive_bus.hpp"
#include "dtr/sim_drives/sim_drive_config.hpp"

namespace dtr::joint_servo::testing {

inline JointServoConfig default_servo_config() {
  return JointServoConfig::load(std::string(DTR_CONFIG_DIR) + "/joint_servo.yaml");
}
inline std::vector<sim_drives::SimDriveConfig> default_drive_configs() {
  return sim_drives::SimDrivesConfig::load(std::string(DTR_CONFIG_DIR) + "/sim_drives.yaml").drives;
}

struct Harness {
  static constexpr std::int64_t kMs = 1000000;
  static constexpr std::int64_t kWall0 = 1700000000000000000LL;

  JointServoConfig cfg;
  ServoMaster master;
  sim_drives::SimDriveBus drives;
  std::int64_t t = 0;
  std::int64_t cycle_ns;
  std::int64_t next_cycle = 0;
  bool streaming = false;
  std::array<double, 7> velocity{};
  std::uint64_t command_seq = 0;
  std::vector<StopEvent> stops;            // every stop event the master published
  std::vector<ServoEvent> events;
  std::vector<canopen::CanFrame> master_frames;  // frames the master sent (when recording)
  bool record = false;
  // Per master cycle: the frames it queued in that step (RPDOs, SYNC...).
  std::function<void(const std::vector<canopen::CanFrame>&)> on_cycle_frames;

  explicit Harness(JointServoConfig c = default_servo_config(),
                   std::vector<sim_drives::SimDriveConfig> d = default_drive_configs(),
                   std::uint64_t seed = 1)
      : cfg(c), master(c), drives(d, seed), cycle_ns(static_cast<std::int64_t>(1e9 / c.cycle_hz)) {}

  sim_drives::SimDrive& drive(const std::string& name) { return *drives.find(name); }

  void exchange() {
    for (int guard = 0; guard < 1000; ++guard) {
      bool any = false;
      canopen::CanFrame f;
      while (master.tx(0).pop(f)) {
        any = true;
        if (record) master_frames.push_back(f);
        drives.on_frame(f, t);
        master.on_frame(0, f, t);  // the virtual bus echoes
      }
      while (drives.out().pop(f)) {
        any = true;
        master.on_frame(0, f, t);
      }
      if (!any) break;
    }
    StopEvent s;
    while (master.pop_stop_event(s)) stops.push_back(s);
    ServoEvent e;
    while (master.pop_event(e)) events.push_back(e);
  }

  msg::JointCommand make_command(double v) {
    msg::JointCommand c;
    c.header().stamp_ns(kWall0 + t);
    c.header().seq(++command_seq);
    c.header().source("test");
    c.mode(msg::MODE_VELOCITY);
    for (std::size_t i = 0; i < 7; ++i) c.velocity()[i] = v;
    return c;
  }

  void tick() {
    t += kMs;
    drives.step(t);
    exchange();
    if (streaming) {
      msg::JointCommand c = make_command(0.0);
      for (std::size_t i = 0; i < 7; ++i) c.velocity()[i] = velocity[i];
      master.on_command(c, t);
    }
    if (t >= next_cycle) {
      next_cycle += cycle_ns;
      master.step(t, kWall0 + t);
      if (on_cycle_frames) {
        std::vector<canopen::CanFrame> frames;
        for (std::size_t i = 0; i < master.tx(0).size(); ++i) frames.push_back(master.tx(0)[i]);
        on_cycle_frames(frames);
      }
      exchange();
    }
  }

  void run(double seconds) {
    const std::int64_t end = t + static_cast<std::int64_t>(seconds * 1e9);
    while (t < end) tick();
  }

  // Runs until pred() or the time limit; true when pred() became true.
  bool run_until(const std::function<bool()>& pred, double max_seconds) {
    const std::int64_t end = t + static_cast<std::int64_t>(max_seconds * 1e9);
    while (t < end) {
      tick();
      if (pred()) return true;
    }
    return pred();
  }

  void stream(double v) {
    streaming = true;
    velocity.fill(v);
  }

  // active: STOP_CMD_STOP, else STOP_CMD_CLEAR_OWN.
  msg::StopRequest stop_request(const char* source, bool active, const char* detail,
                                msg::StopReason reason = msg::STOP_OPERATOR) {
    return stop_command(source, active ? msg::STOP_CMD_STOP : msg::STOP_CMD_CLEAR_OWN, detail, reason);
  }
  msg::StopRequest stop_command(const char* source, msg::StopCommand command, const char* detail,
                                msg::StopReason reason = msg::STOP_OPERATOR) {
    msg::StopRequest r;
    r.header().stamp_ns(kWall0 + t);
    r.header().source(source);
    r.command(command);
    r.reason(reason);
    r.detail(detail);
    return r;
  }
  void reset() { master.on_stop_request(stop_command("operator", msg::STOP_CMD_RESET, "reset"), t); }

  bool booted() { return master.boot_status() == BootStatus::kReady; }
  bool all_in(canopen::Cia402State s) {
    for (std::size_t i = 0; i < 7; ++i) {
      if (master.axis_state(i) != s) return false;
    }
    return true;
  }
  // Boot, then the operator's reset (the servo starts stopped until it: ServoMaster); the
  // start's stop event is dropped from `stops`.
  bool boot_and_reset() {
    if (!run_until([&] { return booted(); }, 3.0)) return false;
    reset();
    exchange();
    stops.clear();
    return true;
  }
  bool boot_and_enable(double v = 0.0) {
    if (!boot_and_reset()) return false;
    stream(v);
    return run_until([&] { return master.following(); }, 2.0);
  }
};

}  // namespace dtr::joint_servo::testing
