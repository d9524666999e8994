// tp::security::Keystore — the DDS Security files of one deployment, laid out as ROS 2's SROS2
// keystore is (one enclave per process):
//
//   KEYSTORE/deployment.yaml                     the identities (tp-keys keeps it current)
//   KEYSTORE/public/identity_ca.cert.pem         CA of the identity certificates
//   KEYSTORE/public/permissions_ca.cert.pem      CA that signs governance and permissions
//   KEYSTORE/public/governance.xml, .p7s         how each topic is protected (signed)
//   KEYSTORE/private/*_ca.key.pem                the CAs' keys (0600): stay on the operator's PC
//   KEYSTORE/enclaves/HOST/NAME/                 one per service instance: cert.pem, key.pem
//                                                (0600), permissions.xml, .p7s, and copies of the
//                                                public files, so a host needs only its enclaves
//
// A service runs as one enclave (BusOptions::security). deploy/systemd/install.sh copies a host's
// enclaves into a root-only folder; private/ never leaves the machine it was made on.
#pragma once

#include <ctime>
#include <string>
#include <vector>

#include "security/documents.hpp"

namespace tp::security {

/// The files a process needs to join a secured bus as one identity.
struct EnclaveFiles {
  std::string dir;
  std::string identity_ca;     ///< identity_ca.cert.pem
  std::string permissions_ca;  ///< permissions_ca.cert.pem
  std::string governance;      ///< governance.p7s
  std::string cert;            ///< cert.pem
  std::string key;             ///< key.pem
  std::string permissions;     ///< permissions.p7s
};
EnclaveFiles enclave_files(const std::string& keystore, const std::string& identity_id);
/// The same files directly in `dir` (an enclave handed over by systemd's LoadCredential=).
EnclaveFiles enclave_files_in(const std::string& dir);

/// Checks that every file of an enclave exists, that its certificate is issued by its identity
/// CA and (when `now` is not 0) valid at `now`; returns the certificate's details. Throws
/// PkiError naming the file and problem.
struct EnclaveStatus {
  std::string subject;
  std::time_t not_before = 0, not_after = 0;
};
EnclaveStatus check_enclave(const EnclaveFiles& files, std::time_t now = 0);

class Keystore {
 public:
  explicit Keystore(std::string root);
  const std::string& root() const { return root_; }
  bool exists() const;  ///< has a deployment.yaml

  /// Creates the CAs (unless they exist), the governance document and every identity of `d`
  /// that has no enclave yet. `now`: the start of every validity.
  void init(const Deployment& d, std::time_t now);
  Deployment deployment() const;

  /// A new identity (added to deployment.yaml) with validity [not_before, not_after]; a 0
  /// not_before is now, a 0 not_after is not_before + the deployment's validity_days.
  void add(const Identity& id, std::time_t now, std::time_t not_before = 0,
           std::time_t not_after = 0);
  /// New key, certificate and permissions for each of `ids` (all when empty), valid from now
  /// for `days` (the deployment's validity_days when 0).
  void renew(const std::vector<std::string>& ids, std::time_t now, int days = 0);
  /// Takes `id` out: deletes its enclave and, because DDS Security has no revocation list and a
  /// process presents its own signed permissions, replaces the permissions CA and re-signs the
  /// governance and every other identity's permissions with the new one. The revoked identity's
  /// old permissions, signed by the old CA, are then refused everywhere the new public files are
  /// installed. Returns the hosts whose enclaves must be re-installed (all of them).
  std::vector<std::string> revoke(const std::string& id, std::time_t now);

  struct Expiry {
    std::string what;  ///< "identity CA", "vehicle/control certificate", ...
    std::time_t not_after;
  };
  /// Every certificate and permissions document with its end of validity, soonest first.
  std::vector<Expiry> expiries() const;

 private:
  void write_governance(const Deployment& d);
  void issue(const Deployment& d, const Identity& id, std::time_t not_before,
             std::time_t not_after);
  void sign_permissions(const Deployment& d, const Identity& id, std::time_t not_before,
                        std::time_t not_after);
  void copy_public(const Identity& id);
  void save(const Deployment& d);
  void make_ca(const std::string& which, const std::string& cn, const Deployment& d,
               std::time_t now);
  std::string pub(const std::string& f) const { return root_ + "/public/" + f; }
  std::string priv(const std::string& f) const { return root_ + "/private/" + f; }

  std::string root_;
};

}  // namespace tp::security
