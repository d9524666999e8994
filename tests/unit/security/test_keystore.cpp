// The keystore tp-keys writes: CAs, enclaves, signed governance and permissions derived from the
// topic table, renewal, revocation, expiry.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "bus/topics.hpp"
#include "security/documents.hpp"
#include "security/keystore.hpp"
#include "security/pki.hpp"

namespace sec = tp::security;
namespace fs = std::filesystem;
namespace t = tp::bus::topic;

namespace {

const char* kDeployment = R"(name: trackpilot
production_domains: "0"
simulation_domains: "1-232"
hosts:
  vehicle: [motor_io, fusion, guidance, control, {name: control_standby, role: control}, vision]
  surface: [station, recorder]
  sim: [plant, camera, replay]
  laptop: [{name: monitor, role: observer}]
)";

struct TempKeystore {
  fs::path dir;
  TempKeystore() {
    char tmpl[] = "/tmp/tp_keystore_XXXXXX";
    dir = mkdtemp(tmpl);
  }
  ~TempKeystore() { fs::remove_all(dir); }
};

std::string read(const std::string& p) {
  return sec::read_text(p);
}

int mode_of(const std::string& p) {
  struct stat st {};
  EXPECT_EQ(stat(p.c_str(), &st), 0) << p;
  return static_cast<int>(st.st_mode & 0777);
}

/// The <topic> entries of the <publish> (or <subscribe>) blocks of the allow_rule whose
/// <domains> text contains `domains_marker`.
std::vector<std::string> topics_in(const std::string& xml, const std::string& block) {
  std::vector<std::string> out;
  const std::regex blk("<" + block + ">([\\s\\S]*?)</" + block + ">");
  const std::regex topic("<topic>([^<]*)</topic>");
  for (std::sregex_iterator b(xml.begin(), xml.end(), blk), e; b != e; ++b) {
    const std::string inner = (*b)[1];
    for (std::sregex_iterator x(inner.begin(), inner.end(), topic); x != e; ++x)
      out.push_back((*x)[1]);
  }
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ks_ = std::make_unique<sec::Keystore>(tmp_.dir.string() + "/ks");
    ks_->init(sec::parse_deployment(kDeployment, "test"), now_);
  }
  std::string perms(const std::string& id) {
    return read(sec::enclave_files(ks_->root(), id).dir + "/permissions.xml");
  }
  TempKeystore tmp_;
  std::time_t now_ = std::time(nullptr);
  std::unique_ptr<sec::Keystore> ks_;
};

}  // namespace

TEST(DomainSet, ParsesRangesAndRefusesNonsense) {
  const auto d = sec::DomainSet::parse("0, 5-9,200");
  EXPECT_TRUE(d.contains(0));
  EXPECT_TRUE(d.contains(7));
  EXPECT_FALSE(d.contains(10));
  EXPECT_EQ(d.text(), "0,5-9,200");
  for (const char* bad : {"", "x", "9-5", "233", "-1", "1-", "3x"})
    EXPECT_THROW(sec::DomainSet::parse(bad), std::invalid_argument) << bad;
}

TEST(Deployment, RefusesUnknownKeysRolesDuplicatesAndOverlaps) {
  EXPECT_NO_THROW(sec::parse_deployment(kDeployment, "ok"));
  EXPECT_THROW(sec::parse_deployment("name: a\nhost: {}\n", "k"), std::invalid_argument);
  EXPECT_THROW(sec::parse_deployment("hosts: {vehicle: [pilot]}\n", "r"), std::invalid_argument);
  EXPECT_THROW(sec::parse_deployment("hosts: {vehicle: [control, control]}\n", "d"),
               std::invalid_argument);
  EXPECT_THROW(
      sec::parse_deployment(
          "production_domains: \"0-5\"\nsimulation_domains: \"5-9\"\nhosts: {v: [control]}\n", "o"),
      std::invalid_argument);
  try {
    sec::parse_deployment("hosts: {vehicle: [pilot]}\n", "dep.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown role 'pilot'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dep.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(KeystoreTest, WritesEveryEnclaveWithPrivateKeysReadableByTheOwnerOnly) {
  const auto d = ks_->deployment();
  EXPECT_EQ(d.identities.size(), 12u);
  EXPECT_EQ(mode_of(ks_->root() + "/private"), 0700);
  EXPECT_EQ(mode_of(ks_->root() + "/private/identity_ca.key.pem"), 0600);
  EXPECT_EQ(mode_of(ks_->root() + "/private/permissions_ca.key.pem"), 0600);
  const auto ca = sec::cert_from_pem(read(ks_->root() + "/public/identity_ca.cert.pem"));
  const auto pca = sec::cert_from_pem(read(ks_->root() + "/public/permissions_ca.cert.pem"));
  EXPECT_TRUE(sec::cert_info(ca.get()).is_ca);
  for (const auto& id : d.identities) {
    const auto f = sec::enclave_files(ks_->root(), id.id());
    EXPECT_EQ(mode_of(f.key), 0600) << id.id();
    const auto st = sec::check_enclave(f);
    EXPECT_EQ(st.subject, sec::identity_subject(d, id));
    EXPECT_LE(st.not_before, now_);
    EXPECT_NEAR(static_cast<double>(st.not_after - now_), 365.0 * 86400, 120.0);
    const auto cert = sec::cert_from_pem(read(f.cert));
    EXPECT_NO_THROW(sec::verify_cert(cert.get(), ca.get(), now_));
    EXPECT_FALSE(sec::cert_info(cert.get()).is_ca);
    // The permissions verify against the permissions CA and name the certificate's subject.
    const auto signed_text = sec::smime_verify(read(f.permissions), pca.get());
    EXPECT_NE(signed_text.find("<subject_name>" + st.subject + "</subject_name>"),
              std::string::npos)
        << id.id();
    EXPECT_NE(signed_text.find("<default>DENY</default>"), std::string::npos);
    EXPECT_NO_THROW(sec::smime_verify(read(f.governance), pca.get()));
  }
}

TEST_F(KeystoreTest, GovernanceRefusesUnauthenticatedParticipantsAndProtectsEveryTopic) {
  const auto g = read(ks_->root() + "/public/governance.xml");
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<liveliness_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<rtps_protection_kind>SIGN<"), std::string::npos);
  // Payload signing does not decode in Fast DDS 2.9.1 (documents.cpp): never used.
  EXPECT_EQ(g.find("<data_protection_kind>SIGN<"), std::string::npos);
  for (const auto& e : tp::bus::topic_table())
    EXPECT_NE(g.find("<topic_expression>" + e.name + "</topic_expression>"), std::string::npos)
        << e.name;
  // Commands, missions and status are encrypted.
  for (const char* cls : {tp::bus::qos::kCommands, tp::bus::qos::kMission, tp::bus::qos::kState,
                          tp::bus::qos::kDiagnostics, tp::bus::qos::kSensors})
    EXPECT_STREQ(sec::protection_of(cls).data, "ENCRYPT") << cls;
}

TEST_F(KeystoreTest, PermissionsGiveEachRoleOnlyWhatItOwnsAndReads) {
  for (const auto& id : ks_->deployment().identities) {
    const auto p = perms(id.id());
    const auto pub = topics_in(p, "publish");
    const auto sub = topics_in(p, "subscribe");
    // Only the station writes missions and mission commands, only control track commands,
    // only motor_io the drive command.
    EXPECT_EQ(has(pub, t::kMission), id.role == "station") << id.id();
    EXPECT_EQ(has(pub, t::kMissionCommand), id.role == "station") << id.id();
    EXPECT_EQ(has(pub, t::kTrackSpeedCommand), id.role == "control") << id.id();
    EXPECT_EQ(has(pub, t::kMotorDrive), id.role == "motor_io") << id.id();
    if (id.role == "observer") {
      EXPECT_TRUE(pub.empty()) << id.id();
    }
    if (id.role == "recorder") {  // its own Health (and Fast DDS statistics), nothing else
      EXPECT_EQ(pub, (std::vector<std::string>{t::kHealth, tp::bus::kStatisticsTopicPattern}));
    }
    if (id.role == "recorder") {
      for (const auto& e : tp::bus::topic_table()) EXPECT_TRUE(has(sub, e.name)) << e.name;
    }
    if (id.role == "observer") {
      EXPECT_TRUE(has(sub, t::kNavState));
      EXPECT_TRUE(has(sub, t::kHealth));
      EXPECT_TRUE(has(sub, t::kPathStatus));
      EXPECT_FALSE(has(sub, t::kTrackSpeedCommand));
    }
    if (id.role == "replay") {
      for (const char* c : {t::kTrackSpeedCommand, t::kMotorDrive, t::kMission, t::kMissionCommand})
        EXPECT_FALSE(has(pub, c)) << c;
    }
  }
}

TEST_F(KeystoreTest, SimulationRolesAndTopicsAreGrantedOnSimulationDomainsOnly) {
  // The plant may join simulation domains only: its one allow_rule lists 1-232, not 0.
  const auto plant = perms("sim/plant");
  EXPECT_EQ(plant.find("<id>0</id>"), std::string::npos);
  EXPECT_NE(plant.find("<min>1</min><max>232</max>"), std::string::npos);
  const auto replay = perms("sim/replay");
  EXPECT_EQ(replay.find("<id>0</id>"), std::string::npos);
  // motor_io writes the simulated drive command only in its simulation-domain rule (the second).
  const auto m = perms("vehicle/motor_io");
  const auto second_rule = m.find("<allow_rule>", m.find("<allow_rule>") + 1);
  ASSERT_NE(second_rule, std::string::npos);
  EXPECT_EQ(m.find(t::kMotorDrive), m.find(t::kMotorDrive, second_rule));
  EXPECT_NE(m.substr(0, second_rule).find("<id>0</id>"), std::string::npos);
}

TEST_F(KeystoreTest, ASignedDocumentEditedAfterSigningOrSignedByAnotherCaIsRefused) {
  const auto f = sec::enclave_files(ks_->root(), "sim/replay");
  const auto pca = sec::cert_from_pem(read(f.permissions_ca));
  std::string doc = read(f.permissions);
  const auto at = doc.find("<min>1</min>");
  ASSERT_NE(at, std::string::npos);
  doc.replace(at, 12, "<min>0</min>");  // grant itself the production domain
  EXPECT_THROW(sec::smime_verify(doc, pca.get()), sec::PkiError);
  TempKeystore other;
  sec::Keystore rogue(other.dir.string() + "/ks");
  rogue.init(sec::parse_deployment(kDeployment, "rogue"), now_);
  const auto rogue_perm = read(sec::enclave_files(rogue.root(), "sim/replay").permissions);
  EXPECT_THROW(sec::smime_verify(rogue_perm, pca.get()), sec::PkiError);
  const auto rogue_cert =
      sec::cert_from_pem(read(sec::enclave_files(rogue.root(), "vehicle/control").cert));
  const auto ca = sec::cert_from_pem(read(f.identity_ca));
  EXPECT_THROW(sec::verify_cert(rogue_cert.get(), ca.get(), now_), sec::PkiError);
}

TEST_F(KeystoreTest, AddRenewRevokeAndExpiry) {
  ks_->add({"laptop", "late", "observer"}, now_, 0, now_ + 10 * 86400);
  EXPECT_THROW(ks_->add({"laptop", "late", "observer"}, now_), sec::PkiError);
  auto ex = ks_->expiries();
  ASSERT_FALSE(ex.empty());
  EXPECT_EQ(ex.front().what, "laptop/late certificate and permissions");
  ks_->renew({"laptop/late"}, now_, 400);
  ex = ks_->expiries();
  EXPECT_NE(ex.front().what, "laptop/late certificate and permissions");

  const auto revoked = sec::enclave_files(ks_->root(), "vehicle/control_standby");
  const std::string old_perm = read(revoked.permissions);
  const auto hosts = ks_->revoke("vehicle/control_standby", now_);
  EXPECT_FALSE(fs::exists(revoked.dir));
  EXPECT_FALSE(ks_->deployment().find("vehicle/control_standby"));
  EXPECT_TRUE(has(hosts, "vehicle"));
  const auto new_pca = sec::cert_from_pem(read(ks_->root() + "/public/permissions_ca.cert.pem"));
  // The revoked identity's permissions no longer verify; every other one's do (re-signed), and
  // each enclave carries the new permissions CA.
  EXPECT_THROW(sec::smime_verify(old_perm, new_pca.get()), sec::PkiError);
  for (const auto& id : ks_->deployment().identities) {
    const auto f = sec::enclave_files(ks_->root(), id.id());
    EXPECT_NO_THROW(sec::smime_verify(read(f.permissions), new_pca.get())) << id.id();
    EXPECT_EQ(read(f.permissions_ca), read(ks_->root() + "/public/permissions_ca.cert.pem"));
  }
}

TEST_F(KeystoreTest, ExplicitValidityForExpiredAndNotYetValidCertificates) {
  ks_->add({"vehicle", "old", "control"}, now_, sec::parse_utc("2020-01-01"),
           sec::parse_utc("2021-01-01"));
  ks_->add({"vehicle", "future", "control"}, now_, now_ + 30 * 86400, 0);
  const auto ca = sec::cert_from_pem(read(ks_->root() + "/public/identity_ca.cert.pem"));
  const auto old_cert =
      sec::cert_from_pem(read(sec::enclave_files(ks_->root(), "vehicle/old").cert));
  const auto future_cert =
      sec::cert_from_pem(read(sec::enclave_files(ks_->root(), "vehicle/future").cert));
  EXPECT_THROW(sec::verify_cert(old_cert.get(), ca.get(), now_), sec::PkiError);
  EXPECT_THROW(sec::verify_cert(future_cert.get(), ca.get(), now_), sec::PkiError);
  EXPECT_EQ(sec::iso_utc(sec::cert_info(old_cert.get()).not_after), "2021-01-01T00:00:00");
  // The enclave check names the dates (a service exits with them instead of Fast DDS's bare
  // "initialization error"); without a time it checks the chain only.
  const auto old_files = sec::enclave_files(ks_->root(), "vehicle/old");
  EXPECT_NO_THROW(sec::check_enclave(old_files));
  try {
    sec::check_enclave(old_files, now_);
    FAIL() << "an expired certificate passed";
  } catch (const sec::PkiError& e) {
    EXPECT_NE(std::string(e.what()).find("expired on 2021-01-01"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sec::check_enclave(sec::enclave_files(ks_->root(), "vehicle/future"), now_),
               sec::PkiError);
}
