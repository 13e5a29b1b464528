#pragma once
// The options every executable has (SYSTEM.md section 7): --config, --domain, --qos,
// --log-level, --version ("dtr-NAME VERSION", the project version from CMake), --security; --help
// comes from CLI11.
#include <CLI/CLI.hpp>

#include <string>

#include "dtr/common/dds.hpp"

namespace dtr {

// The project version ("0.1.0").
const char* version() noexcept;
// Adds --version to an executable that does not use add_common_options(); parse with
// parse_command_line() or catch CLI::CallForVersion (app.exit() prints it, returns 0).
void add_version_flag(CLI::App& app);

struct CommonOptions {
  std::string config;       // YAML; defaults to config/<component>.yaml
  int domain = 0;
  std::string qos;          // Fast DDS XML; defaults to config/qos/loopback.xml
  std::string log_level = "info";
  std::string security;     // DDS Security folder (scripts/make-pki.sh); empty = off

  DdsOptions dds(const std::string& participant_name) const;
};

// Adds the common options to `app`; `default_config` is the file name under config/
// (empty: the component has no configuration file).
void add_common_options(CLI::App& app, CommonOptions& options, const std::string& default_config);

// Parses argv and sets up logging. Returns -1 to continue, or the exit status to return
// from main at once (0 after --help or --version, 2 after a usage error with a one-line
// message).
int parse_command_line(CLI::App& app, int argc, char** argv, const CommonOptions& options);

}  // namespace dtr
