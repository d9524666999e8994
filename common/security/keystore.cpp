#include "security/keystore.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "security/pki.hpp"

namespace fs = std::filesystem;

namespace tp::security {

namespace {

constexpr std::time_t kDay = 24 * 3600;

void make_dir(const std::string& path, bool secret) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw PkiError("cannot create " + path + ": " + ec.message());
  fs::permissions(path, secret ? fs::perms::owner_all : fs::perms(0755), ec);
  if (ec) throw PkiError("cannot set permissions of " + path + ": " + ec.message());
}

bool is_file(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

EnclaveFiles enclave_files(const std::string& keystore, const std::string& identity_id) {
  return enclave_files_in(keystore + "/enclaves/" + identity_id);
}

EnclaveFiles enclave_files_in(const std::string& dir) {
  EnclaveFiles f;
  f.dir = dir;
  f.identity_ca = f.dir + "/identity_ca.cert.pem";
  f.permissions_ca = f.dir + "/permissions_ca.cert.pem";
  f.governance = f.dir + "/governance.p7s";
  f.cert = f.dir + "/cert.pem";
  f.key = f.dir + "/key.pem";
  f.permissions = f.dir + "/permissions.p7s";
  return f;
}

EnclaveStatus check_enclave(const EnclaveFiles& f, std::time_t now) {
  for (const auto* p :
       {&f.identity_ca, &f.permissions_ca, &f.governance, &f.cert, &f.key, &f.permissions})
    if (!is_file(*p))
      throw PkiError("enclave " + f.dir + ": missing " + fs::path(*p).filename().string());
  const auto cert = cert_from_pem(read_text(f.cert));
  const auto ca = cert_from_pem(read_text(f.identity_ca));
  const auto info = cert_info(cert.get());
  try {
    verify_cert_chain(cert.get(), ca.get(), 0, false);
  } catch (const PkiError& e) {
    throw PkiError(f.cert + ": not issued by " + f.identity_ca + ": " + e.what());
  }
  // A certificate out of its validity is refused by DDS Security with a bare "initialization
  // error": say which dates.
  if (now != 0 && now > info.not_after)
    throw PkiError(f.cert + " (" + info.subject + ") expired on " + iso_utc(info.not_after) +
                   "Z (tp-keys renew)");
  if (now != 0 && now < info.not_before)
    throw PkiError(f.cert + " (" + info.subject + ") is not valid before " +
                   iso_utc(info.not_before) + "Z");
  return {info.subject, info.not_before, info.not_after};
}

Keystore::Keystore(std::string root) : root_(std::move(root)) {}

bool Keystore::exists() const {
  return is_file(root_ + "/deployment.yaml");
}

Deployment Keystore::deployment() const {
  if (!exists())
    throw PkiError(root_ + " is not a keystore (no deployment.yaml; run tp-keys init)");
  return load_deployment(root_ + "/deployment.yaml");
}

void Keystore::save(const Deployment& d) {
  write_text(root_ + "/deployment.yaml", deployment_yaml(d), false);
}

void Keystore::make_ca(const std::string& which, const std::string& cn, const Deployment& d,
                       std::time_t now) {
  const auto key = generate_key();
  CertRequest req{"CN=" + cn + ",O=" + d.name, now - 60, now + d.ca_validity_days * kDay, true};
  const auto cert = issue_cert(req, key, nullptr, key);
  write_text(priv(which + ".key.pem"), to_pem(key), true);
  write_text(pub(which + ".cert.pem"), to_pem(cert.get()), false);
}

void Keystore::init(const Deployment& d, std::time_t now) {
  make_dir(root_, false);
  make_dir(root_ + "/public", false);
  make_dir(root_ + "/private", true);
  make_dir(root_ + "/enclaves", false);
  if (!is_file(priv("identity_ca.key.pem")))
    make_ca("identity_ca", d.name + " identity CA", d, now);
  if (!is_file(priv("permissions_ca.key.pem")))
    make_ca("permissions_ca", d.name + " permissions CA", d, now);
  // Identities already in this keystore stay; new ones from `d` are added.
  Deployment merged = exists() ? deployment() : d;
  merged.name = d.name;
  merged.production = d.production;
  merged.simulation = d.simulation;
  merged.validity_days = d.validity_days;
  merged.ca_validity_days = d.ca_validity_days;
  for (const auto& id : d.identities)
    if (!merged.find(id.id())) merged.identities.push_back(id);
  save(merged);
  write_governance(merged);
  for (const auto& id : merged.identities)
    if (!is_file(enclave_files(root_, id.id()).cert))
      issue(merged, id, now - 60, now + merged.validity_days * kDay);
}

void Keystore::write_governance(const Deployment& d) {
  const auto ca = cert_from_pem(read_text(pub("permissions_ca.cert.pem")));
  const auto key = key_from_pem(read_text(priv("permissions_ca.key.pem")));
  const auto xml = governance_xml(d);
  write_text(pub("governance.xml"), xml, false);
  write_text(pub("governance.p7s"), smime_sign(xml, ca.get(), key), false);
}

void Keystore::sign_permissions(const Deployment& d, const Identity& id, std::time_t not_before,
                                std::time_t not_after) {
  const auto f = enclave_files(root_, id.id());
  const auto ca = cert_from_pem(read_text(pub("permissions_ca.cert.pem")));
  const auto key = key_from_pem(read_text(priv("permissions_ca.key.pem")));
  const auto xml = permissions_xml(d, id, not_before, not_after);
  write_text(f.dir + "/permissions.xml", xml, false);
  write_text(f.permissions, smime_sign(xml, ca.get(), key), false);
}

void Keystore::copy_public(const Identity& id) {
  const auto f = enclave_files(root_, id.id());
  write_text(f.identity_ca, read_text(pub("identity_ca.cert.pem")), false);
  write_text(f.permissions_ca, read_text(pub("permissions_ca.cert.pem")), false);
  write_text(f.governance, read_text(pub("governance.p7s")), false);
}

void Keystore::issue(const Deployment& d, const Identity& id, std::time_t not_before,
                     std::time_t not_after) {
  const auto f = enclave_files(root_, id.id());
  make_dir(f.dir, false);
  const auto ca = cert_from_pem(read_text(pub("identity_ca.cert.pem")));
  const auto ca_key = key_from_pem(read_text(priv("identity_ca.key.pem")));
  const auto key = generate_key();
  const auto cert =
      issue_cert({identity_subject(d, id), not_before, not_after, false}, key, ca.get(), ca_key);
  write_text(f.key, to_pem(key), true);
  write_text(f.cert, to_pem(cert.get()), false);
  sign_permissions(d, id, not_before, not_after);
  copy_public(id);
}

void Keystore::add(const Identity& id, std::time_t now, std::time_t not_before,
                   std::time_t not_after) {
  check_identity(id);
  auto d = deployment();
  if (d.find(id.id())) throw PkiError("identity " + id.id() + " exists (renew it instead)");
  if (not_before == 0) not_before = now - 60;
  if (not_after == 0) not_after = not_before + d.validity_days * kDay;
  if (not_after <= not_before)
    throw PkiError("identity " + id.id() + ": validity ends before it starts");
  d.identities.push_back(id);
  save(d);
  issue(d, id, not_before, not_after);
}

void Keystore::renew(const std::vector<std::string>& ids, std::time_t now, int days) {
  const auto d = deployment();
  for (const auto& want : ids)
    if (!d.find(want)) throw PkiError("no identity " + want + " in " + root_);
  if (days <= 0) days = d.validity_days;
  for (const auto& id : d.identities)
    if (ids.empty() || std::find(ids.begin(), ids.end(), id.id()) != ids.end())
      issue(d, id, now - 60, now + days * kDay);
}

std::vector<std::string> Keystore::revoke(const std::string& id_text, std::time_t now) {
  auto d = deployment();
  const auto* id = d.find(id_text);
  if (!id) throw PkiError("no identity " + id_text + " in " + root_);
  std::error_code ec;
  fs::remove_all(enclave_files(root_, id_text).dir, ec);
  d.identities.erase(std::remove_if(d.identities.begin(), d.identities.end(),
                                    [&](const Identity& i) { return i.id() == id_text; }),
                     d.identities.end());
  save(d);
  make_ca("permissions_ca", d.name + " permissions CA", d, now);
  write_governance(d);
  std::set<std::string> hosts;
  for (const auto& i : d.identities) {
    const auto f = enclave_files(root_, i.id());
    const auto info = cert_info(cert_from_pem(read_text(f.cert)).get());
    sign_permissions(d, i, info.not_before, info.not_after);
    copy_public(i);
    hosts.insert(i.host);
  }
  return {hosts.begin(), hosts.end()};
}

std::vector<Keystore::Expiry> Keystore::expiries() const {
  const auto d = deployment();
  std::vector<Expiry> out;
  for (const char* ca : {"identity_ca", "permissions_ca"}) {
    const auto info = cert_info(cert_from_pem(read_text(pub(std::string(ca) + ".cert.pem"))).get());
    out.push_back(
        {std::string(ca) == "identity_ca" ? "identity CA" : "permissions CA", info.not_after});
  }
  for (const auto& id : d.identities) {
    const auto f = enclave_files(root_, id.id());
    if (!is_file(f.cert)) {
      out.push_back({id.id() + " (no enclave)", 0});
      continue;
    }
    const auto info = cert_info(cert_from_pem(read_text(f.cert)).get());
    out.push_back({id.id() + " certificate and permissions", info.not_after});
  }
  std::sort(out.begin(), out.end(),
            [](const Expiry& a, const Expiry& b) { return a.not_after < b.not_after; });
  return out;
}

}  // namespace tp::security
