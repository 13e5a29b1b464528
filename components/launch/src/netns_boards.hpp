#pragma once
// `dtr-launch lesson --boards netns`: the robot's deployment rehearsed on one machine. One
// network namespace per board of deploy/sim-robot.yaml plus one for the operator (this
// launcher: the lesson observer, the simulated teacher, the probe), each with a veth into a
// bridge that lives in its own namespace (the robot's switch), addresses NET.x/24 (NET =
// 10.74.<pid % 256>), `lo` up and a multicast route. Nothing is added to the machine's own
// namespace: removing the namespaces removes everything (on every exit path; names
// dtr<pid>-*, so parallel runs do not collide; a later run removes those of a dead pid).
// Each board's processes are started by `ip netns exec dtr<pid>-BOARD dtr-launch
// deploy/sim-robot.yaml --board BOARD` (the lesson's supervisor runs those three), with the
// board's Fast DDS profile written into the run folder (qos/robot-BOARD.xml, from the
// addresses, by make_network_profiles). `--cut-link BOARD@T:D` takes the board's port on the
// bridge down at T s after the lesson's first figure event for D s (the cable pulled: the
// board keeps its address and routes, its peers become unreachable).
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtr/common/dds.hpp"
#include "dtr/launch/deployment.hpp"

namespace dtr::launch {

struct LinkCut {
  std::string board;
  double t_s = 0.0;   // after the lesson's first figure event
  double d_s = 0.0;
};

// "BOARD@T:D"; throws dtr::ConfigError naming the text and the allowed form.
LinkCut parse_link_cut(const std::string& text);

struct NetnsOptions {
  std::string deploy;                          // deploy/sim-robot.yaml
  std::string out;                             // run folder (qos/ goes there)
  std::string launcher;                        // this dtr-launch
  std::string qos_template;                    // config/qos/robot.xml
  std::map<std::string, std::string> vars;     // the lesson's variables (BIN, CONFIG, OUT, ...)
  std::vector<LinkCut> cuts;
  int domain = 0;
};

// What a cut did, as summary.json's link_cuts holds it.
struct LinkCutResult {
  LinkCut cut;
  bool done = false;
  double down_at_s = -1.0, up_at_s = -1.0;     // lesson clock (s since the first figure event)
  double stop_latency_ms = -1.0;               // servo: last command received -> its stop
  // The longest write() of any writer of any board (health: write_block_period_ms, and
  // write_block_max_ms when it rose) from the cut to the next cut or the end of the run.
  double max_write_block_ms = -1.0;
  std::string max_write_block_component;
  double rediscovery_s = -1.0;                 // link back -> the board's data at the operator
  double reset_after_s = -1.0;                 // link back -> the operator's reset
  double cleared_after_s = -1.0;               // link back -> the servo's stop cleared
  bool resumed = false;                        // cleared after the reset, then figures again
  std::string stop_detail;
};

class NetnsBoards {
 public:
  // "" when this process may create network namespaces, else why not (tests skip with it).
  static std::string unavailable_reason();

  // Creates the namespaces, the bridge, the addresses and the profiles; throws
  // dtr::ConfigError (bad deployment, unknown board in a cut) or std::runtime_error (an `ip`
  // command failed: its command line and output), after removing what it made.
  explicit NetnsBoards(const NetnsOptions& o);
  ~NetnsBoards();
  NetnsBoards(const NetnsBoards&) = delete;
  NetnsBoards& operator=(const NetnsBoards&) = delete;

  // The deployment the lesson's supervisor runs: one board launcher per board.
  const Deployment& deployment() const noexcept { return outer_; }
  // The operator's profile (whitelist: the operator's address on the bridge).
  const std::string& operator_qos() const noexcept { return operator_qos_; }
  // Moves the calling thread (call before any other thread exists) into the operator's
  // namespace: every thread and participant made afterwards lives there.
  void enter_operator_namespace();
  // The probe: its own participant (wrench, joint state/command, health, stops, figure
  // events) and the link cuts, on its own thread.
  void start_probe();
  void stop_probe() noexcept;
  // The simulated teacher waits for a cut link to be back and its data to flow before it
  // resets (a reset sent into a cut would be delivered late, on the heal).
  bool operator_may_reset() const noexcept;
  // Adds "boards", "operator", "write_block_max_ms", "link_cuts", "wrench_latency_us" to
  // the run's summary.json.
  void add_summary(nlohmann::ordered_json& summary) const;
  // Every line of the boards' output (the lesson's supervisor writer): the servo's own log
  // of its stop ("STOP (stale_input): no joint command for N ms"), which a cut link may keep
  // from dtr/safety/stop (its latched sample replaced by the clear before the repair).
  void on_output(const std::string& text);
  // One line per cut for the terminal.
  std::vector<std::string> describe_cuts() const;
  // Removes the namespaces (also done by the destructor; idempotent).
  void remove() noexcept;

 private:
  void probe_loop() noexcept;
  double lesson_clock() const noexcept;

  NetnsOptions o_;
  std::string prefix_;                       // dtr<pid>
  std::string net_;                          // 10.74.k
  std::string operator_address_;
  std::string operator_qos_;
  Deployment sim_;                           // deploy/sim-robot.yaml, expanded
  Deployment outer_;
  std::vector<std::string> namespaces_;      // made (to remove)
  std::string switch_ns_;
  std::map<std::string, std::string> port_;  // board -> its port on the bridge (switch ns)
  std::map<std::string, std::string> board_of_component_;  // health component -> board

  std::unique_ptr<Participant> participant_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex m_;
  std::vector<LinkCutResult> results_;
  std::atomic<std::int64_t> t0_wall_ns_{0};  // first figure event
  std::atomic<bool> reset_blocked_{false};
  std::map<std::string, double> write_block_ms_;   // component -> write_block_max_ms (since start)
  std::vector<double> latency_us_;
  std::vector<std::pair<std::int64_t, double>> servo_stop_logs_;   // wall ns, ms without a command                 // wrench: source -> reception at the operator
  bool removed_ = false;
};

// For `dtr-launch lesson --boards netns`: checks the machine allows namespaces (else throws
// dtr::ConfigError with the reason), parses the cuts, makes the boards from `deploy` ("" =
// ROOT/deploy/sim-robot.yaml) and moves the calling thread into the operator's namespace.
std::unique_ptr<NetnsBoards> make_netns_boards(const std::string& deploy, const std::vector<std::string>& cuts,
                                               int domain, const std::string& root, const std::string& bin,
                                               const std::string& out,
                                               const std::map<std::string, std::string>& vars);

}  // namespace dtr::launch
