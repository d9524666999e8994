// The station monitor's view (services/station/monitor_model.hpp), fed samples and times.
#include <gtest/gtest.h>

#include <string>

#include "station/monitor_model.hpp"

namespace tp::station {
namespace {

bool any_contains(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) != std::string::npos) return true;
  return false;
}

std::string join(const MonitorView& v) {
  std::string s;
  for (const auto& l : v.lines) s += l + "\n";
  for (const auto& w : v.warnings) s += "WARNING: " + w + "\n";
  return s;
}

NavSample nav_at(double x, double speed, double since_fix = 0.1) {
  NavSample n;
  n.x_m = x;
  n.y_m = 1.35;
  n.yaw_rad = 0.1;
  n.speed_m_s = speed;
  n.since_fix_s = since_fix;
  n.valid = true;
  return n;
}

PathSample running(double remaining) {
  PathSample p;
  p.mission_id = "lane_change_0p1";
  p.state = "running";
  p.progress = 0.4;
  p.cross_track_m = -0.012;
  p.remaining_m = remaining;
  return p;
}

// A healthy stack fed at 10 Hz from t0 for `seconds`.
void feed(MonitorModel& m, double t0, double seconds, double speed) {
  for (double t = t0; t < t0 + seconds; t += 0.1) {
    m.nav(nav_at(1 + speed * t, speed), t);
    m.path(running(2.0), t);
    m.fix(t);
    m.gate(GateState::Active, t);
    for (const char* s : {"control", "fusion", "guidance", "motor_io", "plant"})
      m.health({s, HealthLevel::Ok, ""}, t);
  }
}

TEST(MonitorModel, HealthyStackShowsStateHealthAndEta) {
  MonitorModel m({}, 0.0);
  feed(m, 0.0, 5.0, 0.1);
  const MonitorView v = m.view(5.0);
  ASSERT_EQ(v.lines.size(), 3u);
  EXPECT_TRUE(v.warnings.empty()) << join(v);
  EXPECT_NE(v.lines[0].find("heading 5.7 deg"), std::string::npos) << join(v);
  EXPECT_NE(v.lines[0].find("speed 0.100 m/s"), std::string::npos) << join(v);
  EXPECT_NE(v.lines[1].find("xte -0.012 m"), std::string::npos) << join(v);
  EXPECT_EQ(v.lines[2], "health: control=OK fusion=OK guidance=OK motor_io=OK plant=OK");
  ASSERT_TRUE(v.eta_s.has_value());
  EXPECT_NEAR(*v.eta_s, 20.0, 1e-9);  // 2.0 m at 0.1 m/s
  EXPECT_NE(v.lines[1].find("ETA 20 s"), std::string::npos) << join(v);
}

TEST(MonitorModel, EtaUsesTheRecentMeanSpeed) {
  MonitorConfig c;
  c.eta_window_s = 2.0;
  MonitorModel m(c, 0.0);
  feed(m, 0.0, 5.0, 0.2);   // older than the window: forgotten
  feed(m, 5.0, 2.0, 0.05);  // the last 2 s at 0.05 m/s
  ASSERT_TRUE(m.view(7.0).eta_s.has_value());
  EXPECT_NEAR(*m.view(7.0).eta_s, 2.0 / 0.05, 1.0);
  // Stopped (paused): no ETA.
  MonitorModel s({}, 0.0);
  feed(s, 0.0, 5.0, 0.0);
  EXPECT_FALSE(s.view(5.0).eta_s.has_value());
  EXPECT_NE(s.view(5.0).lines[1].find("ETA --"), std::string::npos);
}

TEST(MonitorModel, StaleNavStateIsDetectedAfterTheTimeoutAndClearedWhenItReturns) {
  MonitorConfig c;
  c.stale_after_s = 3.0;
  MonitorModel m(c, 0.0);
  feed(m, 0.0, 5.0, 0.1);
  // Only fusion stops: NavState (and fusion's Health) go quiet; the rest keeps coming.
  auto others = [&](double t) {
    m.path(running(2.0), t);
    m.fix(t);
    for (const char* s : {"control", "guidance", "motor_io", "plant"})
      m.health({s, HealthLevel::Ok, ""}, t);
  };
  for (double t = 5.0; t <= 7.5; t += 0.1) others(t);
  EXPECT_FALSE(any_contains(m.view(7.5).warnings, "NavState")) << join(m.view(7.5));
  for (double t = 7.5; t <= 9.0; t += 0.1) others(t);
  const MonitorView v = m.view(9.0);
  EXPECT_TRUE(any_contains(v.warnings, "NavState stale: not seen for 4.")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "fusion Health stale")) << join(v);
  EXPECT_NE(v.lines[2].find("fusion=STALE"), std::string::npos) << join(v);
  EXPECT_NE(v.lines[0].find("(stale)"), std::string::npos) << join(v);
  EXPECT_FALSE(v.eta_s.has_value());  // no fresh speed
  // Fusion is back.
  m.nav(nav_at(1.9, 0.1), 9.1);
  m.health({"fusion", HealthLevel::Ok, ""}, 9.1);
  const MonitorView back = m.view(9.2);
  EXPECT_FALSE(any_contains(back.warnings, "NavState")) << join(back);
  EXPECT_FALSE(any_contains(back.warnings, "stale")) << join(back);
}

TEST(MonitorModel, NeverSeenTopicsAreWarnedAfterTheGrace) {
  MonitorModel m({}, 100.0);
  EXPECT_TRUE(m.view(101.0).warnings.empty());
  const MonitorView v = m.view(104.0);
  EXPECT_TRUE(any_contains(v.warnings, "no NavState yet")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "no PathStatus yet")) << join(v);
}

TEST(MonitorModel, LostFixWarnings) {
  MonitorConfig c;
  c.fix_lost_s = 5.0;
  MonitorModel m(c, 0.0);
  feed(m, 0.0, 2.0, 0.1);
  m.nav(nav_at(1.2, 0.1, 4.0), 2.0);
  EXPECT_FALSE(any_contains(m.view(2.0).warnings, "lost fix"));
  m.nav(nav_at(1.3, 0.1, 6.5), 2.1);
  EXPECT_TRUE(any_contains(m.view(2.1).warnings, "lost fix: the last accepted pose fix is 6.5 s"))
      << join(m.view(2.1));
  // No PoseFix on the bus for longer than fix_lost_s, while NavState keeps coming.
  MonitorModel q(c, 0.0);
  feed(q, 0.0, 1.0, 0.1);
  for (double t = 1.0; t < 8.0; t += 0.1) q.nav(nav_at(1, 0.1), t);
  EXPECT_TRUE(any_contains(q.view(8.0).warnings, "lost fix: no PoseFix for 7."))
      << join(q.view(8.0));
}

TEST(MonitorModel, FailsafesAndLink) {
  MonitorModel m({}, 0.0);
  feed(m, 0.0, 2.0, 0.1);
  m.gate(GateState::Stale, 2.0);
  m.health({"motor_io", HealthLevel::Warn, "command stale: tracks stopped"}, 2.0);
  m.health({"control", HealthLevel::Error, "navigation lost"}, 2.0);
  PathSample p = running(1.0);
  p.state = "paused";
  p.reason = "link lost: no heartbeat for 5.0 s";
  p.paused_by_link_loss = true;
  m.path(p, 2.0);
  m.link(true, 3.4);
  const MonitorView v = m.view(2.0);
  EXPECT_TRUE(any_contains(v.warnings, "motor_io stopped the tracks")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "motor_io WARN: command stale")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "control ERROR: navigation lost")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "paused the mission: link lost")) << join(v);
  EXPECT_TRUE(any_contains(v.warnings, "LINK LOST: no PathStatus from the vehicle for 3.4 s"))
      << join(v);
  EXPECT_NE(v.lines[2].find("control=ERROR"), std::string::npos) << join(v);
  EXPECT_NE(v.lines[2].find("motor_io=WARN"), std::string::npos) << join(v);
  m.link(false, 0.0);
  EXPECT_FALSE(any_contains(m.view(2.0).warnings, "LINK LOST"));
}

}  // namespace
}  // namespace tp::station
