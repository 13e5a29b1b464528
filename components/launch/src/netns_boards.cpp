#include "netns_boards.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dtr/common/config.hpp"
#include "dtr/launch/network_profiles.hpp"

namespace fs = std::filesystem;

namespace dtr::launch {
namespace {

std::string ip_path() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

// Runs `ip ARGS` (arguments are names and addresses we made: no shell quoting needed);
// returns its exit status, `out` its output.
int ip(const std::string& args, std::string* out = nullptr) {
  static const std::string exe = ip_path();
  if (exe.empty()) {
    if (out) *out = "ip (iproute2) not found";
    return 127;
  }
  const std::string cmd = exe + " " + args + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  if (f == nullptr) {
    if (out) *out = std::string("popen: ") + std::strerror(errno);
    return 127;
  }
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, f) != nullptr) text += buf;
  const int st = ::pclose(f);
  if (out) *out = text;
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

void ip_or_throw(const std::string& args) {
  std::string out;
  if (ip(args, &out) != 0) {
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    throw std::runtime_error("network namespaces: `ip " + args + "` failed: " + out);
  }
}

std::int64_t now_ns() noexcept { return wall_time_ns(); }

std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "null";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

bool pid_alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

// Namespaces dtr<pid>-* of launchers that died without removing them (SIGKILL).
void remove_stale_namespaces() {
  DIR* d = ::opendir("/run/netns");
  if (d == nullptr) return;
  std::vector<std::string> stale;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.rfind("dtr", 0) != 0) continue;
    const auto dash = n.find('-');
    if (dash == std::string::npos || dash <= 3) continue;
    const std::string digits = n.substr(3, dash - 3);
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string role = n.substr(dash + 1);
    if (role != "sw" && role != "op" && role != "base" && role != "control" && role != "head") continue;
    if (!pid_alive(std::stol(digits))) stale.push_back(n);
  }
  ::closedir(d);
  for (const auto& n : stale) ip("netns del " + n);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

LinkCut parse_link_cut(const std::string& text) {
  const auto at = text.find('@');
  const auto colon = text.find(':', at == std::string::npos ? 0 : at);
  const std::string form = "--cut-link '" + text + "': expected BOARD@T:D (seconds after the first figure event, "
                           "seconds down), e.g. base@20:3";
  if (at == std::string::npos || at == 0 || colon == std::string::npos) throw ConfigError(form);
  LinkCut c;
  c.board = text.substr(0, at);
  try {
    std::size_t n1 = 0, n2 = 0;
    const std::string ts = text.substr(at + 1, colon - at - 1), ds = text.substr(colon + 1);
    c.t_s = std::stod(ts, &n1);
    c.d_s = std::stod(ds, &n2);
    if (n1 != ts.size() || n2 != ds.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw ConfigError(form);
  }
  if (!(c.t_s >= 0.0 && c.t_s <= 3600.0)) throw ConfigError(form + "; T allowed 0..3600");
  if (!(c.d_s > 0.0 && c.d_s <= 600.0)) throw ConfigError(form + "; D allowed (0, 600]");
  return c;
}

std::string NetnsBoards::unavailable_reason() {
  if (::geteuid() != 0) return "network namespaces need root (ip netns add)";
  if (ip_path().empty()) return "ip (iproute2) is not installed";
  const std::string probe = "dtr" + std::to_string(::getpid()) + "-probe";
  std::string out;
  if (ip("netns add " + probe, &out) != 0) return "ip netns is not permitted here: " + out;
  ip("netns del " + probe);
  return "";
}

NetnsBoards::NetnsBoards(const NetnsOptions& o) : o_(o) {
  prefix_ = "dtr" + std::to_string(::getpid());
  net_ = "10.74." + std::to_string(::getpid() % 250 + 1);
  operator_address_ = net_ + ".200";
  const fs::path qos_dir = fs::path(o.out) / "qos";
  std::map<std::string, std::string> vars = o.vars;
  vars.erase("QOS");   // per board: ${QOS_DIR}/robot-${BOARD}.xml (deploy/sim-robot.yaml)
  vars["NET"] = net_;
  vars["QOS_DIR"] = qos_dir.string();
  vars["DOMAIN"] = std::to_string(o.domain);
  sim_ = Deployment::load_file(o.deploy, vars);
  for (const auto& c : o.cuts)
    if (sim_.board(c.board) == nullptr) {
      std::string known;
      for (const auto& b : sim_.boards) known += (known.empty() ? "" : ", ") + b;
      throw ConfigError("--cut-link " + c.board + "@...: " + o.deploy + " has no board '" + c.board + "'; boards: " + known);
    }
  for (const auto& c : o.cuts) {
    LinkCutResult r;
    r.cut = c;
    results_.push_back(r);
  }
  for (const auto& p : sim_.processes) {
    std::string n = p.name;
    std::replace(n.begin(), n.end(), '-', '_');
    board_of_component_[n] = p.board;
  }

  // The profiles: one per board from its address, and the operator's.
  std::ifstream in(o.qos_template);
  if (!in) throw ConfigError(o.qos_template + ": cannot read the QoS template");
  std::stringstream text;
  text << in.rdbuf();
  fs::create_directories(qos_dir);
  DiscoveryServer server;
  server.board = sim_.board("control") ? "control" : sim_.boards.front();
  for (const auto& [name, xml] : make_network_profiles(sim_, text.str(), o.qos_template, server)) {
    std::ofstream f(qos_dir / name);
    f << xml;
    if (!f) throw ConfigError((qos_dir / name).string() + ": cannot write");
  }
  operator_qos_ = (qos_dir / "robot-operator.xml").string();
  {
    std::ofstream f(operator_qos_);
    f << make_board_profile(text.str(), o.qos_template, {operator_address_}, "", nullptr);
    if (!f) throw ConfigError(operator_qos_ + ": cannot write");
  }

  remove_stale_namespaces();
  try {
    switch_ns_ = prefix_ + "-sw";
    ip_or_throw("netns add " + switch_ns_);
    namespaces_.push_back(switch_ns_);
    ip_or_throw("-n " + switch_ns_ + " link set lo up");
    ip_or_throw("-n " + switch_ns_ + " link add br0 type bridge forward_delay 0 mcast_snooping 0");
    ip_or_throw("-n " + switch_ns_ + " link set br0 up");
    std::vector<std::pair<std::string, std::string>> hosts;  // role, address
    for (const auto& b : sim_.board_specs) hosts.emplace_back(b.name, b.address);
    hosts.emplace_back("op", operator_address_);
    for (const auto& [role, address] : hosts) {
      const std::string ns = prefix_ + "-" + role;
      const std::string port = ("p-" + role).substr(0, 15);
      ip_or_throw("netns add " + ns);
      namespaces_.push_back(ns);
      ip_or_throw("-n " + switch_ns_ + " link add " + port + " type veth peer name eth0 netns " + ns);
      ip_or_throw("-n " + switch_ns_ + " link set " + port + " master br0");
      ip_or_throw("-n " + switch_ns_ + " link set " + port + " up");
      ip_or_throw("-n " + ns + " link set lo up");
      ip_or_throw("-n " + ns + " addr add " + address + "/24 dev eth0");
      ip_or_throw("-n " + ns + " link set eth0 up");
      ip_or_throw("-n " + ns + " route add 224.0.0.0/4 dev eth0");
      port_[role] = port;
    }
  } catch (...) {
    remove();
    throw;
  }

  // The lesson's supervisor: one board launcher per board, in the base board's order of the
  // file's `after` (base first: the simulator and the devices; the control board last).
  outer_.source = o.deploy + " (network namespaces " + prefix_ + "-*)";
  outer_.name = sim_.name;
  outer_.description = sim_.description;
  outer_.boards = sim_.boards;
  outer_.board_specs = sim_.board_specs;
  for (const auto& b : sim_.board_specs) {
    ProcessSpec s;
    s.board = b.name;
    s.name = b.name;
    s.command = ip_path();
    s.args = {"netns", "exec", prefix_ + "-" + b.name, o.launcher, o.deploy, "--board", b.name, "--color", "never"};
    for (const auto& [k, v] : vars) {
      s.args.push_back("--set");
      s.args.push_back(k + "=" + v);
    }
    std::string last;
    for (const auto& p : sim_.processes)
      if (p.board == b.name) last = p.name;
    s.ready_when = "started " + last;
    s.ready_timeout_s = 60.0;
    s.stop_timeout_s = 20.0;   // its own processes' stop timeouts (the recorder: 10 s)
    s.required = true;
    outer_.processes.push_back(s);
  }
  // Order: a board whose processes wait (`after`) for another board's start after it.
  for (auto& s : outer_.processes) {
    for (const auto& p : sim_.processes) {
      if (p.board != s.board) continue;
      for (const auto& a : p.after) {
        const ProcessSpec* dep = sim_.find(a);
        if (dep != nullptr && dep->board != s.board &&
            std::find(s.after.begin(), s.after.end(), dep->board) == s.after.end())
          s.after.push_back(dep->board);
      }
    }
  }
}

NetnsBoards::~NetnsBoards() { remove(); }

void NetnsBoards::remove() noexcept {
  stop_probe();
  if (removed_) return;
  removed_ = true;
  for (auto it = namespaces_.rbegin(); it != namespaces_.rend(); ++it) ip("netns del " + *it);
  namespaces_.clear();
}

void NetnsBoards::enter_operator_namespace() {
  const std::string path = "/run/netns/" + prefix_ + "-op";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": " + std::strerror(errno));
  const int r = ::setns(fd, CLONE_NEWNET);
  const int e = errno;
  ::close(fd);
  if (r != 0) throw std::runtime_error("setns " + path + ": " + std::strerror(e));
}

void NetnsBoards::start_probe() {
  DdsOptions dds;
  dds.domain = o_.domain;
  dds.qos_file = operator_qos_;
  dds.name = "netns-probe";
  participant_ = std::make_unique<Participant>(dds);
  reset_blocked_ = false;
  stop_ = false;
  thread_ = std::thread([this] { probe_loop(); });
}

void NetnsBoards::stop_probe() noexcept {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool NetnsBoards::operator_may_reset() const noexcept { return !reset_blocked_.load(); }

double NetnsBoards::lesson_clock() const noexcept {
  const std::int64_t t0 = t0_wall_ns_.load();
  return t0 == 0 ? -1.0 : static_cast<double>(now_ns() - t0) * 1e-9;
}

void NetnsBoards::probe_loop() noexcept {
  auto wrench = participant_->make_reader<msg::Wrench>(topics::kWrench);
  auto state = participant_->make_reader<msg::JointState>(topics::kJointState);
  auto command = participant_->make_reader<msg::JointCommand>(topics::kJointCommand);
  auto health = participant_->make_reader<msg::Health>(topics::kHealth);
  auto stops = participant_->make_reader<msg::StopRequest>(topics::kStop);
  // The operator's RESET travels on its own topic (docs/safety.md, docs/security.md).
  auto operator_stops = participant_->make_reader<msg::StopRequest>(topics::kOperatorStop);
  auto figures = participant_->make_reader<msg::FigureEvent>(topics::kFigureEvent);
  const std::int64_t started = now_ns();
  msg::Wrench w;
  msg::JointState js;
  msg::JointCommand jc;
  msg::Health h;
  msg::StopRequest sr;
  msg::FigureEvent fe;
  std::map<std::string, std::int64_t> last_seen;   // board -> wall ns of its latest data here
  std::vector<std::int64_t> down_ns(results_.size(), 0), up_ns(results_.size(), 0);
  std::vector<std::int64_t> reset_ns(results_.size(), 0), clear_ns(results_.size(), 0);
  struct WriteBlockWindow {
    std::map<std::string, double> baseline;   // component -> write_block_max_ms before the cut
  };
  std::vector<WriteBlockWindow> write_windows(results_.size());
  while (!stop_) {
    const std::int64_t now = now_ns();
    // Data of each board, as it arrives at the operator.
    eprosima::fastdds::dds::SampleInfo info;
    while (wrench.raw()->take_next_sample(&w, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      last_seen["base"] = now;
      const double us = static_cast<double>(info.reception_timestamp.to_ns() - info.source_timestamp.to_ns()) * 1e-3;
      std::lock_guard<std::mutex> l(m_);
      if (latency_us_.size() < 2'000'000 && us > -1e6 && us < 1e7) latency_us_.push_back(us);
    }
    while (state.take(js)) last_seen["base"] = now;
    while (command.take(jc)) last_seen["control"] = now;
    while (health.take(h)) {
      const std::string c = h.component_name().to_string();
      const auto b = board_of_component_.find(c);
      if (b != board_of_component_.end()) last_seen[b->second] = now;
      double since_start = -1.0, period = -1.0;
      for (const auto& k : h.counters()) {
        if (k.name().to_string() == "write_block_max_ms") since_start = k.value();
        if (k.name().to_string() == "write_block_period_ms") period = k.value();
      }
      if (since_start < 0.0) continue;
      std::lock_guard<std::mutex> l(m_);
      double& v = write_block_ms_[c];
      v = std::max(v, since_start);
      // Each cut's window: from the cut to the next cut (or the end of the run).
      for (std::size_t i = 0; i < results_.size(); ++i) {
        WriteBlockWindow& wb = write_windows[i];
        const bool before = down_ns[i] == 0;
        const bool after = i + 1 < results_.size() && down_ns[i + 1] != 0;
        if (before) {
          wb.baseline[c] = since_start;
          continue;
        }
        if (after) continue;
        // The reports the cut kept from the operator are lost, not their maximum: the
        // since-start figure rose past its value before the cut, the rise was in the window.
        const auto base = wb.baseline.find(c);
        double in_window = std::max(0.0, period);
        if (base == wb.baseline.end() || since_start > base->second) in_window = std::max(in_window, since_start);
        LinkCutResult& r = results_[i];
        if (in_window > r.max_write_block_ms) {
          r.max_write_block_ms = in_window;
          r.max_write_block_component = c;
        }
      }
    }
    while (figures.take(fe)) {
      if (fe.header().stamp_ns() < started - 1'000'000'000) continue;  // an older run's history
      if (t0_wall_ns_.load() == 0) t0_wall_ns_ = fe.header().stamp_ns();
      std::lock_guard<std::mutex> l(m_);
      for (std::size_t i = 0; i < results_.size(); ++i)
        if (clear_ns[i] != 0 && fe.header().stamp_ns() > clear_ns[i] && reset_ns[i] != 0 &&
            clear_ns[i] >= reset_ns[i])
          results_[i].resumed = true;
    }
    while (stops.take(sr)) {
      const std::string src = sr.header().source().to_string();
      const std::string detail = sr.detail().to_string();
      const std::int64_t s = sr.header().stamp_ns();
      std::lock_guard<std::mutex> l(m_);
      for (std::size_t i = 0; i < results_.size(); ++i) {
        LinkCutResult& r = results_[i];
        if (down_ns[i] == 0) continue;
        const bool servo = src.find("servo") != std::string::npos;
        const char* key = "no joint command for ";
        const auto k = detail.find(key);
        if (servo && sr.command() == msg::STOP_CMD_STOP && k != std::string::npos && r.stop_latency_ms < 0.0 &&
            s >= down_ns[i] - 100'000'000 && (up_ns[i] == 0 || s <= up_ns[i] + 5'000'000'000)) {
          r.stop_latency_ms = std::atof(detail.c_str() + k + std::strlen(key));
          r.stop_detail = detail;
        }
        if (up_ns[i] == 0) continue;
        if (sr.command() == msg::STOP_CMD_RESET && s >= up_ns[i] && reset_ns[i] == 0) {
          reset_ns[i] = s;
          r.reset_after_s = static_cast<double>(s - up_ns[i]) * 1e-9;
        }
        if (servo && sr.command() == msg::STOP_CMD_CLEAR_OWN && s >= up_ns[i] && clear_ns[i] == 0) {
          clear_ns[i] = s;
          r.cleared_after_s = static_cast<double>(s - up_ns[i]) * 1e-9;
        }
      }
    }
    while (operator_stops.take(sr)) {
      const std::int64_t s = sr.header().stamp_ns();
      if (sr.command() != msg::STOP_CMD_RESET) continue;
      std::lock_guard<std::mutex> l(m_);
      for (std::size_t i = 0; i < results_.size(); ++i) {
        if (up_ns[i] == 0 || s < up_ns[i] || reset_ns[i] != 0) continue;
        reset_ns[i] = s;
        results_[i].reset_after_s = static_cast<double>(s - up_ns[i]) * 1e-9;
      }
    }
    // The cuts, on the lesson's clock.
    const double el = lesson_clock();
    bool blocked = false;
    for (std::size_t i = 0; i < results_.size(); ++i) {
      LinkCutResult& r = results_[i];
      if (el < 0.0) break;
      const std::string& port = port_[r.cut.board];
      if (down_ns[i] == 0 && el >= r.cut.t_s) {
        ip("-n " + switch_ns_ + " link set " + port + " down");
        std::lock_guard<std::mutex> l(m_);
        down_ns[i] = now_ns();
        r.down_at_s = lesson_clock();
      } else if (down_ns[i] != 0 && up_ns[i] == 0 && el >= r.cut.t_s + r.cut.d_s) {
        ip("-n " + switch_ns_ + " link set " + port + " up");
        std::lock_guard<std::mutex> l(m_);
        up_ns[i] = now_ns();
        r.up_at_s = lesson_clock();
      }
      if (down_ns[i] != 0 && r.stop_latency_ms < 0.0) {
        std::lock_guard<std::mutex> l(m_);
        for (const auto& [at, ms] : servo_stop_logs_)
          if (at >= down_ns[i] - 100'000'000 && (up_ns[i] == 0 || at <= up_ns[i] + 5'000'000'000)) {
            r.stop_latency_ms = ms;
            r.stop_detail = "servo log: no joint command for " + num(ms, 0) + " ms";
            break;
          }
      }
      if (up_ns[i] != 0 && r.rediscovery_s < 0.0) {
        const auto it = last_seen.find(r.cut.board);
        if (it != last_seen.end() && it->second > up_ns[i]) {
          std::lock_guard<std::mutex> l(m_);
          r.rediscovery_s = static_cast<double>(it->second - up_ns[i]) * 1e-9;
        }
      }
      // The teacher waits: from the cut until 1 s after the board's data came back.
      if (down_ns[i] != 0 && (r.rediscovery_s < 0.0 ||
                              now < up_ns[i] + static_cast<std::int64_t>((r.rediscovery_s + 1.0) * 1e9)))
        blocked = true;
      if (r.rediscovery_s >= 0.0) r.done = true;
    }
    reset_blocked_ = blocked;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // A link still down at the end comes back (the namespaces go anyway).
  for (std::size_t i = 0; i < results_.size(); ++i)
    if (down_ns[i] != 0 && up_ns[i] == 0) ip("-n " + switch_ns_ + " link set " + port_[results_[i].cut.board] + " up");
  wrench = {};
  state = {};
  command = {};
  health = {};
  stops = {};
  figures = {};
  participant_.reset();
}

void NetnsBoards::on_output(const std::string& text) {
  const char* key = "STOP (stale_input): no joint command for ";
  const auto k = text.find(key);
  if (k == std::string::npos || text.find("[joint-servo]") == std::string::npos) return;
  std::lock_guard<std::mutex> l(m_);
  servo_stop_logs_.emplace_back(now_ns(), std::atof(text.c_str() + k + std::strlen(key)));
}

std::vector<std::string> NetnsBoards::describe_cuts() const {
  std::lock_guard<std::mutex> l(m_);
  std::vector<std::string> lines;
  for (const auto& r : results_) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "link cut %s@%g:%g: %s; servo stop %s ms after its last command; data again %s s after the "
                  "link's return; operator reset +%s s, servo cleared +%s s, resumed %s; longest write() %s ms (%s)",
                  r.cut.board.c_str(), r.cut.t_s, r.cut.d_s, r.up_at_s >= 0.0 ? "done" : "NOT DONE",
                  num(r.stop_latency_ms, 0).c_str(), num(r.rediscovery_s, 3).c_str(), num(r.reset_after_s, 2).c_str(),
                  num(r.cleared_after_s, 2).c_str(), r.resumed ? "yes" : "no",
                  r.max_write_block_ms < 0.0 ? "not reported" : num(r.max_write_block_ms, 2).c_str(),
                  r.max_write_block_component.empty() ? "-" : r.max_write_block_component.c_str());
    lines.emplace_back(b);
  }
  return lines;
}

void NetnsBoards::add_summary(nlohmann::ordered_json& summary) const {
  std::lock_guard<std::mutex> l(m_);
  // Rounded to `decimals` (what the figures mean); null when not finite, or, for
  // `measured`, negative (not measured).
  const auto fixed = [](double v, int decimals = 3) -> nlohmann::ordered_json {
    if (!std::isfinite(v)) return nullptr;
    const double p = std::pow(10.0, decimals);
    return std::round(v * p) / p;
  };
  const auto measured = [&fixed](double v, int decimals = 3) -> nlohmann::ordered_json {
    return v < 0.0 ? nlohmann::ordered_json() : fixed(v, decimals);
  };
  auto boards = nlohmann::ordered_json::array();
  for (const auto& b : sim_.board_specs) {
    auto procs = nlohmann::ordered_json::array();
    for (const auto& p : sim_.processes)
      if (p.board == b.name) procs.push_back(p.name);
    boards.push_back({{"name", b.name}, {"address", b.address}, {"namespace", prefix_ + "-" + b.name},
                      {"processes", procs}});
  }
  summary["boards"] = boards;
  summary["operator"] = {{"address", operator_address_}, {"namespace", prefix_ + "-op"}, {"qos", operator_qos_}};
  auto blocks = nlohmann::ordered_json::object();
  for (const auto& [c, v] : write_block_ms_) {
    blocks[c] = fixed(v);
  }
  summary["write_block_max_ms"] = blocks;
  auto cuts = nlohmann::ordered_json::array();
  for (const auto& r : results_) {
    cuts.push_back({{"board", r.cut.board}, {"t_s", fixed(r.cut.t_s)}, {"d_s", fixed(r.cut.d_s)},
                    {"down_at_s", measured(r.down_at_s)}, {"up_at_s", measured(r.up_at_s)},
                    {"stop_latency_ms", measured(r.stop_latency_ms, 1)},
                    {"max_write_block_ms", measured(r.max_write_block_ms)},
                    {"max_write_block_component", r.max_write_block_component},
                    {"rediscovery_s", measured(r.rediscovery_s)}, {"reset_after_s", measured(r.reset_after_s)},
                    {"cleared_after_s", measured(r.cleared_after_s)}, {"resumed", r.resumed},
                    {"stop_detail", r.stop_detail}});
  }
  summary["link_cuts"] = cuts;
  summary["wrench_latency_us"] = {{"hop", "base -> operator (bridge)"}, {"n", latency_us_.size()},
                                  {"p50", fixed(percentile(latency_us_, 0.5), 1)},
                                  {"p99", fixed(percentile(latency_us_, 0.99), 1)},
                                  {"max", fixed(percentile(latency_us_, 1.0), 1)}};
}

std::unique_ptr<NetnsBoards> make_netns_boards(const std::string& deploy, const std::vector<std::string>& cuts,
                                               int domain, const std::string& root, const std::string& bin,
                                               const std::string& out,
                                               const std::map<std::string, std::string>& vars) {
  if (const std::string why = NetnsBoards::unavailable_reason(); !why.empty())
    throw ConfigError("--boards netns: " + why);
  NetnsOptions no;
  no.deploy = deploy.empty() ? (fs::path(root) / "deploy" / "sim-robot.yaml").string() : deploy;
  no.out = out;
  no.launcher = (fs::path(bin) / "dtr-launch").string();
  no.qos_template = (fs::path(root) / "config" / "qos" / "robot.xml").string();
  no.vars = vars;
  no.domain = domain;
  for (const auto& c : cuts) no.cuts.push_back(parse_link_cut(c));
  auto b = std::make_unique<NetnsBoards>(no);
  b->enter_operator_namespace();
  return b;
}

}  // namespace dtr::launch
