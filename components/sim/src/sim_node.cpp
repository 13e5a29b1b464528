#include "sim_node.hpp"

#include <atomic>
#include <csignal>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

#include "dtr/common/identity.hpp"
#include "dtr/common/config.hpp"
#include "dtr/common/dds.hpp"
#include "dtr/common/health_counters.hpp"
#include "dtr/common/health_reporter.hpp"
#include "dtr/common/log.hpp"
#include "dtr/common/periodic_loop.hpp"
#include "dtr/common/robot_model.hpp"
#include "dtr/sim/emulated_device.hpp"
#include "dtr/sim/sim_node_config.hpp"
#include "dtr/sim/student_store.hpp"
#include "dtr/sim/world.hpp"

namespace dtr::sim {

std::string student_profile_path(const std::string& student) {
  if (student.size() > 5 && student.substr(student.size() - 5) == ".yaml") return student;
  return default_config_path("students/" + student + ".yaml");
}

std::string default_students_dir() {
  if (const char* d = std::getenv("DTR_STUDENTS_DIR"); d != nullptr && *d != '\0') return d;
  return "run/students";
}

namespace {

// SIGUSR1: the scenario's trigger (clock: trigger), set by the handler, taken by the loop.
std::atomic<bool> g_trigger{false};
extern "C" void on_trigger_signal(int) { g_trigger.store(true); }

// Saves the student's memory off the real-time loop (the newest copy wins).
class AsyncSaver {
 public:
  AsyncSaver(StudentStore store, std::string student)
      : store_(std::move(store)), student_(std::move(student)), thread_([this] { loop(); }) {}
  ~AsyncSaver() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  void request(const StudentMemory& memory) noexcept {
    {
      std::lock_guard<std::mutex> l(m_);
      pending_ = memory;
      has_ = true;
    }
    cv_.notify_one();
  }
  // Synchronous (at exit); throws.
  void save_now(const StudentMemory& memory) {
    std::lock_guard<std::mutex> l(io_);
    store_.save(student_, memory);
  }
  std::uint64_t failures() const noexcept { return failures_.load(); }

 private:
  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (true) {
      cv_.wait(l, [this] { return stop_ || has_; });
      if (has_) {
        StudentMemory m = pending_;
        has_ = false;
        l.unlock();
        try {
          std::lock_guard<std::mutex> io(io_);
          store_.save(student_, m);
        } catch (const std::exception& e) {
          ++failures_;
          spdlog::error("cannot save the student's memory: {}", e.what());
        }
        l.lock();
        continue;
      }
      if (stop_) return;
    }
  }
  StudentStore store_;
  std::string student_;
  std::mutex m_, io_;
  std::condition_variable cv_;
  StudentMemory pending_{};
  bool has_ = false;
  bool stop_ = false;
  std::atomic<std::uint64_t> failures_{0};
  std::thread thread_;
};

void parse_ft_port(const std::string& text, SimNodeConfig& c) {
  if (text.empty()) return;
  const auto colon = text.find(':');
  try {
    c.ft_udp_port = std::stoi(text.substr(0, colon));
    if (colon != std::string::npos) c.ft_tcp_port = std::stoi(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw ConfigError("--ft-port '" + text + "': expected UDP_PORT[:TCP_PORT]");
  }
  if (c.ft_udp_port < 0 || c.ft_udp_port > 65535 || c.ft_tcp_port > 65535)
    throw ConfigError("--ft-port '" + text + "': ports are 0..65535");
}

void apply_lrf_port(const std::string& item, SimNodeConfig& c) {
  const auto eq = item.find('=');
  if (eq == std::string::npos) throw ConfigError("--lrf-port '" + item + "': expected FRAME=PORT");
  const std::string frame = item.substr(0, eq);
  int port = -1;
  try {
    port = std::stoi(item.substr(eq + 1));
  } catch (const std::exception&) {
  }
  if (port < 0 || port > 65535) throw ConfigError("--lrf-port '" + item + "': port 0..65535");
  for (auto& m : c.lrfs) {
    if (m.frame == frame) {
      m.port = static_cast<std::uint16_t>(port);
      return;
    }
  }
  throw ConfigError("--lrf-port '" + item + "': no sensor '" + frame + "' in " + c.source);
}

class SimNode final : public Component {
 public:
  explicit SimNode(const SimRunOptions& o) : o_(o) {}
  const char* name() const noexcept override { return "sim"; }

  void configure() override {
    start_wall_ns_ = wall_time_ns();
    cfg_ = SimNodeConfig::load_file(o_.common.config);
    if (o_.seed >= 0) cfg_.physics.seed = static_cast<std::uint64_t>(o_.seed);
    if (!o_.bus.empty()) cfg_.drives_bus = o_.bus;
    parse_ft_port(o_.ft_port, cfg_);
    for (const auto& p : o_.lrf_ports) apply_lrf_port(p, cfg_);
    cfg_.validate();

    profile_ = StudentProfile::load_file(student_profile_path(o_.student));
    store_dir_ = o_.students_dir.empty() ? default_students_dir() : o_.students_dir;
    StudentStore store(store_dir_);
    StudentMemory memory;
    const bool known = !o_.fresh_student && store.load(profile_.name, memory);
    memory.runs += 1;
    spdlog::info("student {} ({}): {}", profile_.name, student_profile_path(o_.student),
                 known ? "continues from " + store.path_for(profile_.name) + " (" +
                             std::to_string(memory.total_practices) + " practices so far)"
                       : "a new student (memory: " + store.path_for(profile_.name) + ")");
    Scenario scenario;
    if (!o_.scenario.empty()) scenario = Scenario::load_file(o_.scenario);
    for (const auto& e : o_.events) scenario.add_item(e);
    if (!scenario.empty()) spdlog::info("scenario: {}", scenario.describe());

    model_ = std::make_unique<RobotModel>(RobotModel::load(cfg_.physics.urdf));
    world_ = std::make_unique<World>(*model_, cfg_.physics, profile_, memory, scenario);
    saver_ = std::make_unique<AsyncSaver>(store, profile_.name);
    saver_->request(world_->memory());  // the run count, and the file exists from the start

    participant_ = std::make_unique<Participant>(o_.common.dds(identity::kSim));
    truth_writer_ = participant_->make_writer<msg::SimGroundTruth>(topics::kSimTruth);
    figure_reader_ = participant_->make_reader<msg::FigureEvent>(topics::kFigureEvent);
    health_ = std::make_unique<HealthReporter>(*participant_, identity::kSim, 1.0 / cfg_.physics.step_s,
                                               cfg_.health_period_s);
    // The health counters on dtr/health (names relied on by tools and docs).
    using C = HealthCounter<SimNode>;
    static const C kHealthCounters[] = {
        {"steps", [](const SimNode& n) noexcept { return static_cast<double>(n.health_steps_); }},
        {"overruns", [](const SimNode& n) noexcept { return static_cast<double>(n.health_overruns_); }},
        {"figures", [](const SimNode& n) noexcept { return static_cast<double>(n.world_->partner().figure_count()); }},
        {"device_errors", [](const SimNode& n) noexcept { return static_cast<double>(n.health_device_errors_); }},
        {"sim_time_s", [](const SimNode& n) noexcept { return static_cast<double>(n.world_->time()); }},
    };
    health_counters_ = HealthCounters<SimNode>(kHealthCounters);
    health_counters_.register_on(*health_);

    const std::uint64_t seed = cfg_.physics.seed;
    if (cfg_.ft_enabled && !o_.no_ft) devices_.push_back(make_ft_device(cfg_));
    if (cfg_.drives_enabled && !o_.no_drives) devices_.push_back(make_drive_devices(cfg_, seed));
    if (cfg_.lrf_enabled && !o_.no_lrf)
      devices_.push_back(make_lrf_devices(cfg_, profile_.leg_radius_m, seed));
  }

  void activate() override {
    struct sigaction sa {};
    sa.sa_handler = on_trigger_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGUSR1, &sa, nullptr);
    for (const auto& d : devices_) std::printf("dtr-sim: %s\n", d->describe().c_str());
    if (devices_.empty()) std::printf("dtr-sim: no emulated devices (physics and truth only)\n");
    std::printf("dtr-sim: student %s, step %.4f s, truth on %s at %.0f Hz\n", profile_.name.c_str(),
                cfg_.physics.step_s, topics::kSimTruth.name, cfg_.truth_rate_hz);
    std::fflush(stdout);
    health_->set_state(msg::LC_ACTIVE);
  }

  int run() override {
    const double dt = cfg_.physics.step_s;
    const auto dt_ns = static_cast<std::int64_t>(dt * 1e9 + 0.5);
    const auto truth_every = static_cast<std::uint64_t>(
        std::max(1.0, std::round(1.0 / (cfg_.truth_rate_hz * dt))));
    const auto warn_ns = static_cast<std::int64_t>(cfg_.overrun_warn_ms * 1e6);
    PeriodicLoop loop(dt);
    const std::int64_t start_ns = monotonic_ns();
    std::int64_t base_ns = start_ns;  // monotonic time of step 0 (moves on after a resync)
    std::uint64_t k = 0, overruns = 0;
    DriveCommand command;
    for (auto& v : command.velocity) v = 0.0;
    while (!StopSignal::requested()) {
      const std::int64_t now = loop.wait_next();
      handle_figure_events();
      if (g_trigger.exchange(false) && !world_->triggered()) {
        world_->trigger();
        spdlog::info("scenario triggered (SIGUSR1) at sim time {:.3f} s", world_->time());
      }
      // Catch up with the wall clock, at most 20 steps per wake-up; far behind: resync.
      std::int64_t due = (now - base_ns) / dt_ns;
      if (static_cast<std::int64_t>(k) + 20 < due && (due - static_cast<std::int64_t>(k)) * dt_ns > warn_ns) {
        ++overruns;
        if (overruns <= 20)
          spdlog::warn("fell {:.1f} ms behind real time at sim time {:.3f} s (the process did not run): "
                       "resynchronised, the devices were silent meanwhile",
                       static_cast<double>((due - static_cast<std::int64_t>(k)) * dt_ns) * 1e-6, world_->time());
        base_ns = now - static_cast<std::int64_t>(k) * dt_ns;
        due = static_cast<std::int64_t>(k) + 1;
      }
      int burst = 0;
      while (static_cast<std::int64_t>(k) < due && burst < 20) {
        const std::int64_t t_ns = base_ns + static_cast<std::int64_t>(k) * dt_ns;
        for (auto& d : devices_) d->before_step(t_ns, command);
        const WorldOutput& out = world_->step(command);
        for (auto& d : devices_) {
          d->after_step(t_ns, out);
          d->apply_faults(t_ns, out.faults);
        }
        ++k;
        ++burst;
        if (k % truth_every == 0) publish_truth(out);
      }
      std::uint64_t device_errors = 0;
      for (const auto& d : devices_) device_errors += d->errors();
      health_steps_ = k;
      health_overruns_ = overruns;
      health_device_errors_ = device_errors;
      health_counters_.publish(*health_, *this);
      const double elapsed = static_cast<double>(now - start_ns) * 1e-9;
      health_->set_loop_rate(elapsed > 0.0 ? static_cast<double>(k) / elapsed : 0.0);
      health_->maybe_publish(wall_time_ns());
      if (o_.duration_s > 0.0 && world_->time() >= o_.duration_s) break;
      if (lesson_ended_ && o_.exit_on_lesson_end) break;
    }
    const LoopStatistics ls = loop.statistics();
    spdlog::info("{} steps, {:.1f} s simulated, {} resyncs, {} figures heard; wake-ups: mean period "
                 "{:.3f} ms, max lateness {:.1f} ms, {} overruns",
                 k, world_->time(), overruns, world_->partner().figure_count(), ls.mean_period_s * 1e3,
                 ls.max_lateness_s * 1e3, ls.overruns);
    return 0;
  }

  void deactivate() noexcept override {
    devices_.clear();  // stops the device threads, closes the sockets
    try {
      if (world_ && saver_) {
        saver_->save_now(world_->memory());
        spdlog::info("student {} saved: {} practices in all ({})", profile_.name,
                     world_->memory().total_practices, StudentStore(store_dir_).path_for(profile_.name));
      }
    } catch (const std::exception& e) {
      spdlog::error("cannot save the student's memory: {}", e.what());
    }
    saver_.reset();
  }

 private:
  void handle_figure_events() noexcept {
    msg::FigureEvent e;
    while (figure_reader_.take(e)) {
      // Transient-local history from before this simulator started is not the present.
      if (e.header().stamp_ns() < start_wall_ns_ - 500'000'000) continue;
      const auto f = static_cast<FigureId>(e.figure());
      switch (e.kind()) {
        case msg::FIGURE_START: world_->figure_start(f, e.duration_s()); break;
        case msg::FIGURE_END:
          if (world_->figure_end(f)) saver_->request(world_->memory());
          break;
        case msg::LESSON_END: lesson_ended_ = true; break;
        default: break;
      }
    }
  }

  void publish_truth(const WorldOutput& o) noexcept {
    msg::SimGroundTruth& t = truth_;
    t.header().stamp_ns(wall_time_ns());
    t.sim_time_s(o.time_s);
    for (std::size_t i = 0; i < 3; ++i) {
      t.robot_pose()[i] = o.robot_pose[i];
      t.robot_twist()[i] = o.robot_twist[i];
      t.student_pose()[i] = o.student_pose[i];
      t.student_twist()[i] = o.student_twist[i];
      t.contact_force()[i] = o.contact_force[i];
    }
    for (std::size_t i = 0; i < 7; ++i) {
      t.joint_position()[i] = o.joint_position[i];
      t.joint_velocity()[i] = o.joint_velocity[i];
    }
    for (std::size_t i = 0; i < 2; ++i) {
      t.left_leg()[i] = o.left_leg[i];
      t.right_leg()[i] = o.right_leg[i];
    }
    t.figure(static_cast<msg::Figure>(o.figure));
    t.figure_index(o.figure_index);
    if (const char* err = truth_writer_.write(t)) {
      if (!truth_error_logged_) spdlog::warn("dtr/sim/truth not written: {}", err);
      truth_error_logged_ = true;
    }
  }

  SimRunOptions o_;
  SimNodeConfig cfg_;
  StudentProfile profile_;
  std::string store_dir_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<World> world_;
  std::unique_ptr<AsyncSaver> saver_;
  std::unique_ptr<Participant> participant_;
  Writer<msg::SimGroundTruth> truth_writer_;
  Reader<msg::FigureEvent> figure_reader_;
  std::unique_ptr<HealthReporter> health_;
  HealthCounters<SimNode> health_counters_;
  std::uint64_t health_steps_ = 0, health_overruns_ = 0, health_device_errors_ = 0;  // of the run loop
  std::vector<std::unique_ptr<EmulatedDevice>> devices_;
  msg::SimGroundTruth truth_{};
  std::int64_t start_wall_ns_ = 0;
  bool lesson_ended_ = false;
  bool truth_error_logged_ = false;
};

}  // namespace

int run_sim_node(const SimRunOptions& options) {
  SimNode node(options);
  return run_component(node);
}

}  // namespace dtr::sim
