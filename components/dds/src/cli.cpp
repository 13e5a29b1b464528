#include "dtr/common/cli.hpp"

#include <cstdio>

#include "dtr/common/config.hpp"
#include "dtr/common/log.hpp"
#include "dtr/common/version.hpp"

namespace dtr {

DdsOptions CommonOptions::dds(const std::string& participant_name) const {
  DdsOptions o;
  o.domain = domain;
  o.qos_file = qos.empty() ? default_qos_path() : qos;
  o.name = participant_name;
  o.security = security;
  return o;
}

const char* version() noexcept { return DTR_VERSION_STRING; }

void add_version_flag(CLI::App& app) {
  app.set_version_flag("--version", app.get_name() + " " + version(), "Print the version and exit");
}

void add_common_options(CLI::App& app, CommonOptions& options, const std::string& default_config) {
  add_version_flag(app);
  if (!default_config.empty()) {
    options.config = default_config_path(default_config);
    app.add_option("--config", options.config, "YAML configuration file")->capture_default_str();
  }
  app.add_option("--domain", options.domain, "DDS domain id")->capture_default_str()->check(
      CLI::Range(0, 232));
  app.add_option("--qos", options.qos,
                 "Fast DDS XML QoS profiles (default: config/qos/loopback.xml)");
  app.add_option("--security", options.security,
                 "DDS Security folder made by scripts/make-pki.sh; this process's identity is "
                 "DIR/<component>/ (docs/security.md). Default: off")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            // Empty = off, so a deployment file can pass "${SECURITY}" unconditionally.
            if (v.empty()) return {};
            return CLI::ExistingDirectory(v);
          },
          "DIR", "existing directory or empty"));
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

int parse_command_line(CLI::App& app, int argc, char** argv, const CommonOptions& options) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  init_logging(app.get_name(), options.log_level);
  return -1;
}

}  // namespace dtr
