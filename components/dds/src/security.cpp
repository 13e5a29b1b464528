#include "dtr/common/security.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "dtr/common/dds.hpp"

namespace dtr {

namespace fs = std::filesystem;

std::string security_identity(const std::string& participant_name) {
  std::string n = participant_name;
  if (n.rfind("dtr-", 0) == 0) n = n.substr(4);
  for (char& c : n) {
    if (c == '-') c = '_';
  }
  if (n == "record") return "recorder";
  if (n == "launch") return "launcher";
  return n;
}

namespace {

std::string need_file(const fs::path& p, const std::string& what, const std::string& identity) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  if (ec || !fs::is_regular_file(a, ec)) {
    throw DdsError("--security: " + p.string() + " (" + what + " of identity '" + identity +
                   "') does not exist; make the folder with scripts/make-pki.sh DIR");
  }
  if (!std::ifstream(a)) {
    throw DdsError("--security: " + a.string() + " (" + what + " of identity '" + identity +
                   "') cannot be read");
  }
  return a.lexically_normal().string();
}

void set_property(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name,
                  const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  props.emplace_back(name, value);
}

}  // namespace

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  if (identity.empty() || identity.find('/') != std::string::npos || identity == "." ||
      identity == "..") {
    throw DdsError("--security: '" + identity + "' is not an identity name (a folder of " + dir + ")");
  }
  const fs::path d(dir);
  SecurityFiles f;
  f.ca = need_file(d / "ca" / "ca.cert.pem", "CA certificate", identity);
  f.governance = need_file(d / "governance.p7s", "signed governance", identity);
  f.certificate = need_file(d / identity / "cert.pem", "certificate", identity);
  f.private_key = need_file(d / identity / "key.pem", "private key", identity);
  f.permissions = need_file(d / identity / "permissions.p7s", "signed permissions", identity);
  return f;
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity) {
  const SecurityFiles f = security_files(dir, identity);
  // The Fast DDS statistics writers (fastdds.statistics in the QoS profiles) are not in any
  // permissions; Fast DDS 2.9.1 refuses them and then crashes (SIGSEGV in
  // DataWriterImpl::enable), so a secured participant runs without them (docs/security.md).
  auto& props = qos.properties().properties();
  for (auto it = props.begin(); it != props.end();) {
    it = it->name() == "fastdds.statistics" ? props.erase(it) : it + 1;
  }
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set_property(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  set_property(qos, auth + "identity_ca", "file://" + f.ca);
  set_property(qos, auth + "identity_certificate", "file://" + f.certificate);
  set_property(qos, auth + "private_key", "file://" + f.private_key);
  set_property(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  set_property(qos, access + "permissions_ca", "file://" + f.ca);
  set_property(qos, access + "governance", "file://" + f.governance);
  set_property(qos, access + "permissions", "file://" + f.permissions);
  set_property(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

const char* admit_stop_request(msg::StopRequest& request, StopChannel channel) noexcept {
  if (channel == StopChannel::operator_topic) {
    request.header().source(kOperatorIdentity);
    return nullptr;
  }
  if (std::strcmp(request.header().source().c_str(), kOperatorIdentity) != 0) return nullptr;
  // Claims to be the operator on dtr/safety/stop, where the operator never writes.
  // A stop (or an unknown command, which receivers take as a stop) is always obeyed.
  if (request.command() != msg::STOP_CMD_CLEAR_OWN && request.command() != msg::STOP_CMD_RESET) return nullptr;
  return "a release claiming to be the operator on dtr/safety/stop was refused: the operator's "
         "requests come on dtr/safety/operator only";
}

}  // namespace dtr
