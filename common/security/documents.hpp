// tp::security — the deployment description (who runs where) and the DDS Security documents
// derived from it and from the topic table (bus/topic_table.hpp): the governance document (how
// each topic class is protected) and one permissions document per identity (what it may write
// and read, on which domains).
#pragma once

#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "bus/topic_table.hpp"

namespace tp::security {

/// DDS domain ids as inclusive ranges.
struct DomainSet {
  std::vector<std::pair<int, int>> ranges;
  bool contains(int domain) const;
  bool empty() const { return ranges.empty(); }
  /// "0", "1-232", "0,5-9"
  std::string text() const;
  /// Parses "0", "1-232", "0,5-9"; throws std::invalid_argument.
  static DomainSet parse(const std::string& text);
};

struct Identity {
  std::string host;  ///< "vehicle", "surface", "sim", "observer"
  std::string name;  ///< "control_standby"
  std::string role;  ///< bus::role::k*, "control"
  /// "vehicle/control_standby": the enclave folder under the keystore, and --identity.
  std::string id() const { return host + "/" + name; }
};

struct Deployment {
  std::string name = "trackpilot";   ///< the certificates' organisation (O=)
  DomainSet production{{{0, 0}}};    ///< the vehicle's domains: no simulation role joins them
  DomainSet simulation{{{1, 232}}};  ///< domains of simulated and replayed runs
  int validity_days = 365;           ///< identity certificates and permissions documents
  int ca_validity_days = 3650;
  std::vector<Identity> identities;
  const Identity* find(const std::string& id) const;
};

/// Reads a deployment description (deploy/security/deployment.yaml); throws
/// std::invalid_argument with the file and the reason (unknown key, unknown role, bad domains,
/// a duplicate identity, an overlap of production and simulation domains).
Deployment load_deployment(const std::string& path);
Deployment parse_deployment(const std::string& yaml_text, const std::string& where);
std::string deployment_yaml(const Deployment& d);
/// Checks an identity's fields (names: [a-z0-9_]+, a known role); throws std::invalid_argument.
void check_identity(const Identity& id);

/// The certificate subject of an identity: "CN=<name>.<host>,O=<deployment name>".
std::string identity_subject(const Deployment& d, const Identity& id);

/// How one topic class is protected on the wire, and why (governance_xml() writes both).
struct Protection {
  const char* metadata;  ///< metadata_protection_kind: submessages (headers, sequence numbers)
  const char* data;      ///< data_protection_kind: the serialized payload
  const char* why;
};
Protection protection_of(const std::string& qos_class);

std::string governance_xml(const Deployment& d);
std::string permissions_xml(const Deployment& d, const Identity& id, std::time_t not_before,
                            std::time_t not_after);

}  // namespace tp::security
