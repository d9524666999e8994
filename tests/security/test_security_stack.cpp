// DDS Security on the simulated vehicle (label security): every process runs as its enclave of
// a keystore tp-keys makes at test time from deploy/security/deployment.yaml. The lane change is
// flown secured, and each attack of README "DDS Security" is tried against the running vehicle:
// what must hold is that the attacker is not heard and the tracks stay at 0.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "../system/stack.hpp"
#include "bus/bus.hpp"
#include "bus/mission_convert.hpp"
#include "bus/topics.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
using tp::systest::Stack;
namespace fs = std::filesystem;
namespace topic = tp::bus::topic;
namespace qos = tp::bus::qos;

namespace {

std::string deploy_dir() {
  return tp::systest::source_dir() + "/deploy";
}

std::string mission_file(const std::string& name) {
  return deploy_dir() + "/missions/" + name + ".yaml";
}

std::string read_file(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Runs a tool to completion; returns its exit code (-1 on a timeout) and leaves its output in
/// `log`.
int run(const std::vector<std::string>& argv, const std::string& log,
        std::chrono::seconds timeout = 60s) {
  const std::string name = fs::path(argv.at(0)).filename().string();
  Process p(name, argv, log);
  const auto rc = p.wait(timeout);
  if (!rc) {
    p.kill_now();
    return -1;
  }
  return *rc;
}

std::string keys_bin() {
  return tp::systest::bin_dir() + "/tp-keys";
}

/// The keystores every test here uses, made once: the deployment's own, one of a rogue CA with
/// the same identity names, and enclaves broken on purpose.
class Keys {
 public:
  static Keys& get() {
    static Keys k;
    return k;
  }
  std::string root, ks, rogue;

 private:
  Keys() {
    root = fs::temp_directory_path().string() + "/tp-security-keys-" + std::to_string(getpid());
    fs::create_directories(root);
    ks = root + "/ks";
    rogue = root + "/rogue";
    const std::string dep = deploy_dir() + "/security/deployment.yaml";
    check(run({keys_bin(), "init", ks, "--deployment", dep}, root + "/init.log"), "init");
    check(run({keys_bin(), "init", rogue, "--deployment", dep}, root + "/rogue.log"), "rogue");
    check(run({keys_bin(), "add", ks, "surface/expired", "--role", "station", "--valid-from",
               "2020-01-01", "--valid-until", "2021-01-01"},
              root + "/expired.log"),
          "expired");
    check(run({keys_bin(), "add", ks, "surface/future", "--role", "station", "--valid-from",
               "2035-01-01", "--valid-until", "2036-01-01"},
              root + "/future.log"),
          "future");
    // A station enclave whose permissions were edited after signing (a topic renamed, so the
    // XML stays valid), and one whose permissions (and permissions CA) are the rogue's.
    copy_enclave(ks, "surface/station", "surface/edited");
    const std::string ed = ks + "/enclaves/surface/edited/permissions.p7s";
    std::string text = read_file(ed);
    const auto at = text.find("tp/mission/command");
    if (at == std::string::npos) throw std::runtime_error("no mission command in " + ed);
    text.replace(at, 18, "tp/mission/commanX");
    std::ofstream(ed, std::ios::trunc) << text;
    copy_enclave(ks, "surface/station", "surface/otherca");
    for (const char* f : {"permissions.p7s", "permissions_ca.cert.pem", "governance.p7s"})
      fs::copy_file(rogue + "/enclaves/surface/station/" + f, ks + "/enclaves/surface/otherca/" + f,
                    fs::copy_options::overwrite_existing);
  }
  static void check(int rc, const char* what) {
    if (rc != 0) throw std::runtime_error(std::string("tp-keys ") + what + " failed");
  }
  static void copy_enclave(const std::string& ks, const std::string& from, const std::string& to) {
    fs::create_directories(ks + "/enclaves/" + to);
    for (const auto& e : fs::directory_iterator(ks + "/enclaves/" + from))
      fs::copy_file(e.path(), ks + "/enclaves/" + to + "/" + e.path().filename().string(),
                    fs::copy_options::overwrite_existing);
  }
};

tp::bus::BusOptions bus_options(int domain, const std::string& name, const std::string& keystore,
                                const std::string& identity) {
  tp::bus::BusOptions o;
  o.domain_id = domain;
  o.profile_file = deploy_dir() + "/dds/trackpilot.xml";
  o.vehicle_id = "tp1";
  o.name = name;
  o.security.keystore = keystore;
  o.security.identity = identity;
  return o;
}

std::string logs(Stack& s) {
  std::string out;
  for (const char* n : {"station", "plant", "motor_io", "fusion", "guidance", "control"})
    out += std::string(n) + ":\n" + Stack::tail(s.dir() + "/" + n + ".log", 8);
  return out;
}

/// Largest |track speed| of the plant over `d` of wall time, seen by the observer.
double max_track_speed(tp::bus::Bus& bus, tp::bus::Reader<tp::msg::PlantTruth>& truth,
                       std::chrono::milliseconds d, int* samples) {
  double worst = 0;
  const auto until = std::chrono::steady_clock::now() + d;
  auto seen = bus.notifier().generation();
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& t : truth.take()) {
      ++*samples;
      worst = std::max({worst, std::abs(t.left_rad_s()), std::abs(t.right_rad_s())});
    }
    seen = bus.notifier().wait(seen, 50ms);
  }
  return worst;
}

}  // namespace

// The lane change, secured end to end: same bound as the unsecured system test
// (tests/system/test_system_stack.cpp, 0.03 m). DISABLED_ (run it with
// --gtest_also_run_disabled_tests). With Fast DDS 2.9.1 and all processes started at once it
// passed 4 of 13 runs here (rtf 5 and 2, RTPS protection SIGN and NONE), later 2 of 6 (rtf 2,
// SIGN): in the others a pair of participants stayed silent (a service's Health, the drive
// feedback or a mission command never arrived), so the vehicle was not ready or the station gave
// up, or once it flew with its heading oscillating (0.16 m). Started 1.5 s apart it passed 11 of
// 12; the failure was the station, which joins a running bus and meets every participant at once.
// With the station joining again when its wait stalls (station.rejoin_after_s) 11 of 12 again,
// no rejoin needed; the failure was a vehicle pair (the tracks never turned: immobilised).
// Our reading, not proven here: 2.9.1's SecurityManager matches a remote participant's builtin
// secure endpoints through shared temporary proxy data, so two participants authenticated at
// once can be crossed (fixed upstream in 2.9.2, "Replaced SecurityManager temporary ProxyDatas
// with ProxyPools", and later, "Fix data race in PDPListener and SecurityManager").
TEST(SecurityStack, DISABLED_LaneChangeFlownSecuredCompletesWithinTheUnsecuredBound) {
  auto& keys = Keys::get();
  const std::string m = mission_file("lane_change_0p1");
  Stack s("secured_lane_change", m, 2.0, {}, false, keys.ks, 1500ms);
  tp::bus::Bus observer(bus_options(s.domain(), "observer", keys.ks, "observer/laptop"));
  auto health = observer.reader<tp::msg::Health>(topic::kHealth, qos::kDiagnostics);
  auto nav = observer.reader<tp::msg::NavState>(topic::kNavState, qos::kState);
  const auto t0 = std::chrono::steady_clock::now();
  // As an operator waits for a green station: every vehicle service OK and navigation valid.
  // Secured discovery (authentication, then key exchange per pair of endpoints) takes seconds.
  std::map<std::string, tp::msg::Health> seen;
  bool ready = false;
  while (!ready && std::chrono::steady_clock::now() - t0 < 60s) {
    for (const auto& h : health->take()) seen[h.service().to_string()] = h;
    bool all = true;
    for (const char* svc : {"plant", "motor_io", "fusion", "guidance", "control"})
      all = all && seen.count(svc) && seen[svc].state() == tp::msg::HEALTH_OK;
    bool valid = false;
    for (const auto& n : nav->take()) valid = n.valid();
    ready = all && valid;
    std::this_thread::sleep_for(100ms);
  }
  if (!ready) {
    std::string states;
    for (const auto& [svc, h] : seen)
      states += " " + svc + "=" + tp::bus::health_name(h.state()) + " (" +
                h.last_error().to_string() + ")";
    FAIL() << "the secured vehicle was not ready in 60 s; health seen:" << states << "\n"
           << logs(s);
  }
  const double ready_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "secured vehicle ready (all services OK, navigation valid) after " << ready_s
            << " s\n";
  std::this_thread::sleep_for(1s);
  const int rc = s.station({"run", m, "--out", s.dir() + "/run"}, 240s);
  ASSERT_EQ(rc, 0) << logs(s);
  const auto j = nlohmann::json::parse(std::ifstream(s.dir() + "/run/summary.json"));
  std::cout << "secured lane change: max " << j["max_cross_track_m"] << " m, RMS "
            << j["rms_cross_track_m"] << " m in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s wall\n";
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_LT(j["max_cross_track_m"].get<double>(), 0.03) << logs(s);
  EXPECT_LT(j["rms_cross_track_m"].get<double>(), 0.01) << logs(s);
  // Every vehicle service says which identity it runs as and when its certificate ends.
  std::map<std::string, tp::msg::Health> last = seen;
  for (const auto& h : health->take()) last[h.service().to_string()] = h;
  for (const char* svc : {"plant", "motor_io", "fusion", "guidance", "control"}) {
    ASSERT_TRUE(last.count(svc)) << svc << " health never seen by the observer";
    EXPECT_EQ(last[svc].identity().to_string(), std::string("vehicle/") + svc);
    const double days =
        (static_cast<double>(last[svc].identity_expires_s()) - std::time(nullptr)) / 86400.0;
    EXPECT_NEAR(days, 365.0, 1.0) << svc;
  }
  EXPECT_TRUE(s.dead().empty()) << logs(s);
}

class SecurityAttacks : public ::testing::Test {
 protected:
  void SetUp() override {
    keys_ = &Keys::get();
    stack_ = std::make_unique<Stack>("attacks", mission_file("lane_change_0p1"), 1.0,
                                     std::vector<std::string>{}, false, keys_->ks);
    // The observer must hear the plant before an attack can show the tracks stay at 0. With
    // Fast DDS 2.9.1 a secured pair of participants now and then stays silent after discovery
    // (test_security_stack's disabled lane change): a new observer participant, which
    // authenticates afresh, is tried then, up to 3 times.
    for (int attempt = 0; attempt < 3 && !heard_plant(); ++attempt) {
      health_.reset();
      truth_.reset();
      observer_.reset();
      observer_ = std::make_unique<tp::bus::Bus>(
          bus_options(stack_->domain(), "observer", keys_->ks, "observer/laptop"));
      truth_ = observer_->reader<tp::msg::PlantTruth>(topic::kPlantTruth, qos::kState);
      health_ = observer_->reader<tp::msg::Health>(topic::kHealth, qos::kDiagnostics);
      int samples = 0;
      const auto until = std::chrono::steady_clock::now() + 20s;
      while (samples == 0 && std::chrono::steady_clock::now() < until)
        max_track_speed(*observer_, *truth_, 500ms, &samples);
      heard_ = samples > 0;
      if (!heard_) std::cout << "observer attempt " << attempt + 1 << " heard no plant truth\n";
    }
    ASSERT_TRUE(heard_) << "the observer never heard the plant\n" << logs(*stack_);
  }
  bool heard_plant() const { return heard_; }
  bool heard_ = false;
  void TearDown() override {
    health_.reset();
    truth_.reset();
    observer_.reset();
    stack_.reset();
  }

  /// An attacker on the bus as `keystore`/`identity` (plain when `keystore` is empty): writes
  /// ARM and START, a RUNNING PathStatus and 2 rad/s track commands for 4 s. Asserts none of its
  /// writers matched a vehicle reader and the tracks stayed at 0.
  void attack_and_expect_nothing(const std::string& keystore, const std::string& identity) {
    tp::bus::Bus bad(bus_options(stack_->domain(), "attacker", keystore, identity));
    // An identity's own (possibly forged) permissions may refuse a writer at creation: that
    // writer cannot speak at all.
    auto make = [&](auto make_writer) -> decltype(make_writer()) {
      try {
        return make_writer();
      } catch (const tp::bus::BusError& e) {
        std::cout << identity << ": writer refused at creation: " << e.what() << "\n";
        return nullptr;
      }
    };
    auto cmd_w = make([&] {
      return bad.writer<tp::msg::MissionCommand>(topic::kMissionCommand, qos::kCommands);
    });
    auto status_w =
        make([&] { return bad.writer<tp::msg::PathStatus>(topic::kPathStatus, qos::kState); });
    auto speed_w = make([&] {
      return bad.writer<tp::msg::TrackSpeedCommand>(topic::kTrackSpeedCommand, qos::kCommands,
                                                    1000000);
    });
    // Discovery of a permitted peer on loopback takes well under 5 s (the observer matched).
    EXPECT_FALSE(cmd_w && cmd_w->wait_matched(1, 5s)) << identity << ": MissionCommand matched";
    EXPECT_FALSE(speed_w && speed_w->wait_matched(1, 1s))
        << identity << ": TrackSpeedCommand matched";
    EXPECT_FALSE(status_w && status_w->wait_matched(1, 1s)) << identity << ": PathStatus matched";
    const auto deadline = std::chrono::steady_clock::now() + 4s;
    std::thread spam([&] {
      std::uint32_t n = 0;
      while (std::chrono::steady_clock::now() < deadline) {
        tp::msg::MissionCommand c;
        c.command(n % 2 ? tp::msg::CMD_START : tp::msg::CMD_ARM);
        c.mission_id("lane_change_0p1");
        if (cmd_w) cmd_w->publish(c, 0);
        tp::msg::PathStatus st;
        st.state(tp::msg::MS_RUNNING);
        st.mission_id("lane_change_0p1");
        if (status_w) status_w->publish(st, 0);
        tp::msg::TrackSpeedCommand sc;
        sc.active(true);
        sc.left_rad_s(2.0);
        sc.right_rad_s(2.0);
        if (speed_w) speed_w->publish(sc, 0);
        ++n;
        std::this_thread::sleep_for(50ms);
      }
    });
    int samples = 0;
    const double worst = max_track_speed(*observer_, *truth_, 5s, &samples);
    spam.join();
    EXPECT_GT(samples, 20) << "the observer saw no plant truth";
    EXPECT_LT(worst, 1e-3) << identity << " moved the tracks: " << worst << " rad/s";
  }

  Keys* keys_ = nullptr;
  std::unique_ptr<Stack> stack_;
  std::unique_ptr<tp::bus::Bus> observer_;
  std::unique_ptr<tp::bus::Reader<tp::msg::PlantTruth>> truth_;
  std::unique_ptr<tp::bus::Reader<tp::msg::Health>> health_;
};

TEST_F(SecurityAttacks, UnauthenticatedParticipantIsNotMatchedAndTheTracksStayAtZero) {
  attack_and_expect_nothing("", "");
}

TEST_F(SecurityAttacks, IdentityOfARogueCaIsRefused) {
  attack_and_expect_nothing(keys_->rogue, "surface/station");
}

TEST_F(SecurityAttacks, PermissionsSignedByAnotherCaAreRefused) {
  attack_and_expect_nothing(keys_->ks, "surface/otherca");
}

TEST_F(SecurityAttacks, AuthenticatedIdentitiesWithoutPermissionCannotWriteCommands) {
  // The observer and the recorder are trusted identities, but may write nothing: the writers
  // are refused at creation (Fast DDS access control), before a sample can go out.
  for (const char* id : {"observer/laptop", "surface/recorder"}) {
    tp::bus::Bus b(bus_options(stack_->domain(), "nosy", keys_->ks, id));
    EXPECT_THROW(b.writer<tp::msg::MissionCommand>(topic::kMissionCommand, qos::kCommands),
                 tp::bus::BusError)
        << id;
    EXPECT_THROW(b.writer<tp::msg::Mission>(topic::kMission, qos::kMission), tp::bus::BusError)
        << id;
    EXPECT_THROW(b.writer<tp::msg::TrackSpeedCommand>(topic::kTrackSpeedCommand, qos::kCommands),
                 tp::bus::BusError)
        << id;
  }
  int samples = 0;
  EXPECT_LT(max_track_speed(*observer_, *truth_, 2s, &samples), 1e-3);
}

TEST_F(SecurityAttacks, EditedPermissionsExpiredAndNotYetValidCertificatesAreRefused) {
  for (const char* id : {"surface/edited", "surface/expired", "surface/future"}) {
    // Fast DDS checks its own identity and permissions when the participant is made: a
    // participant that cannot prove itself is never created (BusError), so it cannot speak.
    bool created = true;
    try {
      tp::bus::Bus b(bus_options(stack_->domain(), "bad", keys_->ks, id));
    } catch (const tp::bus::BusError& e) {
      created = false;
      std::cout << id << " refused: " << e.what() << "\n";
    }
    if (created) {
      attack_and_expect_nothing(keys_->ks, id);
    } else {
      SUCCEED();
    }
  }
}

// A run recorded on the simulated vehicle, replayed by tp-replay's own identity against a
// secured vehicle on its production domain: refused (the replay role is granted simulation
// domains only), so no vehicle reader ever matches, and the vehicle logs why.
TEST_F(SecurityAttacks, ReplayOfARecordedRunAgainstTheVehicleIsRefused) {
  const std::string bag = stack_->dir() + "/run.tpbag";
  {
    Process rec(
        "recorder",
        {tp::systest::bin_dir() + "/tp-record", "--domain", std::to_string(stack_->domain()),
         "--profile", deploy_dir() + "/dds/trackpilot.xml", "--vehicle-id", "tp1", "--keystore",
         keys_->ks, "--identity", "surface/recorder", "--out", bag},
        stack_->dir() + "/recorder.log");
    std::this_thread::sleep_for(6s);
    rec.terminate();
  }
  ASSERT_TRUE(fs::exists(bag)) << Stack::tail(stack_->dir() + "/recorder.log");
  // A second deployment whose production domain is `prod`: fusion and guidance of the vehicle
  // run there (no plant: a simulation role may not join it), on the system clock.
  const int prod = (stack_->domain() + 101) % 200 + 20;
  const std::string root = keys_->root + "/prod" + std::to_string(prod);
  fs::create_directories(root);
  std::string dep = read_file(deploy_dir() + "/security/deployment.yaml");
  const std::string p0 = "production_domains: \"0\"", s0 = "simulation_domains: \"1-232\"";
  dep.replace(dep.find(p0), p0.size(), "production_domains: \"" + std::to_string(prod) + "\"");
  dep.replace(dep.find(s0), s0.size(),
              "simulation_domains: \"0-" + std::to_string(prod - 1) + "," +
                  std::to_string(prod + 1) + "-232\"");
  std::ofstream(root + "/deployment.yaml") << dep;
  ASSERT_EQ(run({keys_bin(), "init", root + "/ks", "--deployment", root + "/deployment.yaml"},
                root + "/init.log"),
            0)
      << read_file(root + "/init.log");
  auto vehicle = [&](const std::string& name, const std::string& exe) {
    return std::make_unique<Process>(
        name,
        std::vector<std::string>{
            tp::systest::bin_dir() + "/" + exe, "--domain", std::to_string(prod), "--profile",
            deploy_dir() + "/dds/trackpilot.xml", "--config", deploy_dir() + "/config/vehicle.yaml",
            "--config", deploy_dir() + "/config/sim.yaml", "--vehicle-id", "tp1", "--clock",
            "system", "--keystore", root + "/ks", "--identity", "vehicle/" + name},
        root + "/" + name + ".log");
  };
  auto fusion = vehicle("fusion", "tp-fusion");
  auto guidance = vehicle("guidance", "tp-guidance");
  auto replay = [&](int domain, const std::string& ks, const std::string& log) {
    return run({tp::systest::bin_dir() + "/tp-replay", bag, "--domain", std::to_string(domain),
                "--profile", deploy_dir() + "/dds/trackpilot.xml", "--keystore", ks, "--identity",
                "surface/replay", "--topics", "tp/nav/state", "--wait-for", "tp/nav/state",
                "--wait-timeout", "15"},
               log, 60s);
  };
  const int refused = replay(prod, root + "/ks", root + "/replay-prod.log");
  // 3: no vehicle reader matched within --wait-timeout (2 would be a bad bag or option).
  EXPECT_EQ(refused, 3) << "the replay was not refused on the production domain:\n"
                        << read_file(root + "/replay-prod.log");
  std::cout << "replay onto the production domain: exit " << refused << "\n"
            << Stack::tail(root + "/replay-prod.log", 3);
  // The vehicle said why.
  const std::string glog = read_file(root + "/guidance.log") + read_file(root + "/fusion.log");
  EXPECT_NE(glog.find("DDS Security"), std::string::npos) << glog.substr(0, 2000);
  EXPECT_TRUE(fusion->alive() && guidance->alive());
}
