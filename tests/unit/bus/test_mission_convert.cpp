// tp::bus mission conversion (library Mission <-> Mission topic) and the enum names.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bus/mission_convert.hpp"
#include "guidance/mission.hpp"

using tp::guidance::Law;
using tp::guidance::LinkLossPolicy;
using tp::guidance::MissionError;

namespace {

tp::guidance::Mission mission() {
  tp::guidance::Mission m;
  m.id = "rt_lane_change";
  m.description = "not carried on the bus";
  m.waypoints = {{0.5, 1.0, 0.1}, {2.5, 1.0, 0.08}, {4.0, 2.25, 0.0}};
  m.los_k = 1.25;
  m.vehicle_length_m = 0.9;
  m.law = Law::PaperLos;
  m.accept_radius_m = 0.07;
  m.link_loss = LinkLossPolicy::Continue;
  m.link_loss_timeout_s = 7.5;
  return m;
}

template <class F>
std::string mission_error_of(F&& f) {
  try {
    f();
  } catch (const MissionError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no MissionError thrown";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(MissionConvert, ToMsgCarriesEveryField) {
  const auto msg = tp::bus::to_msg(mission());
  EXPECT_EQ(msg.mission_id(), "rt_lane_change");
  ASSERT_EQ(msg.waypoints().size(), 3u);
  EXPECT_EQ(msg.waypoints()[1].x_m(), 2.5);
  EXPECT_EQ(msg.waypoints()[1].y_m(), 1.0);
  EXPECT_EQ(msg.waypoints()[1].speed_m_s(), 0.08);
  EXPECT_EQ(msg.waypoints()[2].y_m(), 2.25);
  EXPECT_EQ(msg.los_k(), 1.25);
  EXPECT_EQ(msg.vehicle_length_m(), 0.9);
  EXPECT_EQ(msg.accept_radius_m(), 0.07);
  EXPECT_EQ(msg.law(), tp::msg::LAW_PAPER_LOS);
  EXPECT_EQ(msg.link_loss_policy(), tp::msg::LINK_LOSS_CONTINUE);
  EXPECT_EQ(msg.link_loss_timeout_s(), 7.5);
}

TEST(MissionConvert, RoundTrip) {
  const auto in = mission();
  const auto out = tp::bus::from_msg(tp::bus::to_msg(in));
  EXPECT_EQ(out.id, in.id);
  ASSERT_EQ(out.waypoints.size(), in.waypoints.size());
  for (std::size_t i = 0; i < in.waypoints.size(); ++i) {
    EXPECT_EQ(out.waypoints[i].x_m, in.waypoints[i].x_m) << i;
    EXPECT_EQ(out.waypoints[i].y_m, in.waypoints[i].y_m) << i;
    EXPECT_EQ(out.waypoints[i].speed_m_s, in.waypoints[i].speed_m_s) << i;
  }
  EXPECT_EQ(out.los_k, 1.25);
  EXPECT_EQ(out.vehicle_length_m, 0.9);
  EXPECT_EQ(out.law, Law::PaperLos);
  EXPECT_EQ(out.accept_radius_m, 0.07);
  EXPECT_EQ(out.link_loss, LinkLossPolicy::Continue);
  EXPECT_EQ(out.link_loss_timeout_s, 7.5);
  EXPECT_DOUBLE_EQ(out.lookahead_m(), 1.125);
}

TEST(MissionConvert, RoundTripOfTheOtherEnumValues) {
  auto in = mission();
  in.law = Law::TangentLos;
  in.link_loss = LinkLossPolicy::Stop;
  const auto msg = tp::bus::to_msg(in);
  EXPECT_EQ(msg.law(), tp::msg::LAW_TANGENT_LOS);
  EXPECT_EQ(msg.link_loss_policy(), tp::msg::LINK_LOSS_STOP);
  const auto out = tp::bus::from_msg(msg);
  EXPECT_EQ(out.law, Law::TangentLos);
  EXPECT_EQ(out.link_loss, LinkLossPolicy::Stop);
}

TEST(MissionConvert, FromMsgRejectsABadLawValue) {
  auto msg = tp::bus::to_msg(mission());
  msg.law(7);
  const auto why = mission_error_of([&] { tp::bus::from_msg(msg); });
  EXPECT_TRUE(contains(why, "law")) << why;
  EXPECT_TRUE(contains(why, "7")) << why;
}

TEST(MissionConvert, FromMsgRejectsABadLinkLossValue) {
  auto msg = tp::bus::to_msg(mission());
  msg.link_loss_policy(9);
  const auto why = mission_error_of([&] { tp::bus::from_msg(msg); });
  EXPECT_TRUE(contains(why, "link-loss")) << why;
  EXPECT_TRUE(contains(why, "9")) << why;
}

TEST(MissionConvert, FromMsgRejectsANanWayPoint) {
  auto msg = tp::bus::to_msg(mission());
  msg.waypoints()[1].y_m(std::nan(""));
  const auto why = mission_error_of([&] { tp::bus::from_msg(msg); });
  EXPECT_TRUE(contains(why, "waypoint 1")) << why;
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
}

TEST(MissionConvert, FromMsgRejectsASingleWayPoint) {
  auto msg = tp::bus::to_msg(mission());
  msg.waypoints().resize(1);
  const auto why = mission_error_of([&] { tp::bus::from_msg(msg); });
  EXPECT_TRUE(contains(why, "at least two way points")) << why;
  EXPECT_TRUE(contains(why, "has 1")) << why;
}

TEST(MissionConvert, FromMsgRejectsAnEmptyIdAndANonPositiveLookahead) {
  auto msg = tp::bus::to_msg(mission());
  msg.mission_id("");
  EXPECT_TRUE(contains(mission_error_of([&] { tp::bus::from_msg(msg); }), "id is empty"));
  msg = tp::bus::to_msg(mission());
  msg.los_k(0.0);
  EXPECT_TRUE(contains(mission_error_of([&] { tp::bus::from_msg(msg); }), "K*L"));
}

TEST(EnumNames, MissionStates) {
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_IDLE), "idle");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_LOADED), "loaded");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_ARMED), "armed");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_RUNNING), "running");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_PAUSED), "paused");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_COMPLETED), "completed");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_ABORTED), "aborted");
  EXPECT_STREQ(tp::bus::mission_state_name(tp::msg::MS_FAILED), "failed");
  EXPECT_STREQ(tp::bus::mission_state_name(8), "unknown");
  EXPECT_STREQ(tp::bus::mission_state_name(255), "unknown");
}

TEST(EnumNames, Commands) {
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_ARM), "arm");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_DISARM), "disarm");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_START), "start");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_PAUSE), "pause");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_RESUME), "resume");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_ABORT), "abort");
  EXPECT_STREQ(tp::bus::command_name(tp::msg::CMD_HEARTBEAT), "heartbeat");
  EXPECT_STREQ(tp::bus::command_name(7), "unknown");
  EXPECT_STREQ(tp::bus::command_name(200), "unknown");
}

TEST(EnumNames, Health) {
  EXPECT_STREQ(tp::bus::health_name(tp::msg::HEALTH_STARTING), "starting");
  EXPECT_STREQ(tp::bus::health_name(tp::msg::HEALTH_OK), "ok");
  EXPECT_STREQ(tp::bus::health_name(tp::msg::HEALTH_WARN), "warn");
  EXPECT_STREQ(tp::bus::health_name(tp::msg::HEALTH_ERROR), "error");
  EXPECT_STREQ(tp::bus::health_name(tp::msg::HEALTH_STOPPED), "stopped");
  EXPECT_STREQ(tp::bus::health_name(5), "unknown");
  EXPECT_STREQ(tp::bus::health_name(99), "unknown");
}
