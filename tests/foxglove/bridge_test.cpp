// dtr-foxglove against Foxglove's own client library and decoder (tests/foxglove/client.mjs:
// @foxglove/ws-protocol + @foxglove/omgidl-serialization), with live samples from the test
// publisher (tests/dds/dds_samples.hpp): every topic of the topic table advertised as
// omgidl/cdr, decoded to the published values; the Foxglove schema channels of the 3D
// picture decoded; DDS readers only while a client subscribes; nothing after unsubscribe;
// the server's time. And the same Foxglove channels in an MCAP written by dtr-record,
// read with the checker of tools/mcap_check (@mcap/core + omgidl decoding).
// Node.js and the npm registry (first run: `npm ci`) are required: without them the test
// fails and says why.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <regex>

#include "dds_samples.hpp"
#include "dtr/common/topics.hpp"
#include "node_checker.hpp"
#include "tool_test_support.hpp"

namespace dtr::testing {
namespace {

using nlohmann::json;
constexpr std::int64_t kStampBase = 1700000000000000000LL;

// tests/foxglove with its node_modules, or "" with `why`.
std::string node_client(std::string& why) {
  const std::string dir = std::string(DTR_SOURCE_DIR) + "/tests/foxglove";
  if (which("node").empty()) {
    why = "node is not installed (apt-get install nodejs npm)";
    return "";
  }
  if (!file_exists(dir + "/node_modules/@foxglove/ws-protocol/package.json") ||
      !file_exists(dir + "/node_modules/@foxglove/omgidl-serialization/package.json") ||
      !file_exists(dir + "/node_modules/ws/package.json")) {
    const std::string npm = which("npm");
    if (npm.empty()) {
      why = "npm is not installed and tests/foxglove/node_modules is missing";
      return "";
    }
    const std::string cmd = "cd '" + dir + "' && '" + npm + "' ci --no-audit --no-fund --loglevel=error > /tmp/dtr-foxglove-npm-ci.log 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      why = "npm ci failed in tests/foxglove (see /tmp/dtr-foxglove-npm-ci.log; no registry access?)";
      return "";
    }
  }
  return dir;
}

struct ClientRun {
  int rc = -1;
  std::vector<json> messages;  // {"topic", "timestamp", "message"}
  json summary;
  std::string err;
};

ClientRun run_client(const std::string& dir, const std::vector<std::string>& args, double timeout_s = 60) {
  std::vector<std::string> argv{which("node"), dir + "/client.mjs"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string out;
  ClientRun r;
  r.rc = run(argv, temp_dir("foxglove-client"), timeout_s, &out, &r.err);
  for (const auto& line : lines_of(out)) {
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    if (j.contains("topic")) {
      r.messages.push_back(std::move(j));
    } else {
      r.summary = std::move(j);
    }
  }
  return r;
}

std::vector<json> of_topic(const std::vector<json>& v, const std::string& topic) {
  std::vector<json> out;
  for (const auto& m : v) {
    if (m["topic"] == topic) out.push_back(m["message"]);
  }
  return out;
}

std::uint32_t index_of(const json& m) {
  return static_cast<std::uint32_t>(m["header"]["stamp_ns"].get<std::int64_t>() - kStampBase);
}

class Bridge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = node_client(why_);
    ASSERT_FALSE(dir_.empty()) << "this test needs Node.js and Foxglove's npm packages: " << why_;
    tmp_ = temp_dir("foxglove");
    domain_ = std::to_string(test_domain(11));
    ASSERT_TRUE(publisher_.start({test_bin("dtr_test_publisher"), "--domain", domain_, "--qos", loopback_qos(),
                                  "--topics", "all", "--count", "100000", "--rate", "100", "--wait", "0"},
                                 tmp_ + "/pub.out", tmp_ + "/pub.err"));
  }

  // Starts dtr-foxglove on a free port; returns ws://127.0.0.1:PORT.
  std::string start_bridge(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{bin("dtr-foxglove"), "--port", "0", "--domain", domain_, "--qos", loopback_qos()};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_TRUE(bridge_.start(args, tmp_ + "/bridge.out", tmp_ + "/bridge.err"));
    std::string url;
    const std::regex re("listening on (ws://127\\.0\\.0\\.1:[0-9]+)");
    eventually(20, [&] {
      std::smatch m;
      const std::string out = bridge_.out();
      if (std::regex_search(out, m, re)) url = m[1];
      return !url.empty();
    });
    EXPECT_FALSE(url.empty()) << bridge_.err();
    return url;
  }

  std::string why_, dir_, tmp_, domain_;
  Child publisher_, bridge_;
};

TEST_F(Bridge, AdvertisesEveryTopicAndStreamsDecodableLiveSamples) {
  const std::string url = start_bridge();
  ASSERT_FALSE(url.empty());
  const ClientRun r = run_client(dir_, {url, "--topics", "all", "--duration", "6", "--print", "3",
                                        "--print-topic", "dtr/foxglove/tf=400"});
  ASSERT_TRUE(r.summary.is_object()) << r.err;
  EXPECT_EQ(r.rc, 0) << r.summary.dump() << r.err;
  EXPECT_TRUE(r.summary["ok"].get<bool>()) << r.summary["errors"].dump();
  EXPECT_EQ(r.summary["serverInfo"]["name"], "dtr-foxglove");
  EXPECT_EQ(r.summary["serverInfo"]["capabilities"], json::array({"time"}));
  EXPECT_GT(r.summary["time"]["messages"].get<int>(), 100);  // 50 Hz for 6 s

  // Every topic of the topic table, omgidl / cdr, and the Foxglove schema channels.
  std::map<std::string, json> channels;
  for (const auto& c : r.summary["channels"]) channels[c["topic"]] = c;
  for (const auto& spec : topics::kAll) {
    ASSERT_TRUE(channels.count(spec.name)) << spec.name;
    const json& c = channels[spec.name];
    EXPECT_EQ(c["encoding"], "cdr") << spec.name;
    EXPECT_EQ(c["schemaEncoding"], "omgidl") << spec.name;
    EXPECT_EQ(c["schemaName"].get<std::string>().rfind("dtr::msg::", 0), 0u) << spec.name;
    EXPECT_GE(r.summary["counts"][spec.name].get<int>(), spec.name == std::string(topics::kHealth.name) ? 1 : 5)
        << spec.name;
  }
  const std::map<std::string, std::string> derived{{"dtr/foxglove/tf", "foxglove::FrameTransform"},
                                                   {"dtr/foxglove/scan_left", "foxglove::LaserScan"},
                                                   {"dtr/foxglove/scan_right", "foxglove::LaserScan"},
                                                   {"dtr/foxglove/legs", "foxglove::SceneUpdate"},
                                                   {"dtr/foxglove/path", "foxglove::SceneUpdate"}};
  for (const auto& [topic, schema] : derived) {
    ASSERT_TRUE(channels.count(topic)) << topic;
    EXPECT_EQ(channels[topic]["schemaName"], schema);
    EXPECT_EQ(channels[topic]["schemaEncoding"], "omgidl");
  }
  for (const char* t : {"dtr/foxglove/tf", "dtr/foxglove/scan_left", "dtr/foxglove/legs", "dtr/foxglove/path"}) {
    EXPECT_GE(r.summary["counts"][t].get<int>(), 5) << t;
  }
  EXPECT_EQ(r.summary["counts"]["dtr/foxglove/scan_right"], 0);  // the publisher's scans are the left LRF's

  // Decoded values = the published ones.
  const auto wrench = of_topic(r.messages, topics::kWrench.name);
  ASSERT_FALSE(wrench.empty());
  for (const auto& m : wrench) {
    const std::uint32_t i = index_of(m);
    EXPECT_EQ(m["frame_id"], "ft_sensor_link");
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m["force"][k].get<double>(), value(i, k));
      EXPECT_EQ(m["torque"][k].get<double>(), -value(i, k));
    }
    EXPECT_EQ(m["rdt_sequence"].get<std::uint32_t>(), i * 2);
    EXPECT_EQ(m["fault"].get<bool>(), i % 7 == 0);
  }
  const auto joints = of_topic(r.messages, topics::kJointState.name);
  ASSERT_FALSE(joints.empty());
  for (const auto& m : joints) {
    const std::uint32_t i = index_of(m);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(m["position"][k].get<double>(), value(i, k));
  }
  const auto scans = of_topic(r.messages, topics::kLaserScan.name);
  ASSERT_FALSE(scans.empty());
  for (const auto& m : scans) {
    const std::uint32_t i = index_of(m);
    ASSERT_EQ(m["ranges"].size(), 1081u);
    for (std::uint32_t k = 0; k < 1081; k += 97) {
      EXPECT_EQ(m["ranges"][k].get<double>(), static_cast<double>(static_cast<float>((i + k) % 1000) * 0.01f));
    }
  }
  // foxglove::LaserScan from the scans.
  const auto fscans = of_topic(r.messages, "dtr/foxglove/scan_left");
  ASSERT_FALSE(fscans.empty());
  for (const auto& m : fscans) {
    EXPECT_EQ(m["frame_id"], "lrf_left_link");
    EXPECT_EQ(m["start_angle"].get<double>(), static_cast<double>(-2.35619449f));
    EXPECT_NEAR(m["end_angle"].get<double>(), -2.35619449 + 1080 * 0.00436332, 1e-5);
    ASSERT_EQ(m["ranges"].size(), 1081u);
    EXPECT_EQ(m["pose"]["orientation"]["w"], 1.0);
    std::size_t invalid = 0;
    for (const auto& v : m["ranges"]) {
      if (v.is_null()) {
        ++invalid;
      } else {
        EXPECT_GE(v.get<double>(), static_cast<double>(0.06f));  // below range_min -> NaN
      }
    }
    EXPECT_GE(invalid, 6u);  // 0.00 .. 0.05 of each 10 m sweep of the test pattern
  }
  // foxglove::FrameTransform: the URDF's fixed LRF mount and odometry.
  const auto tfs = of_topic(r.messages, "dtr/foxglove/tf");
  bool lrf = false, odom = false;
  for (const auto& m : tfs) {
    if (m["child_frame_id"] == "lrf_left_link") {
      lrf = true;
      EXPECT_EQ(m["parent_frame_id"], "base_link");
      EXPECT_GT(m["translation"]["x"].get<double>(), 0.0);  // front-left corner
      EXPECT_GT(m["translation"]["y"].get<double>(), 0.0);
      EXPECT_GT(m["timestamp"]["sec"].get<std::uint32_t>(), 1700000000u);  // server time
    }
    if (m["child_frame_id"] == "base_link") {
      odom = true;
      EXPECT_EQ(m["parent_frame_id"], "odom");
    }
  }
  EXPECT_TRUE(lrf);
  EXPECT_TRUE(odom);
  // foxglove::SceneUpdate of the legs: cylinders at the tracked positions.
  const auto legs = of_topic(r.messages, "dtr/foxglove/legs");
  const auto raw_legs = of_topic(r.messages, topics::kLegTracks.name);
  ASSERT_FALSE(legs.empty());
  for (const auto& u : legs) {
    ASSERT_EQ(u["entities"].size(), 1u);
    const json& e = u["entities"][0];
    EXPECT_EQ(e["frame_id"], "base_link");
    ASSERT_EQ(e["cylinders"].size(), 2u);
    const double x = e["cylinders"][0]["pose"]["position"]["x"].get<double>();
    const double y = e["cylinders"][0]["pose"]["position"]["y"].get<double>();
    // The test pattern: left leg at (value(i, 0), value(i, 1)) for some i.
    const double i = x * 8;
    EXPECT_EQ(std::floor(i), i);
    EXPECT_EQ(y, value(static_cast<std::uint32_t>(i), 1));
  }
  ASSERT_FALSE(of_topic(r.messages, "dtr/foxglove/path").empty());
  EXPECT_EQ(of_topic(r.messages, "dtr/foxglove/path")[0]["entities"][0]["id"], "desired_path");

  // tools/foxglove-layout.json names only advertised channels and fields they have.
  std::ifstream lf(std::string(DTR_SOURCE_DIR) + "/tools/foxglove-layout.json");
  const json layout = json::parse(lf, nullptr, false);
  ASSERT_TRUE(layout.is_object()) << "tools/foxglove-layout.json is not JSON";
  std::size_t checked = 0;
  for (const auto& [id, cfg] : layout["configById"].items()) {
    if (cfg.contains("topics")) {
      for (const auto& [topic, _] : cfg["topics"].items()) EXPECT_TRUE(channels.count(topic)) << id << ": " << topic;
    }
    std::vector<std::string> paths;
    if (cfg.contains("topicPath")) paths.push_back(cfg["topicPath"]);
    if (cfg.contains("paths")) {
      for (const auto& p : cfg["paths"]) paths.push_back(p["value"]);
    }
    for (const auto& path : paths) {
      const std::size_t end = path.find_first_of(".{");
      const std::string topic = path.substr(0, end);
      ASSERT_TRUE(channels.count(topic)) << id << ": " << path;
      if (end == std::string::npos) continue;
      const std::size_t dot = path.find('.', path[end] == '{' ? path.find('}') : end);
      const std::string field = path.substr(dot + 1, path.find_first_of(".[", dot + 1) - dot - 1);
      const auto sample = of_topic(r.messages, topic);
      ASSERT_FALSE(sample.empty()) << topic;
      EXPECT_TRUE(sample[0].contains(field)) << id << ": " << path << ": no field " << field;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10u);

  bridge_.signal(SIGINT);
  EXPECT_EQ(bridge_.wait(20), 0) << bridge_.err();
  EXPECT_NE(bridge_.err().find("1 client(s) served"), std::string::npos) << bridge_.err();
}

TEST_F(Bridge, ReadsOnlyWhatIsSubscribedAndStopsAfterUnsubscribe) {
  const std::string url = start_bridge();
  ASSERT_FALSE(url.empty());
  const ClientRun r = run_client(dir_, {url, "--topics", "dtr/ft/wrench,dtr/health", "--duration", "4",
                                        "--unsubscribe-after", "2.5", "--print", "0", "--print-topic",
                                        "dtr/health=1000"});
  ASSERT_TRUE(r.summary.is_object()) << r.err;
  EXPECT_TRUE(r.summary["ok"].get<bool>()) << r.summary["errors"].dump();
  EXPECT_GT(r.summary["counts"]["dtr/ft/wrench"].get<int>(), 100);
  EXPECT_EQ(r.summary["afterUnsubscribe"], 0);
  // The bridge's own health: two DDS readers open (wrench, health), none for the rest.
  double readers = -1, clients = -1;
  for (const auto& h : of_topic(r.messages, topics::kHealth.name)) {
    if (h["component_name"] != "foxglove") continue;
    for (const auto& c : h["counters"]) {
      if (c["name"] == "dds_readers") readers = c["value"].get<double>();
      if (c["name"] == "clients") clients = c["value"].get<double>();
    }
  }
  EXPECT_EQ(readers, 2.0);
  EXPECT_EQ(clients, 1.0);
  EXPECT_TRUE(eventually(5, [&] { return bridge_.err().find("dtr/ft/wrench: reader closed") != std::string::npos; }))
      << bridge_.err();
  EXPECT_EQ(bridge_.err().find("dtr/laser/scan: reader opened"), std::string::npos);
  bridge_.signal(SIGTERM);
  EXPECT_EQ(bridge_.wait(20), 0) << bridge_.err();
}

TEST_F(Bridge, ASlowClientLosesTheOldestFramesNotTheBridge) {
  // A 16-frame queue and a client that stops reading its socket for 6 s: the socket buffers
  // fill, the queue overflows, the oldest frames go (counted); the client then reads on.
  const std::string url = start_bridge({"--queue-messages", "16"});
  ASSERT_FALSE(url.empty());
  const ClientRun r = run_client(dir_, {url, "--topics", "all", "--duration", "9", "--stall-after", "1",
                                        "--stall-for", "6", "--print", "0"});
  ASSERT_TRUE(r.summary.is_object()) << r.err;
  EXPECT_TRUE(r.summary["ok"].get<bool>()) << r.summary["errors"].dump();
  EXPECT_GT(r.summary["counts"]["dtr/ft/wrench"].get<int>(), 100);
  bridge_.signal(SIGINT);
  EXPECT_EQ(bridge_.wait(20), 0) << bridge_.err();
  const std::regex re("data frames sent, ([0-9]+) dropped \\(slow clients\\)");
  std::smatch m;
  const std::string err = bridge_.err();
  ASSERT_TRUE(std::regex_search(err, m, re)) << err;
  EXPECT_GT(std::stoull(m[1]), 0u) << err;
  EXPECT_NE(err.find("data frames dropped (slow client)"), std::string::npos) << err;
}

TEST_F(Bridge, RefusesClientsWithoutTheSubprotocolAndSaysWhy) {
  const std::string url = start_bridge();
  ASSERT_FALSE(url.empty());
  const std::string port = url.substr(url.rfind(':') + 1);
  std::string out;
  const int rc = run({"/usr/bin/env", "node", "-e",
                      "fetch('http://127.0.0.1:" + port + "/').then(async r => { console.log(r.status, await r.text()); })"},
                     tmp_, 30, &out);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("400"), std::string::npos) << out;
  EXPECT_NE(out.find("foxglove.websocket.v1"), std::string::npos) << out;
  // A second bridge on the same port: a clear error, exit 1.
  std::string err;
  EXPECT_EQ(run({bin("dtr-foxglove"), "--port", port, "--domain", domain_, "--qos", loopback_qos()}, tmp_, 30, nullptr, &err), 1);
  EXPECT_NE(err.find("dtr-foxglove: error: cannot listen on 127.0.0.1:" + port), std::string::npos) << err;
}

TEST_F(Bridge, RecorderWritesTheFoxgloveChannelsIntoTheMcap) {
  std::string why;
  const std::string checker = mcap_checker(why);
  ASSERT_FALSE(checker.empty()) << "this test needs the MCAP checker's npm packages: " << why;
  const std::string file = tmp_ + "/rec.mcap";
  std::string err;
  ASSERT_EQ(run({bin("dtr-record"), "-o", file, "--duration", "3", "--domain", domain_, "--qos", loopback_qos()},
                tmp_, 60, nullptr, &err),
            0)
      << err;
  std::vector<std::string> lines;
  std::string cerr;
  const int rc = run_checker(checker, {file, "--decode"}, lines, &cerr);
  ASSERT_FALSE(lines.empty()) << cerr;
  const json summary = json::parse(lines.back());
  EXPECT_EQ(rc, 0) << lines.back() << cerr;
  EXPECT_TRUE(summary["ok"].get<bool>()) << summary["errors"].dump();
  std::map<std::string, std::vector<json>> by_topic;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    json j = json::parse(lines[i], nullptr, false);
    if (j.is_object() && j.contains("topic")) by_topic[j["topic"]].push_back(j["message"]);
  }
  for (const char* t : {"dtr/foxglove/tf", "dtr/foxglove/scan_left", "dtr/foxglove/legs", "dtr/foxglove/path"}) {
    EXPECT_GE(by_topic[t].size(), 5u) << t;
    ASSERT_TRUE(summary["channels"].contains(t)) << summary["channels"].dump();
  }
  bool lrf = false;
  for (const auto& m : by_topic["dtr/foxglove/tf"]) lrf = lrf || m["child_frame_id"] == "lrf_right_link";
  EXPECT_TRUE(lrf);
  for (const auto& m : by_topic["dtr/foxglove/scan_left"]) {
    EXPECT_EQ(m["frame_id"], "lrf_left_link");
    EXPECT_EQ(m["ranges"].size(), 1081u);
  }
  for (const auto& u : by_topic["dtr/foxglove/legs"]) EXPECT_EQ(u["entities"][0]["cylinders"].size(), 2u);
  // Our own topics are still there, decoded.
  EXPECT_GE(by_topic[topics::kWrench.name].size(), 100u);
}

}  // namespace
}  // namespace dtr::testing
