// The seven emulated CiA 402 drives wired to the world: the simulator's loop pumps the
// virtual CAN bus (frames in, SYNC-driven PDOs out), reads each drive's commanded velocity
// (CSV target, quick-stop ramp, or nothing when it is not powered) for the physics, and
// feeds back the measured position, velocity and effort. Lost CAN frames, drive faults,
// silent drives and frozen feedback (stale joint states) from the scenario.
#include "dtr/sim/emulated_device.hpp"

#if DTR_SIM_HAVE_DRIVES
#include <array>
#include <vector>

#include "dtr/canopen/bus_address.hpp"
#include "dtr/canopen/can_transport.hpp"
#include "dtr/canopen/udp_multicast_transport.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/sim_drives/sim_drive_bus.hpp"
#include "dtr/sim_drives/sim_drive_config.hpp"

namespace dtr::sim {
namespace {

using canopen::CanFrame;
using canopen::TransportStatus;

// The drive of each axis, in JointState order.
constexpr std::array<const char*, 7> kAxisNames = {"wheel_1", "wheel_2", "wheel_3", "q1",
                                                   "q2",      "q3",      "q4"};

class DriveDevices final : public EmulatedDevice {
 public:
  DriveDevices(const SimNodeConfig& c, std::uint64_t seed) {
    sim_drives::SimDrivesConfig cfg = sim_drives::SimDrivesConfig::load(c.drives_config);
    if (!c.drives_bus.empty()) {
      if (cfg.buses.empty()) cfg.buses.push_back(c.drives_bus);
      else cfg.buses[0] = c.drives_bus;
    }
    buses_.resize(cfg.buses.size());
    for (std::size_t b = 0; b < cfg.buses.size(); ++b) {
      std::vector<sim_drives::SimDriveConfig> on_bus;
      for (const auto& d : cfg.drives)
        if (d.bus == static_cast<int>(b)) on_bus.push_back(d);
      buses_[b].address = cfg.buses[b];
      buses_[b].transport = canopen::open_transport(canopen::BusAddress::parse(cfg.buses[b]));
      buses_[b].drives = std::make_unique<sim_drives::SimDriveBus>(on_bus, seed + b);
      buses_[b].udp = dynamic_cast<canopen::UdpMulticastTransport*>(buses_[b].transport.get());
      buses_[b].pending.resize(kPending);
    }
    for (std::size_t a = 0; a < kAxisNames.size(); ++a) {
      for (Bus& b : buses_) {
        if (sim_drives::SimDrive* d = b.drives->find(kAxisNames[a])) {
          axis_[a] = {&b, d};
          d->set_external_dynamics(true);
        }
      }
      if (axis_[a].drive == nullptr)
        throw ConfigError(c.drives_config + ": no drive named '" + kAxisNames[a] +
                          "' (the simulator needs wheel_1..3 and q1..q4)");
    }
  }
  const char* name() const noexcept override { return "drives"; }

  // Frames reach the drives at the simulated time they were sent, not when the simulator
  // happens to read them: when dtr-sim falls behind real time it catches up in a burst of
  // steps, and a burst's first step finds every frame sent meanwhile. Delivered all at that
  // step, the drives' consumer of the master heartbeat (0x1016) would see the heartbeats up
  // to 20 ms early and trip although the master was on time; a real drive has no such clock.
  // The virtual bus carries the sender's send time (python-can's timestamp, wall clock, this
  // machine); a frame is delivered at the first step at or after it (never later than when it
  // was read: a frame cannot come from the future). `now_ns` is on the monotonic clock.
  void before_step(std::int64_t now_ns, DriveCommand& command) noexcept override {
    const std::int64_t mono = monotonic_ns();
    const std::int64_t wall_to_mono = mono - wall_time_ns();
    for (Bus& b : buses_) {
      CanFrame f;
      for (int guard = 0; guard < 4096; ++guard) {
        const TransportStatus st = b.transport->receive(f);
        if (st == TransportStatus::kWouldBlock) break;
        if (st == TransportStatus::kError) {
          ++errors_;
          break;
        }
        if (st == TransportStatus::kMalformed) continue;
        std::int64_t due = now_ns;
        if (b.udp != nullptr) {
          const double sent = b.udp->last_timestamp();  // s, wall clock
          if (sent > 0.0 && sent < 1e11) due = std::min(mono, static_cast<std::int64_t>(sent * 1e9) + wall_to_mono);
        }
        if (b.count == kPending) {  // full: deliver the oldest now
          b.drives->on_frame(b.pending[b.head].frame, now_ns);
          b.head = (b.head + 1) % kPending;
          --b.count;
        }
        b.pending[(b.head + b.count) % kPending] = Pending{due, f};
        ++b.count;
      }
      while (b.count > 0 && b.pending[b.head].due <= now_ns) {
        b.drives->on_frame(b.pending[b.head].frame, now_ns);
        b.head = (b.head + 1) % kPending;
        --b.count;
      }
      b.drives->step(now_ns);
      flush(b);
    }
    for (std::size_t a = 0; a < axis_.size(); ++a) {
      const sim_drives::SimDrive& d = *axis_[a].drive;
      command.enabled[a] = d.power_enabled();
      command.velocity[a] = d.commanded_velocity();
      command.stop_ramp[a] = d.stop_ramp_active();
    }
    command.drives_model_faults = true;
  }

  void after_step(std::int64_t, const WorldOutput& out) noexcept override {
    for (std::size_t a = 0; a < axis_.size(); ++a)
      axis_[a].drive->set_feedback(out.joint_position[a], out.joint_velocity[a], out.joint_effort[a]);
  }

  void apply_faults(std::int64_t now_ns, const ActiveFaults& f) noexcept override {
    if (f.can_loss_probability != loss_) {
      loss_ = f.can_loss_probability;
      for (Bus& b : buses_) b.drives->set_loss(loss_, loss_);
    }
    for (std::size_t a = 0; a < axis_.size(); ++a) {
      const bool silent = ((f.drive_silent_mask >> a) & 1u) != 0;
      if (silent != axis_[a].drive->silent()) axis_[a].drive->set_silent(silent);
      const bool stale = ((f.drive_stale_mask >> a) & 1u) != 0;
      if (stale != axis_[a].drive->feedback_frozen()) axis_[a].drive->set_feedback_frozen(stale);
      const bool on = ((f.drive_fault_mask >> a) & 1u) != 0;
      if (on == faulted_[a]) continue;
      faulted_[a] = on;
      Bus& b = *axis_[a].bus;
      if (on) {
        axis_[a].drive->inject_fault(now_ns, b.drives->out(), f.drive_error_code[a], true);
      } else {
        axis_[a].drive->clear_fault();  // the cause is gone: a fault reset now succeeds
      }
      flush(b);
    }
  }

  std::string describe() const override {
    std::string s = "CiA 402 drives:";
    for (const Bus& b : buses_) s += " " + b.address + " (" + std::to_string(b.drives->size()) + " drives)";
    return s;
  }
  std::uint64_t errors() const noexcept override { return errors_; }

 private:
  struct Pending {
    std::int64_t due = 0;  // the simulated (monotonic) time it was sent
    CanFrame frame;
  };
  static constexpr std::size_t kPending = 8192;  // > 1 s of the bus's frames
  struct Bus {
    std::string address;
    std::unique_ptr<canopen::CanTransport> transport;
    std::unique_ptr<sim_drives::SimDriveBus> drives;
    canopen::UdpMulticastTransport* udp = nullptr;  // the virtual bus: frames carry their send time
    std::vector<Pending> pending;                    // a ring, in arrival order
    std::size_t head = 0, count = 0;
  };
  struct Axis {
    Bus* bus = nullptr;
    sim_drives::SimDrive* drive = nullptr;
  };
  void flush(Bus& b) noexcept {
    CanFrame f;
    while (b.drives->out().pop(f)) {
      if (b.transport->send(f) != TransportStatus::kOk) ++errors_;
    }
  }
  std::vector<Bus> buses_;
  std::array<Axis, 7> axis_{};
  std::array<bool, 7> faulted_{};
  double loss_ = 0.0;
  std::uint64_t errors_ = 0;
};

}  // namespace

bool have_drive_devices() noexcept { return true; }
std::unique_ptr<EmulatedDevice> make_drive_devices(const SimNodeConfig& c, std::uint64_t seed) {
  return std::make_unique<DriveDevices>(c, seed);
}

}  // namespace dtr::sim

#else

#include "dtr/common/config.hpp"

namespace dtr::sim {
bool have_drive_devices() noexcept { return false; }
std::unique_ptr<EmulatedDevice> make_drive_devices(const SimNodeConfig&, std::uint64_t) {
  throw ConfigError(
      "the emulated CiA 402 drives are not in this build (components/sim_drives missing); run "
      "with --no-drives or set devices.drives.enabled: false");
}
}  // namespace dtr::sim

#endif
