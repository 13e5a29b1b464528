// Every executable secured as its own identity, and permissions that grant what the code
// writes (docs/security.md, "Tests of the lesson's permissions"). Cheap: no DDS traffic.
//
// 1. Each executable started with `--security DIR`, DIR holding the CA and the governance but
//    no identity, must refuse to start and name DIR/<its identity>/cert.pem: proof that the
//    option reaches its participant (dtr-coach run parsed --security and then ran unsecured,
//    so a secured lesson's coach heard nothing and scored nothing).
// 2. The permissions make-pki.sh writes grant each component every topic its code creates a
//    writer for (the writers found in components/<folder>/src, their names from the topic
//    table dtr/common/topics.hpp), every identity may read every topic of the table, and the
//    governance encrypts the data of the command, stop, operator, gains and feedback topics.
#include <fnmatch.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dtr/common/security.hpp"
#include "dtr/common/topics.hpp"
#include "dtr/testing/test_domain.hpp"

namespace dtr {
namespace {

namespace fs = std::filesystem;

const std::string kBin = DTR_BIN_DIR;
const std::string kSrc = DTR_SOURCE_DIR;
const std::string kTag = "/tmp/dtr_security_ids_" + std::to_string(getpid());

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

// The PKI (make-pki.sh) and a copy of it without any identity: CA and governance only.
struct Pki {
  std::string dir = kTag + "/pki";
  std::string bare = kTag + "/bare";
  bool ok = false;
  Pki() {
    fs::remove_all(kTag);
    fs::create_directories(bare);
    if (sh(kSrc + "/scripts/make-pki.sh " + dir + " >" + kTag + "/pki.log 2>&1") != 0) {
      ADD_FAILURE() << "make-pki.sh failed: " << slurp(kTag + "/pki.log");
      return;
    }
    fs::copy(dir + "/ca", bare + "/ca", fs::copy_options::recursive);
    fs::copy_file(dir + "/governance.xml", bare + "/governance.xml");
    fs::copy_file(dir + "/governance.p7s", bare + "/governance.p7s");
    ok = true;
  }
  ~Pki() { fs::remove_all(kTag); }
};

Pki& pki() {
  static Pki p;
  return p;
}

// --- 1. every executable takes its identity from --security ------------------------------

struct Launch {
  std::string identity;  // the folder it must ask for
  std::string args;      // after the executable's path; --domain and --security follow
};

TEST(SecurityIdentity, EveryExecutableRefusesToStartWithoutItsOwnIdentity) {
  Pki& p = pki();
  ASSERT_TRUE(p.ok);
  // A configuration of the F/T sensor with its calibration (no READCALINFO, so no device is
  // needed before the participant).
  std::string ft = slurp(std::string(DTR_CONFIG_DIR) + "/ft_sensor.yaml");
  for (const char* k : {"counts_per_force: 0", "counts_per_torque: 0"}) {
    const auto at = ft.find(k);
    ASSERT_NE(at, std::string::npos) << "ft_sensor.yaml: '" << k << "' not found; update this test";
    ft.replace(at, std::string(k).size(), std::string(k, std::strlen(k) - 1) + "1000000");
  }
  std::ofstream(kTag + "/ft_sensor.yaml") << ft;
  const std::string db = kTag + "/coach.db";
  const std::vector<std::pair<std::string, Launch>> cases = {
      {"dtr-coach", {"coach", "run --db " + db + " --student t"}},
      {"dtr-admittance", {"admittance", "run"}},
      {"dtr-face", {"face", "run --headless"}},
      {"dtr-ft-sensor", {"ft_sensor", "--config " + kTag + "/ft_sensor.yaml --sensor 127.0.0.1:9"}},
      {"dtr-joint-servo", {"joint_servo", "--bus udp://239.74.163.2:9"}},
      {"dtr-leg-tracker", {"leg_tracker", ""}},
      {"dtr-sim", {"sim", "--students-dir " + kTag + "/students"}},
      {"dtr-record", {"recorder", "-o " + kTag + "/r.mcap"}},
      {"dtr-replay", {"replay", kSrc + "/tests/replay/golden/coach_lesson.mcap"}},
      {"dtr-foxglove", {"foxglove", "--port " + std::to_string(40000 + getpid() % 20000)}},
      {"dtr-monitor", {"monitor", "list"}},
      {"dtr-monitor", {"operator", "stop"}},
  };
  const int dom = dtr::testing::test_domain();
  for (const auto& [exe, l] : cases) {
    const std::string log = kTag + "/" + exe + "_" + l.identity + ".log";
    const std::string cmd = "cd " + kTag + " && timeout 30 " + kBin + "/" + exe + " " + l.args +
                            " --domain " + std::to_string(dom) + " --security " + p.bare + " >" +
                            log + " 2>&1";
    const int rc = sh(cmd);
    const std::string out = slurp(log);
    const std::string want = p.bare + "/" + l.identity + "/cert.pem";
    EXPECT_NE(rc, 0) << exe << " " << l.args << ": started without its identity\n" << out;
    EXPECT_NE(WEXITSTATUS(rc), 124) << exe << " " << l.args << ": still running after 30 s "
                                    << "(--security ignored?)\n" << out;
    EXPECT_NE(out.find(want), std::string::npos)
        << exe << " " << l.args << ": does not name " << want << "\n" << out;
  }
}

// The launcher's observer and its simulated teacher (operator) are secured with the lesson:
// with a SECURITY folder lacking their identities the lesson refuses to start.
TEST(SecurityIdentity, TheLessonsObserverUsesTheLessonsSecurityFolder) {
  Pki& p = pki();
  ASSERT_TRUE(p.ok);
  const std::string log = kTag + "/launch.log";
  const int dom = dtr::testing::test_domain();
  const int rc = sh("timeout 60 " + kBin + "/dtr-launch lesson --figures 1 --no-report --no-realtime"
                    " --out " + kTag + "/lesson --students-dir " + kTag + "/students --domain " +
                    std::to_string(dom) + " --port-offset " + std::to_string(300 + getpid() % 200) +
                    " --set SECURITY=" + p.bare + " >" + log + " 2>&1");
  const std::string out = slurp(log);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(WEXITSTATUS(rc), 124) << "the lesson ran without its identities\n" << out;
  EXPECT_NE(out.find(p.bare + "/launcher/cert.pem"), std::string::npos) << out;
}

// --- 2. the permissions grant what the code writes ---------------------------------------

// The topic table: constant name (kWrench) -> topic name, read from topics.hpp.
std::map<std::string, std::string> topic_table() {
  std::map<std::string, std::string> t;
  const std::string text = slurp(kSrc + "/components/dds/include/dtr/common/topics.hpp");
  const std::regex re(R"(TopicSpec\s+(k\w+)\s*\{\s*\"([^\"]+)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    t[(*it)[1]] = (*it)[2];
  }
  return t;
}

// The topics a folder's code creates writers for: make_writer<...>(topics::kX),
// create_raw_writer(topics::kX.name, ...) (the tools), and
// dtr/health where it uses HealthReporter (whose writer lives in dtr::dds).
std::set<std::string> written_topics(const std::string& folder, const std::map<std::string, std::string>& table) {
  std::set<std::string> out;
  const std::regex writer(R"((?:make_writer<[^>]*>|create_raw_writer)\(\s*topics::(k\w+))");
  for (const auto& f : fs::recursive_directory_iterator(kSrc + "/components/" + folder)) {
    const auto ext = f.path().extension();
    if (ext != ".cpp" && ext != ".hpp") continue;
    const std::string text = slurp(f.path());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), writer); it != std::sregex_iterator(); ++it) {
      const auto t = table.find((*it)[1]);
      if (t == table.end()) {
        ADD_FAILURE() << f.path() << ": writer of topics::" << (*it)[1] << ", not in topics.hpp";
      } else {
        out.insert(t->second);
      }
    }
    if (text.find("HealthReporter") != std::string::npos || text.find("health_.emplace(") != std::string::npos) {
      out.insert(topics::kHealth.name);
    }
  }
  return out;
}

// The topic patterns of one section (publish or subscribe) of an identity's permissions.
std::vector<std::string> granted(const std::string& permissions_xml, const std::string& section) {
  std::vector<std::string> out;
  const auto a = permissions_xml.find("<" + section + ">");
  const auto b = permissions_xml.find("</" + section + ">");
  if (a == std::string::npos || b == std::string::npos) return out;
  const std::string part = permissions_xml.substr(a, b - a);
  const std::regex re(R"(<topic>([^<]+)</topic>)");
  for (auto it = std::sregex_iterator(part.begin(), part.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

bool matches(const std::vector<std::string>& patterns, const std::string& topic) {
  for (const auto& p : patterns) {
    if (fnmatch(p.c_str(), topic.c_str(), 0) == 0) return true;
  }
  return false;
}

TEST(SecurityPermissions, EachComponentMayWriteEveryTopicItsCodeWrites) {
  Pki& p = pki();
  ASSERT_TRUE(p.ok);
  const auto table = topic_table();
  ASSERT_GE(table.size(), 13u) << "topics.hpp: the table was not read";
  EXPECT_EQ(table.at("kCoupleState"), topics::kCoupleState.name);
  // Component folder -> the identities its participants use (security_identity of the name).
  const std::map<std::string, std::vector<std::string>> folders = {
      {"ft_sensor", {"ft_sensor"}}, {"joint_servo", {"joint_servo"}}, {"leg_tracker", {"leg_tracker"}},
      {"admittance", {"admittance"}}, {"coach", {"coach"}},          {"face", {"face"}},
      {"sim", {"sim"}},               {"monitor", {"monitor", "operator"}},
      {"launch", {"launcher", "operator"}}, {"record", {"recorder"}},
      {"foxglove", {"foxglove"}},
  };
  std::size_t writers = 0;
  for (const auto& [folder, ids] : folders) {
    const auto topics_written = written_topics(folder, table);
    writers += topics_written.size();
    for (const auto& t : topics_written) {
      bool ok = false;
      for (const auto& id : ids) ok = ok || matches(granted(slurp(p.dir + "/" + id + "/permissions.xml"), "publish"), t);
      EXPECT_TRUE(ok) << "components/" << folder << " writes " << t << " but the permissions of "
                      << ids.front() << " (scripts/make-pki.sh) do not grant it";
    }
  }
  // The scan found the writers (it would pass vacuously otherwise): at least the coach's.
  EXPECT_EQ(written_topics("coach", table),
            (std::set<std::string>{topics::kGains.name, topics::kFeedback.name, topics::kCoachInputs.name,
                                  topics::kHealth.name}));
  EXPECT_GE(writers, 20u);
  // The identities are the executables' participant names reduced by security_identity().
  EXPECT_EQ(security_identity("dtr-coach"), "coach");
  EXPECT_EQ(security_identity("dtr-record"), "recorder");
}

TEST(SecurityPermissions, EveryIdentityMayReadEveryTopicOfTheTable) {
  Pki& p = pki();
  ASSERT_TRUE(p.ok);
  const auto table = topic_table();
  ASSERT_GE(table.size(), 13u);
  std::size_t identities = 0;
  for (const auto& d : fs::directory_iterator(p.dir)) {
    if (!fs::exists(d.path() / "permissions.xml")) continue;
    ++identities;
    const auto subscribe = granted(slurp(d.path() / "permissions.xml"), "subscribe");
    for (const auto& [k, t] : table) {
      EXPECT_TRUE(matches(subscribe, t)) << d.path().filename() << " may not read " << t;
    }
  }
  EXPECT_EQ(identities, 13u);
}

TEST(SecurityPermissions, TheGovernanceEncryptsTheCommandTopics) {
  Pki& p = pki();
  ASSERT_TRUE(p.ok);
  const std::string g = slurp(p.dir + "/governance.xml");
  for (const auto& spec : {topics::kJointCommand, topics::kStop, topics::kOperatorStop, topics::kGains,
                           topics::kFeedback}) {
    const auto at = g.find(std::string("<topic_expression>") + spec.name + "</topic_expression>");
    ASSERT_NE(at, std::string::npos) << spec.name << ": no rule of its own in governance.xml";
    const auto end = g.find("</topic_rule>", at);
    const std::string rule = g.substr(at, end - at);
    EXPECT_NE(rule.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos)
        << spec.name << ": data not encrypted";
    EXPECT_NE(rule.find("<enable_write_access_control>true</enable_write_access_control>"), std::string::npos)
        << spec.name;
  }
}

}  // namespace
}  // namespace dtr
