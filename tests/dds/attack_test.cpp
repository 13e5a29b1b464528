// Attacks on the robot's DDS Security (docs/security.md, "Attack tests"). The PKI is the one
// scripts/make-pki.sh makes; each test runs in its own DDS domain. Every process of this
// binary, and the executables it starts, use one UDP-only variant of config/qos/loopback.xml
// (no shared memory) so that all their traffic crosses the lo interface the capture test
// listens on.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "dtr/common/dds.hpp"
#include "dtr/common/security.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/tools/tool_participant.hpp"
#include "process.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr {
namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
namespace xt = eprosima::fastrtps::types;
using namespace std::chrono_literals;
using joint_servo::testing::Process;

const std::string kBin = DTR_BIN_DIR;
const std::string kTag = "/tmp/dtr_security_" + std::to_string(getpid());

int domain(int k) { return dtr::testing::test_domain(k); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

// The PKI, the UDP-only QoS file and the joint_servo configuration, made once.
struct World {
  std::string pki = kTag + "/pki";
  std::string qos = kTag + "/udp.xml";
  std::string servo_cfg = kTag + "/joint_servo.yaml";
  World() {
    fs::create_directories(kTag);
    const std::string script = std::string(DTR_SOURCE_DIR) + "/scripts/make-pki.sh";
    if (sh(script + " " + pki + " --force >" + kTag + "/pki.log 2>&1") != 0) {
      ADD_FAILURE() << "make-pki.sh failed: " << slurp(kTag + "/pki.log");
    }
    // loopback.xml is UDP-only since issue 20 (no shared-memory transport); the copy keeps
    // this test's premise explicit.
    std::string x = slurp(std::string(DTR_CONFIG_DIR) + "/qos/loopback.xml");
    if (x.find("<type>SHM</type>") != std::string::npos) {
      ADD_FAILURE() << "loopback.xml uses the shared-memory transport again: give this test a UDP-only copy";
    }
    spit(qos, x);
    // Timeouts that tolerate a loaded machine (as tests/joint_servo/e2e_test.cpp does).
    std::string c = slurp(std::string(DTR_CONFIG_DIR) + "/joint_servo.yaml");
    for (auto [from, to] : {std::pair<std::string, std::string>{"  timeout_s: 0.02", "  timeout_s: 0.25"},
                            {"tpdo_timeout_cycles: 5", "tpdo_timeout_cycles: 250"},
                            {"heartbeat_timeout_ms: 350", "heartbeat_timeout_ms: 3000"},
                            {"master_timeout_ms: 20 ", "master_timeout_ms: 3000 "},
                            {"transition_timeout_s: 0.5", "transition_timeout_s: 3.0"}}) {
      const auto p = c.find(from);
      if (p != std::string::npos) c.replace(p, from.size(), to);
    }
    spit(servo_cfg, c);
  }
};

World& world() {
  static World w;
  return w;
}

DdsOptions options(int dom, const std::string& name, const std::string& identity = "",
                   const std::string& security = "\x01") {
  DdsOptions o;
  o.domain = dom;
  o.qos_file = world().qos;
  o.name = name;
  o.identity = identity;
  o.security = security == "\x01" ? world().pki : security;
  return o;
}

DdsOptions unsecured(int dom, const std::string& name) { return options(dom, name, "", ""); }

// A writer of an unknown type that announces its type object and type information: a
// struct the robot does not know, under `type_name`.
struct ForeignWriter {
  xt::DynamicType_ptr type;
  fdds::DataWriter* writer = nullptr;
  xt::DynamicData* data = nullptr;
  ForeignWriter(fdds::DomainParticipant* p, const std::string& topic, const std::string& type_name) {
    auto* f = xt::DynamicTypeBuilderFactory::get_instance();
    xt::DynamicTypeBuilder* b = f->create_struct_builder();
    b->add_member(0, "evil", f->create_float64_type());
    b->add_member(1, "payload", f->create_string_type(64));
    b->add_member(2, "more", f->create_uint32_type());
    b->set_name(type_name);
    type = b->build();
    fdds::TypeSupport ts(new xt::DynamicPubSubType(type));
    ts->auto_fill_type_object(true);
    ts->auto_fill_type_information(true);
    ts.register_type(p, type_name);
    fdds::Topic* t = p->create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    if (t != nullptr && pub != nullptr) writer = pub->create_datawriter(t, q);
    data = xt::DynamicDataFactory::get_instance()->create_data(type);
  }
  ~ForeignWriter() { xt::DynamicDataFactory::get_instance()->delete_data(data); }
  void write(double v) {
    if (writer == nullptr || data == nullptr) return;
    data->set_float64_value(v, 0);
    data->set_string_value("not a joint command", 1);
    writer->write(data);
  }
};

// --- the servo under attack -------------------------------------------------------------

struct Commander {
  Writer<msg::JointCommand> w;
  std::atomic<double> velocity{0.0};
  std::atomic<bool> quit{false};
  std::thread t;
  explicit Commander(Writer<msg::JointCommand> writer) : w(std::move(writer)) {
    t = std::thread([this] {
      msg::JointCommand c;
      while (!quit) {
        for (auto& v : c.velocity()) v = velocity.load();
        c.header().stamp_ns(wall_time_ns());
        w.write(c);
        std::this_thread::sleep_for(4ms);
      }
    });
  }
  ~Commander() {
    quit = true;
    t.join();
  }
};

struct StateWatch {
  Reader<msg::JointState> r;
  std::mutex m;
  msg::JointState last;
  std::atomic<bool> have{false};
  std::atomic<bool> quit{false};
  std::atomic<double> max_velocity{0.0};  // since reset_max()
  std::thread t;
  explicit StateWatch(Reader<msg::JointState> reader) : r(std::move(reader)) {
    t = std::thread([this] {
      msg::JointState s;
      while (!quit) {
        while (r.take(s)) {
          double mx = 0.0;
          for (double v : s.velocity()) mx = std::max(mx, std::fabs(v));
          if (mx > max_velocity.load()) max_velocity = mx;
          std::lock_guard<std::mutex> l(m);
          last = s;
          have = true;
        }
        std::this_thread::sleep_for(2ms);
      }
    });
  }
  ~StateWatch() {
    quit = true;
    t.join();
  }
  bool wait(const std::function<bool(const msg::JointState&)>& f, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> l(m);
        if (have && f(last)) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
};

bool all_near(const msg::JointState& s, double v) {
  for (double x : s.velocity()) {
    if (std::fabs(x - v) > 0.005) return false;
  }
  return true;
}

// An unauthenticated participant and a valid identity without write permission try to
// command the drives while the controller's identity drives them at 0.1 rad/s (or m/s):
// the drives never follow them, the unauthenticated participant discovers no endpoint and
// matches nothing, and the coach cannot even create a writer of dtr/joints/command.
TEST(SecurityAttack, CommandsOfUnauthenticatedOrUnpermittedParticipantsNeverMoveTheDrives) {
  World& w = world();
  const int dom = domain(0);
  const std::string bus = "udp://239.74.163.2:" + std::to_string(20000 + (getpid() * 17) % 20000);
  Process sim({kBin + "/dtr-sim-drives", "--bus", bus, "--log-level", "warn"}, kTag + "/sim");
  Process servo({kBin + "/dtr-joint-servo", "--config", w.servo_cfg, "--bus", bus, "--domain",
                 std::to_string(dom), "--qos", w.qos, "--security", w.pki},
                kTag + "/servo");
  auto diag = [&] {
    return "servo " + std::string(servo.running() ? "running" : "exited") + ", stderr:\n" + servo.err() +
           "\nsim " + (sim.running() ? "running" : "exited") + ", stderr:\n" + sim.err();
  };

  // The controller's identity drives; the monitor's reads the states.
  Participant controller(options(dom, "admittance"));
  Participant monitor(options(dom, "dtr-monitor"));
  StateWatch states(monitor.make_reader<msg::JointState>(topics::kJointState));
  Commander legit(controller.make_writer<msg::JointCommand>(topics::kJointCommand));
  // The servo starts stopped until the operator's reset (docs/joint_servo.md): the operator
  // resets once the servo is up (its joint states flow), again every second until enabled.
  Participant op(options(dom, "operator"));
  auto op_writer = op.make_writer<msg::StopRequest>(topics::kOperatorStop);
  auto reset = [&] {
    msg::StopRequest r;
    r.header().stamp_ns(wall_time_ns());
    r.header().source("operator");
    r.command(msg::STOP_CMD_RESET);
    r.reason(msg::STOP_OPERATOR);
    r.detail("reset: security attack test");
    op_writer.write(r);
  };
  for (int i = 0; i < 40; ++i) {
    if (states.wait([](const msg::JointState& s) {
          for (auto st : s.drive_state()) if (st != msg::DRIVE_OPERATION_ENABLED) return false;
          return true;
        }, 1s)) break;
    reset();
  }
  ASSERT_TRUE(states.wait([](const msg::JointState& s) {
    for (auto st : s.drive_state()) if (st != msg::DRIVE_OPERATION_ENABLED) return false;
    return true;
  }, 40s)) << diag();
  legit.velocity = 0.1;
  ASSERT_TRUE(states.wait([](const msg::JointState& s) { return all_near(s, 0.1); }, 10s)) << diag();

  // The coach: a valid identity, no write permission on the command topic.
  Participant coach(options(dom, "coach"));
  EXPECT_THROW(coach.make_writer<msg::JointCommand>(topics::kJointCommand), DdsError);
  // By hand, with another QoS (the default one), through the Fast DDS API: refused too.
  {
    fdds::TypeSupport ts(new MessageTraits<msg::JointCommand>::PubSubType());
    ts.register_type(coach.raw());
    auto* t = dynamic_cast<fdds::Topic*>(coach.raw()->lookup_topicdescription(topics::kJointCommand.name));
    if (t == nullptr) t = coach.raw()->create_topic(topics::kJointCommand.name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(t, nullptr);
    fdds::Publisher* pub = coach.raw()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    ASSERT_NE(pub, nullptr);
    EXPECT_EQ(pub->create_datawriter(t, fdds::DATAWRITER_QOS_DEFAULT), nullptr);
  }

  // The unauthenticated participant: same topic, same type, same QoS, 0.3 every 2 ms, and a
  // writer announcing an unknown type object on the same topic.
  tools::ToolParticipant intruder(unsecured(dom, "intruder"));
  Participant intruder_p(unsecured(dom, "intruder2"));
  Commander rogue(intruder_p.make_writer<msg::JointCommand>(topics::kJointCommand));
  rogue.velocity = 0.3;
  ForeignWriter foreign(intruder.raw(), topics::kJointCommand.name, "dtr::msg::JointCommand");
  auto intruder_states = intruder_p.make_reader<msg::JointState>(topics::kJointState);
  states.max_velocity = 0.0;
  const auto until = std::chrono::steady_clock::now() + 4s;
  while (std::chrono::steady_clock::now() < until) {
    foreign.write(0.3);
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_LT(states.max_velocity.load(), 0.105) << "a drive followed a command of the intruder";
  EXPECT_TRUE(states.wait([](const msg::JointState& s) { return all_near(s, 0.1); }, 1s)) << diag();
  EXPECT_TRUE(servo.running()) << diag();
  // What the intruder saw: no endpoint of the robot, no match, no state.
  std::size_t robot_endpoints = 0;
  {
    const auto snap = intruder.discovery();
    const std::string self = intruder.guid_prefix();
    std::ostringstream other;
    other << intruder_p.raw()->guid().guidPrefix;
    for (const auto& e : snap.endpoints) {
      if (e.participant != self && e.participant != other.str()) ++robot_endpoints;
    }
  }
  EXPECT_EQ(robot_endpoints, 0u);
  EXPECT_EQ(rogue.w.matched(), 0u);
  EXPECT_EQ(intruder_states.matched(), 0u);
  msg::JointState js;
  EXPECT_FALSE(intruder_states.take(js));
  // The legitimate writer matched the servo (so the topic was live all along).
  EXPECT_GE(legit.w.matched(), 1u);
}

// Forged or tampered permissions and governance, certificates of another CA: the participant
// is refused at creation. The genuine folder works (control).
TEST(SecurityAttack, ForgedOrTamperedDocumentsAreRefused) {
  World& w = world();
  const int dom = domain(1);
  EXPECT_NO_THROW(Participant(options(dom, "coach")));

  auto copy_pki = [&](const std::string& name) {
    const std::string d = kTag + "/" + name;
    fs::remove_all(d);
    fs::copy(w.pki, d, fs::copy_options::recursive);
    return d;
  };
  auto refused = [&](const std::string& dir, const std::string& identity) {
    try {
      Participant p(options(dom, identity, identity, dir));
      return false;
    } catch (const DdsError& e) {
      EXPECT_NE(std::string(e.what()).find(identity), std::string::npos) << e.what();
      return true;
    }
  };

  // 1. Tampered: the coach grants itself the command topic in its signed permissions.
  {
    const std::string d = copy_pki("tampered");
    std::string p7 = slurp(d + "/coach/permissions.p7s");
    const auto at = p7.find("<topic>dtr/coach/gains</topic>");
    ASSERT_NE(at, std::string::npos);
    p7.insert(at, "<topic>dtr/joints/command</topic>");
    spit(d + "/coach/permissions.p7s", p7);
    EXPECT_TRUE(refused(d, "coach")) << "tampered permissions accepted";
  }
  // 2. Forged: the same document signed by a CA of the attacker's.
  {
    const std::string d = copy_pki("forged");
    std::string xml = slurp(d + "/coach/permissions.xml");
    xml.insert(xml.find("<topic>dtr/coach/gains</topic>"), "<topic>dtr/joints/command</topic>");
    spit(d + "/coach/permissions.xml", xml);
    ASSERT_EQ(sh("cd " + d + " && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out evil.key 2>/dev/null"
                 " && openssl req -x509 -new -key evil.key -days 30 -subj '/C=CH/O=DTR/CN=DTR robot CA' -out evil.pem"
                 " && openssl smime -sign -text -in coach/permissions.xml -out coach/permissions.p7s -signer evil.pem"
                 " -inkey evil.key"),
              0);
    EXPECT_TRUE(refused(d, "coach")) << "permissions signed by another CA accepted";
  }
  // 3. Another identity's genuine permissions (valid signature, grant for another subject).
  {
    const std::string d = copy_pki("swapped");
    fs::copy_file(d + "/admittance/permissions.p7s", d + "/coach/permissions.p7s",
                  fs::copy_options::overwrite_existing);
    EXPECT_TRUE(refused(d, "coach")) << "the admittance's permissions accepted for the coach's certificate";
  }
  // 4. Tampered governance: unauthenticated participants allowed.
  {
    const std::string d = copy_pki("governance");
    std::string g = slurp(d + "/governance.p7s");
    const std::string f = "<allow_unauthenticated_participants>false";
    const auto at = g.find(f);
    ASSERT_NE(at, std::string::npos);
    g.replace(at, f.size(), "<allow_unauthenticated_participants>true");
    spit(d + "/governance.p7s", g);
    EXPECT_TRUE(refused(d, "coach")) << "tampered governance accepted";
  }
  // 5. A certificate "CN=admittance" made by another CA, with the genuine admittance permissions.
  {
    const std::string d = copy_pki("foreign_cert");
    ASSERT_EQ(sh("cd " + d + " && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out evil.key 2>/dev/null"
                 " && openssl req -x509 -new -key evil.key -days 30 -subj '/C=CH/O=DTR/CN=DTR robot CA' -out evil.pem"
                 " && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out admittance/key.pem 2>/dev/null"
                 " && openssl req -new -key admittance/key.pem -subj '/C=CH/O=DTR/CN=admittance' -out a.csr"
                 " && openssl x509 -req -in a.csr -CA evil.pem -CAkey evil.key -CAcreateserial -days 30"
                 " -out admittance/cert.pem 2>/dev/null"),
              0);
    EXPECT_TRUE(refused(d, "admittance")) << "a certificate of another CA accepted";
  }
  // 6. A missing file is named before Fast DDS is asked.
  {
    const std::string d = copy_pki("missing");
    fs::remove(d + "/coach/key.pem");
    try {
      Participant p(options(dom, "coach", "", d));
      ADD_FAILURE() << "a participant without its private key";
    } catch (const DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("coach/key.pem"), std::string::npos) << e.what();
    }
  }
}

// Least privilege at writer creation: who may write what (the permissions of make-pki.sh).
TEST(SecurityAttack, EachIdentityWritesOnlyWhatItsPermissionsGrant) {
  const int dom = domain(2);
  Participant replay(options(dom, "dtr-replay"));
  for (const auto* t : {&topics::kJointCommand, &topics::kStop, &topics::kOperatorStop}) {
    EXPECT_THROW(replay.make_writer<msg::StopRequest>(t->name, t->profile), DdsError) << t->name;
  }
  EXPECT_THROW(replay.make_writer<msg::AdmittanceGains>(topics::kGains), DdsError);
  EXPECT_THROW(replay.make_writer<msg::CoachFeedback>(topics::kFeedback), DdsError);
  EXPECT_NO_THROW(replay.make_writer<msg::Wrench>(topics::kWrench));

  Participant monitor(options(dom, "dtr-monitor"));
  EXPECT_THROW(monitor.make_writer<msg::StopRequest>(topics::kStop), DdsError);
  EXPECT_THROW(monitor.make_writer<msg::Health>(topics::kHealth), DdsError);
  EXPECT_NO_THROW(monitor.make_reader<msg::JointCommand>(topics::kJointCommand));
  Participant recorder(options(dom, "dtr-record"));
  EXPECT_THROW(recorder.make_writer<msg::JointCommand>(topics::kJointCommand), DdsError);
  EXPECT_NO_THROW(recorder.make_writer<msg::Health>(topics::kHealth));

  // Only the operator speaks on the operator's topic; the operator writes nothing else.
  Participant admittance(options(dom, "admittance"));
  EXPECT_THROW(admittance.make_writer<msg::StopRequest>(topics::kOperatorStop), DdsError);
  EXPECT_NO_THROW(admittance.make_writer<msg::StopRequest>(topics::kStop));
  EXPECT_NO_THROW(admittance.make_writer<msg::JointCommand>(topics::kJointCommand));
  Participant op(options(dom, "operator"));
  EXPECT_NO_THROW(op.make_writer<msg::StopRequest>(topics::kOperatorStop));
  EXPECT_THROW(op.make_writer<msg::StopRequest>(topics::kStop), DdsError);
  Participant coach(options(dom, "coach"));
  EXPECT_NO_THROW(coach.make_writer<msg::AdmittanceGains>(topics::kGains));
  EXPECT_THROW(coach.make_writer<msg::StopRequest>(topics::kOperatorStop), DdsError);
}

// The reader-side rule of the operator's topic (dtr/common/security.hpp).
TEST(SecurityAttack, OnlyTheOperatorsTopicReleasesAsTheOperator) {
  msg::StopRequest r;
  r.header().source("operator");
  r.command(msg::STOP_CMD_RESET);
  EXPECT_NE(admit_stop_request(r, StopChannel::stop_topic), nullptr) << "a forged reset";
  r.command(msg::STOP_CMD_CLEAR_OWN);
  EXPECT_NE(admit_stop_request(r, StopChannel::stop_topic), nullptr) << "a forged release";
  r.command(msg::STOP_CMD_STOP);
  EXPECT_EQ(admit_stop_request(r, StopChannel::stop_topic), nullptr) << "a stop is always obeyed";
  r.header().source("coach");
  r.command(msg::STOP_CMD_RESET);
  EXPECT_EQ(admit_stop_request(r, StopChannel::stop_topic), nullptr);
  EXPECT_EQ(r.header().source().to_string(), "coach");
  EXPECT_EQ(admit_stop_request(r, StopChannel::operator_topic), nullptr);
  EXPECT_EQ(r.header().source().to_string(), "operator");
  EXPECT_EQ(security_identity("dtr-ft-sensor"), "ft_sensor");
  EXPECT_EQ(security_identity("dtr-record"), "recorder");
  EXPECT_EQ(security_identity("launch"), "launcher");
  EXPECT_EQ(security_identity("joint_servo"), "joint_servo");
}

// --- capture ---------------------------------------------------------------------------

// Every UDP payload on lo to or from the ports of `dom` (RTPS: 7400 + 250 x domain + 0..249).
class LoCapture {
 public:
  explicit LoCapture(int dom) : lo_(7400 + 250 * dom), hi_(lo_ + 249) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll a{};
    a.sll_family = AF_PACKET;
    a.sll_protocol = htons(ETH_P_ALL);
    a.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    int buf = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
    t_ = std::thread([this] { loop(); });
  }
  ~LoCapture() {
    quit_ = true;
    if (t_.joinable()) t_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  std::string bytes() {
    std::lock_guard<std::mutex> l(m_);
    return bytes_;
  }
  std::size_t packets() const { return packets_; }

 private:
  void loop() {
    std::string buf(65536 + 64, '\0');
    while (!quit_) {
      sockaddr_ll from{};
      socklen_t fl = sizeof from;
      const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (n <= 0) continue;
      if (from.sll_pkttype == PACKET_OUTGOING) continue;  // lo shows each packet twice
      const std::size_t eth = 14;
      if (static_cast<std::size_t>(n) < eth + sizeof(iphdr) + sizeof(udphdr)) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data() + eth);
      if (ip->version != 4 || ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ihl = ip->ihl * 4u;
      const auto* udp = reinterpret_cast<const udphdr*>(buf.data() + eth + ihl);
      const int sp = ntohs(udp->source), dp = ntohs(udp->dest);
      if (!((sp >= lo_ && sp <= hi_) || (dp >= lo_ && dp <= hi_))) continue;
      const std::size_t off = eth + ihl + sizeof(udphdr);
      if (static_cast<std::size_t>(n) <= off) continue;
      std::lock_guard<std::mutex> l(m_);
      bytes_.append(buf.data() + off, static_cast<std::size_t>(n) - off);
      ++packets_;
    }
  }
  int lo_, hi_;
  int fd_ = -1;
  std::atomic<bool> quit_{false};
  std::atomic<std::size_t> packets_{0};
  std::mutex m_;
  std::string bytes_;
  std::thread t_;
};

// A stop request with a marker, written here and received by `dtr-monitor echo` (another
// process: the bytes cross lo), on domain `dom` with or without security. Returns how many
// samples the monitor printed with the marker; `captured` gets the UDP payloads of the domain.
std::size_t exchange_with_marker(int dom, bool secure, const std::string& marker, std::string& captured,
                                 std::size_t& packets) {
  LoCapture cap(dom);
  if (!cap.ok()) return static_cast<std::size_t>(-1);
  std::vector<std::string> argv = {kBin + "/dtr-monitor", "--domain", std::to_string(dom), "--qos", world().qos};
  if (secure) argv.insert(argv.end(), {"--security", world().pki});
  argv.insert(argv.end(), {"echo", topics::kStop.name, "--field", "detail", "--count", "3", "--timeout", "30"});
  Process echo(argv, kTag + "/echo" + std::to_string(dom));
  Participant writer(secure ? options(dom, "admittance") : unsecured(dom, "admittance"));
  auto w = writer.make_writer<msg::StopRequest>(topics::kStop);
  if (!w.wait_for_readers(1, 30s)) return 0;
  msg::StopRequest s;
  for (int i = 0; i < 40 && echo.running(); ++i) {
    s.header().stamp_ns(wall_time_ns());
    s.command(msg::STOP_CMD_STOP);
    s.reason(msg::STOP_OPERATOR);
    s.detail(marker);
    w.write(s);
    std::this_thread::sleep_for(20ms);
  }
  echo.wait_exit(10s);
  std::this_thread::sleep_for(200ms);
  captured = cap.bytes();
  packets = cap.packets();
  std::size_t got = 0;
  const std::string out = echo.out();
  for (auto at = out.find(marker); at != std::string::npos; at = out.find(marker, at + 1)) ++got;
  return got;
}

TEST(SecurityAttack, LoopbackCaptureHoldsNoPlaintextOfASecuredSample) {
  if (geteuid() != 0) GTEST_SKIP() << "a raw AF_PACKET capture needs root (CAP_NET_RAW)";
  const std::string marker = "DTR-MARKER-" + std::to_string(getpid()) + "-7f3a9c";
  std::string bytes;
  std::size_t packets = 0;
  // Control: without security the marker is on the wire.
  const std::size_t plain = exchange_with_marker(domain(3), false, marker, bytes, packets);
  ASSERT_GT(plain, 0u) << "the unsecured exchange failed";
  EXPECT_NE(bytes.find(marker), std::string::npos) << "the capture does not see plaintext (" << packets << " packets, "
                                                   << bytes.size() << " bytes, topic name "
                                                   << (bytes.find("dtr/safety/stop") != std::string::npos ? "seen" : "not seen") << ")";
  // Secured: delivered, and not on the wire.
  const std::size_t secured = exchange_with_marker(domain(4), true, marker, bytes, packets);
  ASSERT_GT(secured, 0u) << "the secured exchange failed";
  EXPECT_GT(packets, 20u);
  EXPECT_EQ(bytes.find(marker), std::string::npos) << "the marker went over lo in clear";
  EXPECT_EQ(bytes.find("DTR-MARKER"), std::string::npos);
  std::printf("capture: %zu packets, %zu bytes on the secured domain, marker absent; %zu/%zu delivered\n",
              packets, bytes.size(), secured, plain);
}

// SYSTEM.md section 5 reports that a Fast DDS 2.9.1 participant without security can crash
// when it discovers a foreign writer announcing an unknown type object. The admittance and
// the servo, unsecured, meet such writers on the topics they read (their own type names and
// unknown ones) for a few seconds: both still run.
TEST(SecurityAttack, UnknownTypeObjectsDoNotCrashTheAdmittanceOrTheServo) {
  World& w = world();
  const int dom = domain(5);
  const std::string bus = "udp://239.74.163.2:" + std::to_string(20000 + (getpid() * 19 + 5) % 20000);
  Process sim({kBin + "/dtr-sim-drives", "--bus", bus, "--log-level", "warn"}, kTag + "/sim5");
  Process servo({kBin + "/dtr-joint-servo", "--config", w.servo_cfg, "--bus", bus, "--domain",
                 std::to_string(dom), "--qos", w.qos},
                kTag + "/servo5");
  Process adm({kBin + "/dtr-admittance", "run", "--domain", std::to_string(dom), "--qos", w.qos}, kTag + "/adm5");
  tools::ToolParticipant foreign_p(unsecured(dom, "foreign"));
  // Wait until both are on the domain (their writers are discovered).
  const auto t0 = std::chrono::steady_clock::now();
  auto seen = [&](const char* topic) {
    for (const auto& e : foreign_p.discovery().endpoints) {
      if (e.topic == topic && e.is_writer) return true;
    }
    return false;
  };
  while (!(seen(topics::kJointState.name) && seen(topics::kJointCommand.name)) &&
         std::chrono::steady_clock::now() - t0 < 30s) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(seen(topics::kJointState.name)) << servo.err();
  ASSERT_TRUE(seen(topics::kJointCommand.name)) << adm.err();
  {
    ForeignWriter a(foreign_p.raw(), topics::kJointCommand.name, "dtr::msg::JointCommand");
    ForeignWriter b(foreign_p.raw(), topics::kWrench.name, "dtr::msg::Wrench");
    ForeignWriter c(foreign_p.raw(), topics::kJointState.name, "evil::Unknown");
    ForeignWriter d(foreign_p.raw(), topics::kStop.name, "evil::Stop");
    ASSERT_NE(a.writer, nullptr);
    const auto until = std::chrono::steady_clock::now() + 4s;
    while (std::chrono::steady_clock::now() < until) {
      a.write(1.0);
      b.write(2.0);
      c.write(3.0);
      d.write(4.0);
      std::this_thread::sleep_for(5ms);
    }
  }
  std::this_thread::sleep_for(1s);
  EXPECT_TRUE(servo.running()) << "dtr-joint-servo died (" << servo.wait_exit(0ms) << "):\n" << servo.err();
  EXPECT_TRUE(adm.running()) << "dtr-admittance died (" << adm.wait_exit(0ms) << "):\n" << adm.err();
}

}  // namespace
}  // namespace dtr
