#pragma once
// DDS Security of every participant (docs/security.md): the builtin PKI-DH authentication,
// Access-Permissions access control and AES-GCM-GMAC crypto plugins of Fast DDS 2.9, from
// the folder scripts/make-pki.sh makes:
//   DIR/ca/ca.cert.pem        identity CA and permissions CA
//   DIR/governance.p7s        the signed domain governance
//   DIR/<identity>/cert.pem, key.pem, permissions.p7s
// and the rule that binds the operator's stop requests to the operator's certificate.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <dtr/msg/dtr.h>

#include <string>

namespace dtr {

// The identity (certificate folder) of a participant name, in one place: the component
// folder-like name. "dtr-ft-sensor" -> "ft_sensor", "dtr-record" -> "recorder",
// "launch" -> "launcher"; a name that already is an identity stays as it is.
std::string security_identity(const std::string& participant_name);

// The files of `identity` in `dir` (absolute paths). Throws DdsError naming a missing or
// unreadable file and the identity.
struct SecurityFiles {
  std::string ca;           // DIR/ca/ca.cert.pem
  std::string governance;   // DIR/governance.p7s
  std::string certificate;  // DIR/<identity>/cert.pem
  std::string private_key;  // DIR/<identity>/key.pem
  std::string permissions;  // DIR/<identity>/permissions.p7s
};
SecurityFiles security_files(const std::string& dir, const std::string& identity);

// Sets the dds.sec.* properties of `qos` for `identity` in `dir` (replacing any already
// there). Throws DdsError as security_files() does.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity);

// --- Who may reset: the operator, authenticated (docs/security.md, "The operator's topic") ---
// The operator identity writes its stop requests (STOP, CLEAR_OWN, RESET) on
// topics::kOperatorStop, which only the operator's certificate may write (permissions), and
// never on dtr/safety/stop. A reader feeds every StopRequest through admit_stop_request()
// before its stop latch:
//   - from the operator's topic: accepted, header.source set to "operator" (the certificate
//     says who wrote it, not the string);
//   - from dtr/safety/stop with source "operator": a STOP is kept (a stop is always obeyed),
//     a CLEAR_OWN or RESET is refused (returns the reason): on a secured domain nobody but
//     the operator can write the operator's topic, so a release claiming to be the operator
//     anywhere else is a forgery;
//   - anything else: unchanged (the latch applies its own rules).
// Returns nullptr when the request goes on to the latch. noexcept, no allocation.
inline constexpr const char* kOperatorIdentity = "operator";  // identity::kOperator
enum class StopChannel { stop_topic, operator_topic };
const char* admit_stop_request(msg::StopRequest& request, StopChannel channel) noexcept;

}  // namespace dtr
