#pragma once
// `dtr-coach run`: the DDS shell around the coach (one student per session).
#include <string>

namespace dtr::coach {

struct RunOptions {
  std::string config;    // config/coach.yaml
  std::string mode;      // "" = the configuration's
  std::string db;        // student database
  std::string student;   // name (created on first use)
  int domain = 0;
  std::string qos;       // Fast DDS XML; "" = the default loopback profile
  std::string security;  // DDS Security folder (--security); "" = off
};

// Runs until SIGINT/SIGTERM (exit 0) or a fatal error (non-zero, one line on stderr).
int run_coach_node(const RunOptions& options);

}  // namespace dtr::coach
