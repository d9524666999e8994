// The bus's side of DDS Security: which enclave a participant runs as, and the builtin plugins'
// properties for it (OMG DDS Security 1.1, section 9; Fast DDS "Security" documentation).
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/dds/log/Log.hpp>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "bus/bus.hpp"
#include "security/keystore.hpp"
#include "security/pki.hpp"

namespace tp::bus {

namespace {

const std::string* property(const dds::DomainParticipantQos& pqos, const std::string& name) {
  for (const auto& p : pqos.properties().properties())
    if (p.name() == name) return &p.value();
  return nullptr;
}

std::string file_uri(const std::string& path) {
  // Fast DDS 2.9 reads "file://" + a path ("file:/abs" is an unsupported URI format).
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

SecurityStatus configure_security(const SecurityOptions& options, const std::string& name,
                                  dds::DomainParticipantQos& pqos) {
  SecurityStatus st;
  const std::string* req = property(pqos, "tp.security");
  const bool required = req && *req == "required";
  std::string keystore = options.keystore;
  // --keystore, else TP_KEYSTORE (host.env), else the profile's default.
  if (const char* env = std::getenv("TP_KEYSTORE"); keystore.empty() && env && *env) keystore = env;
  if (const auto* k = property(pqos, "tp.security.keystore"); keystore.empty() && k) keystore = *k;
  const char* insecure_env = std::getenv("TP_INSECURE");
  const bool insecure_by_env = insecure_env && std::string(insecure_env) == "1";
  if (options.insecure || insecure_by_env) {
    if (required)
      st.warning = std::string("running WITHOUT DDS Security (") +
                   (options.insecure ? "--insecure" : "TP_INSECURE=1") +
                   "): any participant may command it";
    return st;
  }
  // Under systemd the unit hands the enclave over as credentials (LoadCredential=, files named
  // as in an enclave, in a private folder only this process can read).
  std::string enclave_dir;
  if (const char* cred = std::getenv("CREDENTIALS_DIRECTORY");
      keystore.empty() && cred && *cred && std::filesystem::exists(std::string(cred) + "/cert.pem"))
    enclave_dir = cred;
  if (keystore.empty() && enclave_dir.empty()) {
    if (required)
      throw SecurityConfigError(
          "the DDS profile requires DDS Security (tp.security=required): give --keystore DIR "
          "(tp-keys init) or, to run insecurely on purpose, --insecure");
    return st;
  }
  std::string identity = options.identity;
  if (identity.empty()) {
    std::string host;
    if (const char* env = std::getenv("TP_HOST"); env && *env) host = env;
    if (const auto* h = property(pqos, "tp.security.host"); host.empty() && h) host = *h;
    if (host.empty())
      throw SecurityConfigError("no host for the DDS Security identity of '" + name +
                                "': give --identity HOST/NAME (or TP_HOST)");
    identity = host + "/" + name;
  }
  auto files = security::enclave_files(keystore, identity);
  if (!enclave_dir.empty()) files = security::enclave_files_in(enclave_dir);
  security::EnclaveStatus enclave;
  try {
    enclave = security::check_enclave(files, std::time(nullptr));
  } catch (const security::PkiError& e) {
    throw SecurityConfigError("DDS Security identity " + identity + ": " + e.what() +
                              (enclave_dir.empty() ? " (tp-keys list " + keystore + ")" : ""));
  }
  auto& props = pqos.properties().properties();
  auto set = [&](const std::string& k, const std::string& v) {
    for (auto& p : props)
      if (p.name() == k) {
        p.value() = v;
        return;
      }
    props.emplace_back(k, v);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(files.cert));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(files.key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file_uri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  st.secured = true;
  st.identity = identity;
  st.subject = enclave.subject;
  st.not_after_s = static_cast<std::int64_t>(enclave.not_after);
  return st;
}

SecurityEvents& SecurityEvents::instance() {
  static SecurityEvents e;
  return e;
}

void SecurityEvents::set_program(const std::string& name) {
  std::lock_guard<std::mutex> lk(m_);
  program_ = name;
}

void SecurityEvents::add(const std::string& text) {
  std::lock_guard<std::mutex> lk(m_);
  events_.push_back(text);
  ++total_;
  if (events_.size() > 64) events_.erase(events_.begin(), events_.begin() + 32);
  if (std::find(printed_.begin(), printed_.end(), text) == printed_.end() &&
      printed_.size() < 256) {
    printed_.push_back(text);
    std::cerr << program_ << ": DDS Security: " << text << std::endl;
  }
}

std::vector<std::string> SecurityEvents::since(std::uint64_t& seen) {
  std::lock_guard<std::mutex> lk(m_);
  std::vector<std::string> out;
  const std::uint64_t first = total_ - events_.size();
  for (std::uint64_t i = std::max(seen, first); i < total_; ++i) out.push_back(events_[i - first]);
  seen = total_;
  return out;
}

std::string SecurityEvents::last_reason() {
  std::lock_guard<std::mutex> lk(m_);
  return reason_;
}

void SecurityEvents::note_reason(const std::string& reason) {
  std::lock_guard<std::mutex> lk(m_);
  reason_ = reason;
}

std::uint64_t SecurityEvents::count() {
  std::lock_guard<std::mutex> lk(m_);
  return total_;
}

namespace {

namespace flog = eprosima::fastdds::dds;

/// Fast DDS's messages end with " (./src/cpp/...:LINE)": the reason without it.
std::string strip_source(std::string m) {
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  const auto at = m.rfind(" (./src/");
  if (at != std::string::npos && m.back() == ')') m.erase(at);
  while (!m.empty() && (m.back() == ' ' || m.back() == '.')) m.pop_back();
  return m;
}

/// Replaces Fast DDS's stdout consumer: errors are printed as before; the security plugins'
/// warnings and errors become reasons and events (SecurityEvents). With TP_DDS_LOG=warning in
/// the environment every Fast DDS warning is printed too (to diagnose a pair that matched but
/// passes nothing: "No key material yet", "Cannot decode writer RTPS submessage").
class SecurityLogConsumer : public flog::LogConsumer {
 public:
  void Consume(const flog::Log::Entry& e) override {
    const std::string& cat = e.context.category ? std::string(e.context.category) : std::string();
    const std::string msg = strip_source(e.message);
    if (verbose_ && e.kind == flog::Log::Kind::Warning)
      std::cerr << "[Fast DDS warning " << cat << "] " << msg << "\n";
    const bool security = cat.rfind("SECURITY", 0) == 0;
    if (security) {
      // Normal during every key exchange (samples before the keys arrive).
      if (msg.find("No key material yet") != std::string::npos || msg.empty()) return;
      SecurityEvents::instance().note_reason(msg);
      if (e.kind == flog::Log::Kind::Error) SecurityEvents::instance().add(msg);
      return;
    }
    if (e.kind == flog::Log::Kind::Error) std::cerr << "[Fast DDS " << cat << "] " << msg << "\n";
  }

 private:
  const bool verbose_ = [] {
    const char* v = std::getenv("TP_DDS_LOG");
    return v && std::string(v) == "warning";
  }();
};

std::string property_of(const eprosima::fastrtps::rtps::Token& token, const std::string& name) {
  for (const auto& p : token.properties())
    if (p.name() == name) return p.value();
  return "";
}

class SecurityListener : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      return;
    std::ostringstream g;
    g << info.info.m_guid;
    // What the peer claims in its (unauthenticated) announcement: for the log only.
    std::string who = property_of(info.info.identity_token_, "dds.cert.sn");
    const std::string ca = property_of(info.info.identity_token_, "dds.ca.sn");
    if (who.empty()) who = "no identity (an unsecured participant)";
    if (!ca.empty()) who += " of CA " + ca;
    who += ", participant '" + info.info.m_participantName.to_string() + "'";
    std::lock_guard<std::mutex> lk(m_);
    claims_[g.str()] = who;
  }
  void onParticipantAuthentication(
      dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream g;
    g << info.guid;
    std::string who;
    {
      std::lock_guard<std::mutex> lk(m_);
      if (info.status ==
          eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
        refused_.erase(g.str());
        return;
      }
      // Fast DDS retries a failed handshake about once a second: one event per peer.
      if (!refused_.insert(g.str()).second) return;
      const auto it = claims_.find(g.str());
      who = it == claims_.end() ? "unknown" : it->second;
    }
    const std::string reason = SecurityEvents::instance().last_reason();
    SecurityEvents::instance().add("refused participant " + g.str() + " (claims " + who + ")" +
                                   (reason.empty() ? "" : ": " + reason));
  }

 private:
  std::mutex m_;
  std::map<std::string, std::string> claims_;
  std::set<std::string> refused_;
};

}  // namespace

std::unique_ptr<dds::DomainParticipantListener> make_security_listener(const std::string& program) {
  static std::once_flag once;
  std::call_once(once, [] {
    flog::Log::ClearConsumers();
    flog::Log::RegisterConsumer(std::make_unique<SecurityLogConsumer>());
    flog::Log::SetVerbosity(flog::Log::Kind::Warning);
  });
  SecurityEvents::instance().set_program(program);
  return std::make_unique<SecurityListener>();
}

}  // namespace tp::bus
