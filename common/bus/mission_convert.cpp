#include "bus/mission_convert.hpp"

#include "guidance/executor.hpp"

namespace tp::bus {

using tp::guidance::Law;
using tp::guidance::LinkLossPolicy;
using tp::guidance::MissionError;

msg::Mission to_msg(const tp::guidance::Mission& m) {
  msg::Mission out;
  out.mission_id(m.id);
  for (const auto& w : m.waypoints) {
    msg::Waypoint mw;
    mw.x_m(w.x_m);
    mw.y_m(w.y_m);
    mw.speed_m_s(w.speed_m_s);
    out.waypoints().push_back(mw);
  }
  out.los_k(m.los_k);
  out.vehicle_length_m(m.vehicle_length_m);
  out.accept_radius_m(m.accept_radius_m);
  out.law(m.law == Law::PaperLos ? msg::LAW_PAPER_LOS : msg::LAW_TANGENT_LOS);
  out.link_loss_policy(m.link_loss == LinkLossPolicy::Stop ? msg::LINK_LOSS_STOP
                                                           : msg::LINK_LOSS_CONTINUE);
  out.link_loss_timeout_s(m.link_loss_timeout_s);
  return out;
}

tp::guidance::Mission from_msg(const msg::Mission& in) {
  tp::guidance::Mission m;
  m.id = in.mission_id();
  for (const auto& w : in.waypoints()) m.waypoints.push_back({w.x_m(), w.y_m(), w.speed_m_s()});
  m.los_k = in.los_k();
  m.vehicle_length_m = in.vehicle_length_m();
  m.accept_radius_m = in.accept_radius_m();
  switch (in.law()) {
    case msg::LAW_PAPER_LOS:
      m.law = Law::PaperLos;
      break;
    case msg::LAW_TANGENT_LOS:
      m.law = Law::TangentLos;
      break;
    default:
      throw MissionError("mission: unknown law value " + std::to_string(in.law()));
  }
  switch (in.link_loss_policy()) {
    case msg::LINK_LOSS_STOP:
      m.link_loss = LinkLossPolicy::Stop;
      break;
    case msg::LINK_LOSS_CONTINUE:
      m.link_loss = LinkLossPolicy::Continue;
      break;
    default:
      throw MissionError("mission: unknown link-loss policy " +
                         std::to_string(in.link_loss_policy()));
  }
  m.link_loss_timeout_s = in.link_loss_timeout_s();
  tp::guidance::validate_mission(m);
  return m;
}

const char* stop_cause_name(std::uint8_t c) {
  // The same values as tp::guidance::Cause (executor.hpp), whose names these are.
  if (c > msg::STOP_DRIVE_SILENT) return "unknown";
  return tp::guidance::to_string(static_cast<tp::guidance::Cause>(c));
}

const char* mission_state_name(std::uint8_t s) {
  switch (s) {
    case msg::MS_IDLE:
      return "idle";
    case msg::MS_LOADED:
      return "loaded";
    case msg::MS_ARMED:
      return "armed";
    case msg::MS_RUNNING:
      return "running";
    case msg::MS_PAUSED:
      return "paused";
    case msg::MS_COMPLETED:
      return "completed";
    case msg::MS_ABORTED:
      return "aborted";
    case msg::MS_FAILED:
      return "failed";
    default:
      return "unknown";
  }
}

const char* command_name(std::uint8_t c) {
  switch (c) {
    case msg::CMD_ARM:
      return "arm";
    case msg::CMD_DISARM:
      return "disarm";
    case msg::CMD_START:
      return "start";
    case msg::CMD_PAUSE:
      return "pause";
    case msg::CMD_RESUME:
      return "resume";
    case msg::CMD_ABORT:
      return "abort";
    case msg::CMD_HEARTBEAT:
      return "heartbeat";
    default:
      return "unknown";
  }
}

const char* health_name(std::uint8_t s) {
  switch (s) {
    case msg::HEALTH_STARTING:
      return "starting";
    case msg::HEALTH_OK:
      return "ok";
    case msg::HEALTH_WARN:
      return "warn";
    case msg::HEALTH_ERROR:
      return "error";
    case msg::HEALTH_STOPPED:
      return "stopped";
    default:
      return "unknown";
  }
}

}  // namespace tp::bus
