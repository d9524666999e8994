// The station's rule for arm, start and resume (services/station/readiness.hpp): every vehicle
// endpoint matched and Health heard from every vehicle service, else a refusal naming what is
// missing.
#include <gtest/gtest.h>
#include <msg/mission.h>

#include <set>

#include "station/readiness.hpp"

namespace {

using tp::station::missing_vehicle_endpoints;
using tp::station::VehicleEndpoints;

VehicleEndpoints all_matched() {
  VehicleEndpoints e;
  e.command_readers = 2;
  e.mission_readers = 1;
  e.status_writers = 1;
  e.nav_writers = 1;
  e.drive_writers = 1;
  return e;
}

TEST(Readiness, AllThereIsReady) {
  const auto missing =
      missing_vehicle_endpoints(all_matched(), [](const std::string&) { return true; });
  EXPECT_TRUE(missing.empty()) << tp::station::join_missing(missing);
}

TEST(Readiness, EachMissingEndpointIsNamed) {
  const auto heard = [](const std::string&) { return true; };
  struct Case {
    void (*clear)(VehicleEndpoints&);
    const char* named;
  };
  const Case cases[] = {
      {[](VehicleEndpoints& e) { e.command_readers = 1; }, "MissionCommand readers 1 of 2"},
      {[](VehicleEndpoints& e) { e.mission_readers = 0; }, "Mission reader (guidance)"},
      {[](VehicleEndpoints& e) { e.status_writers = 0; }, "PathStatus writer (guidance)"},
      {[](VehicleEndpoints& e) { e.nav_writers = 0; }, "NavState writer (fusion)"},
      {[](VehicleEndpoints& e) { e.drive_writers = 0; }, "TrackOdometry writer (motor_io)"},
  };
  for (const auto& c : cases) {
    VehicleEndpoints e = all_matched();
    c.clear(e);
    const auto missing = missing_vehicle_endpoints(e, heard);
    ASSERT_EQ(missing.size(), 1u) << c.named;
    EXPECT_EQ(missing[0].find(c.named), 0u) << missing[0];
  }
}

TEST(Readiness, SilentServicesAreNamedTogether) {
  const std::set<std::string> heard = {"guidance", "control"};
  const auto missing = missing_vehicle_endpoints(
      all_matched(), [&](const std::string& s) { return heard.count(s) > 0; });
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0], "Health of motor_io, fusion");
}

TEST(Readiness, NothingMatchedListsEverything) {
  const auto missing =
      missing_vehicle_endpoints(VehicleEndpoints{}, [](const std::string&) { return false; });
  EXPECT_EQ(missing.size(), 6u);
  EXPECT_EQ(tp::station::join_missing(missing).find(
                "MissionCommand readers 0 of 2 (guidance, motor_io); Mission reader (guidance); "),
            0u);
}

TEST(Readiness, OnlyMotionCommandsWait) {
  using namespace tp::msg;
  for (auto c : {CMD_ARM, CMD_START, CMD_RESUME}) EXPECT_TRUE(tp::station::needs_ready_vehicle(c));
  for (auto c : {CMD_DISARM, CMD_PAUSE, CMD_ABORT, CMD_HEARTBEAT})
    EXPECT_FALSE(tp::station::needs_ready_vehicle(c));
}

}  // namespace

// The rejoin rule: a missing list unchanged for rejoin_after_s is a stalled wait; every change
// (an endpoint matched, a restarted service's gone) starts the count again; 0 never stalls.
TEST(Readiness, AWaitStallsOnlyWhenTheMissingListStopsChanging) {
  using tp::station::StalledWait;
  const auto t0 = StalledWait::Clock::now();
  const auto at = [&](double s) {
    return t0 + std::chrono::duration_cast<StalledWait::Clock::duration>(
                    std::chrono::duration<double>(s));
  };
  StalledWait w(10.0, t0);
  EXPECT_TRUE(w.saw("Health of control", at(0)));
  EXPECT_FALSE(w.saw("Health of control", at(5)));  // not new: not printed again
  EXPECT_FALSE(w.stalled(at(9.9)));
  EXPECT_TRUE(w.saw("Health of fusion", at(9.9)));  // progress
  EXPECT_FALSE(w.stalled(at(19.8)));
  EXPECT_TRUE(w.stalled(at(19.9)));
  StalledWait never(0.0, t0);
  never.saw("Health of control", at(0));
  EXPECT_FALSE(never.stalled(at(1e6)));
}
