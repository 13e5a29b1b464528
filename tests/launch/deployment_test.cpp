// The deployment model: variables, defaults, errors that name the file and key, `after`
// checks, boards; the line splitter; every shipped deployment file loads.
#include <gtest/gtest.h>

#include <filesystem>

#include "dtr/common/config.hpp"
#include "dtr/launch/deployment.hpp"
#include "dtr/launch/line_splitter.hpp"

namespace dtr::launch {
namespace {

const char* kFile = R"(
name: demo
variables: {BIN: /usr/bin, DOMAIN: "7", OUT: "${BIN}/out"}
environment: {DTR_DOMAIN: "${DOMAIN}"}
boards:
  - name: head
    processes:
      - {name: a, command: "${BIN}/true", args: [--domain, "${DOMAIN}", "$$HOME"], ready_when: up}
  - name: base
    processes:
      - {name: b, command: sleep, args: ["1"], restart: on-failure, after: [a], env: {X: "${OUT}"}}
)";

TEST(Deployment, LoadsWithVariablesAndDefaults) {
  const Deployment d = Deployment::from_string(kFile, "demo.yaml");
  ASSERT_EQ(d.processes.size(), 2u);
  const ProcessSpec& a = d.processes[0];
  EXPECT_EQ(a.board, "head");
  EXPECT_EQ(a.command, "/usr/bin/true");
  EXPECT_EQ(a.args, (std::vector<std::string>{"--domain", "7", "$HOME"}));
  EXPECT_EQ(a.env.at("DTR_DOMAIN"), "7");
  EXPECT_EQ(a.restart, RestartPolicy::never);
  EXPECT_EQ(a.max_restarts, 3);
  EXPECT_TRUE(a.required);
  const ProcessSpec& b = d.processes[1];
  EXPECT_EQ(b.restart, RestartPolicy::on_failure);
  EXPECT_EQ(b.env.at("X"), "/usr/bin/out");
  EXPECT_EQ(b.after, std::vector<std::string>{"a"});
  EXPECT_EQ(b.realtime_priority, 0);
  const Deployment rt = Deployment::from_string(
      "name: rt\nboards:\n  - name: b\n    processes:\n      - {name: a, command: x, realtime_priority: 40, nice: 5}\n",
      "rt.yaml");
  EXPECT_EQ(rt.processes[0].realtime_priority, 40);
  EXPECT_EQ(rt.processes[0].nice, 5);
}

TEST(Deployment, SetOverridesAVariable) {
  const Deployment d = Deployment::from_string(kFile, "demo.yaml", {{"DOMAIN", "42"}});
  EXPECT_EQ(d.processes[0].args[1], "42");
  EXPECT_THROW((void)Deployment::from_string(kFile, "demo.yaml", {{"NOPE", "1"}}), ConfigError);
}

void expect_error(const std::string& yaml, const std::string& fragment) {
  try {
    (void)Deployment::from_string(yaml, "bad.yaml");
    FAIL() << "accepted:\n" << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(Deployment, ErrorsNameTheFileAndTheKey) {
  const std::string head = "name: x\nboards:\n  - name: b\n    processes:\n";
  expect_error(head + "      - {name: a, command: \"${NOPE}\"}\n", "unknown variable ${NOPE}");
  expect_error(head + "      - {name: a, command: x, restart: sometimes}\n", "allowed: never, on-failure, always");
  expect_error(head + "      - {name: a, command: x, colour: red}\n", "colour");
  expect_error(head + "      - {name: a, command: x}\n      - {name: a, command: y}\n", "appears twice");
  expect_error(head + "      - {name: a, command: x, after: [z]}\n", "names no process");
  expect_error(head + "      - {name: a, command: x, after: [b2]}\n      - {name: b2, command: y, after: [a]}\n",
               "cycle");
  expect_error(head + "      - {name: a, command: x, stop_timeout_s: 0}\n", "stop_timeout_s");
  expect_error(head + "      - {command: x}\n", "name");
  expect_error(head + "      - {name: a, command: x, realtime_priority: 100}\n", "realtime_priority");
}

TEST(Deployment, OnlyBoardKeepsItsProcessesAndDropsRemoteDependencies) {
  const Deployment d = Deployment::from_string(kFile, "demo.yaml").only_board("base");
  ASSERT_EQ(d.processes.size(), 1u);
  EXPECT_EQ(d.processes[0].name, "b");
  EXPECT_TRUE(d.processes[0].after.empty());
  EXPECT_THROW((void)Deployment::from_string(kFile, "demo.yaml").only_board("arm"), ConfigError);
}

TEST(Deployment, ShippedFilesLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DTR_SOURCE_DIR) + "/deploy")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW((void)Deployment::load_file(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2) << "deploy/ holds the simulated lesson and the robot deployment";
}

TEST(LineSplitter, SplitsOnNewlinesAndCarriageReturnsAndKeepsPartialLines) {
  LineSplitter s(8);
  std::vector<std::string> lines;
  auto sink = [&](const std::string& l) { lines.push_back(l); };
  s.feed("ab\ncd", 5, sink);
  EXPECT_EQ(lines, (std::vector<std::string>{"ab"}));
  s.feed("e\r\nf\rg", 6, sink);
  EXPECT_EQ(lines, (std::vector<std::string>{"ab", "cde", "f"}));
  s.feed("0123456789", 10, sink);  // longer than 8: cut
  EXPECT_EQ(lines.back(), "g0123456");
  s.flush(sink);
  EXPECT_EQ(lines.back(), "789");
}

}  // namespace
}  // namespace dtr::launch
