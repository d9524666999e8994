#include "station/web/view.hpp"

#include <algorithm>
#include <cmath>

#include "bus/mission_convert.hpp"
#include "math/angle.hpp"
#include "station/web/guard.hpp"

namespace tp::station::web {

namespace msg = tp::msg;
using json = nlohmann::json;
using L = FieldLimits;

std::string text(const std::string& s) {
  return sanitize_text(s, kText);
}

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

double heading_error(const std::optional<msg::GuidanceReference>& ref,
                     const std::optional<msg::NavState>& nav) {
  if (!ref || !nav || !ref->active()) return std::nan("");
  return tp::math::wrap_angle_rad(ref->heading_rad() - nav->pose().yaw_rad());
}

void Trail::add(double x_m, double y_m, time::Nanos t, const WebParams& p) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return;
  if (!pts_.empty()) {
    const double d = std::hypot(x_m - pts_.back()[0], y_m - pts_.back()[1]);
    const double dt = time::to_seconds(t - last_t_);
    if (t < last_t_) {
      pts_.clear();  // the bus clock went back: a new simulation
    } else if (d < p.trail_spacing_m && !(dt >= p.trail_period_s && d > 1e-3)) {
      return;
    }
  }
  pts_.push_back({x_m, y_m});
  last_t_ = t;
  while (static_cast<int>(pts_.size()) > p.trail_points) pts_.pop_front();
}

namespace {

double wall_age(Steady::time_point t, Steady::time_point now) {
  return std::chrono::duration<double>(now - t).count();
}

json mission_json(const tp::guidance::Mission& m) {
  json wps = json::array();
  for (const auto& w : m.waypoints) wps.push_back({num(w.x_m), num(w.y_m), num(w.speed_m_s)});
  json j{{"id", text(m.id)},
         {"description", sanitize_text(m.description, 1024)},
         {"waypoints", wps},
         {"lookahead_m", num(m.lookahead_m())},
         {"vehicle_length_m", num(m.vehicle_length_m)},
         {"accept_radius_m", num(m.accept_radius_m)}};
  if (m.start) j["start"] = {num(m.start->x_m), num(m.start->y_m), num(m.start->yaw_rad)};
  return j;
}

json trail_json(const std::vector<std::array<double, 2>>& pts) {
  json a = json::array();
  for (const auto& q : pts)
    a.push_back({std::round(q[0] * 1e4) / 1e4, std::round(q[1] * 1e4) / 1e4});
  return a;
}

}  // namespace

json state_json(const Snapshot& s, const WebParams& wp, double link_timeout_s) {
  const auto wall = s.wall;
  json j;
  j["vehicle_id"] = text(s.vehicle_id);
  j["domain"] = s.domain;
  j["bus_time_s"] = s.now >= 0 ? json(time::to_seconds(s.now)) : json(nullptr);
  j["poll_ms"] = static_cast<int>(1000.0 / wp.page_poll_hz);
  j["stale_s"] = wp.stale_s;
  if (s.mission) {
    j["mission"] = mission_json(*s.mission);
    j["mission"]["source"] = s.mission_source;
    j["mission"]["loaded"] =
        s.status && text(s.status->mission_id().to_string()) == text(s.mission->id);
  } else {
    j["mission"] = nullptr;
  }
  if (wp.bed_length_m > 0) {
    j["bed"] = {{"length_m", wp.bed_length_m}, {"width_m", wp.bed_width_m}, {"source", "config"}};
  } else {
    j["bed"] = {{"source", "mission"}};  // the page fits the mission's extent
  }
  if (s.nav) {
    const auto& p = s.nav->pose();
    j["nav"] = {{"x_m", num(p.x_m())},
                {"y_m", num(p.y_m())},
                {"yaw_rad", num(tp::math::wrap_angle_rad(p.yaw_rad()))},
                {"speed_m_s", num(s.nav->speed_m_s())},
                {"yaw_rate_rad_s", num(s.nav->yaw_rate_rad_s())},
                {"slip_left", num(s.nav->slip_left())},
                {"slip_right", num(s.nav->slip_right())},
                {"since_fix_s", num(s.nav->since_fix_s())},
                {"valid", s.nav->valid()},
                {"stamp_s", time::to_seconds(s.nav->hdr().stamp_ns())},
                {"wall_age_s", wall_age(s.nav_wall, wall)}};
  } else {
    j["nav"] = nullptr;
  }
  if (s.truth) {
    const auto& p = s.truth->pose();
    j["truth"] = {{"x_m", num(p.x_m())},
                  {"y_m", num(p.y_m())},
                  {"yaw_rad", num(tp::math::wrap_angle_rad(p.yaw_rad()))},
                  {"stamp_s", time::to_seconds(s.truth->hdr().stamp_ns())},
                  {"wall_age_s", wall_age(s.truth_wall, wall)}};
  } else {
    j["truth"] = nullptr;
  }
  if (s.status) {
    const auto& st = *s.status;
    json eta = nullptr;
    if (st.state() == msg::MS_RUNNING) {
      double v = s.ref && s.ref->active() ? s.ref->speed_m_s() : 0.0;
      if (v < 1e-3 && s.nav) v = std::abs(s.nav->speed_m_s());
      if (v > 1e-3) eta = num(st.remaining_m() / v);
    }
    j["status"] = {{"mission_id", text(st.mission_id().to_string())},
                   {"state", bus::mission_state_name(st.state())},
                   {"state_code", st.state()},
                   {"segment", st.segment()},
                   {"progress", num(st.progress())},
                   {"remaining_m", num(st.remaining_m())},
                   {"along_track_m", num(st.along_track_m())},
                   {"cross_track_m", num(st.cross_track_m())},
                   {"heading_error_rad", num(heading_error(s.ref, s.nav))},
                   {"los", {num(st.los_point().x_m()), num(st.los_point().y_m())}},
                   {"eta_s", eta},
                   {"last_command_id", st.last_command_id()},
                   {"last_command_accepted", st.last_command_accepted()},
                   {"reason", text(st.reason().to_string())},
                   {"stop_cause", bus::stop_cause_name(st.stop_cause())},
                   {"stamp_s", time::to_seconds(st.hdr().stamp_ns())},
                   {"wall_age_s", wall_age(s.status_wall, wall)}};
    j["link"] = {{"ok", wall_age(s.status_wall, wall) <= link_timeout_s},
                 {"silent_s", wall_age(s.status_wall, wall)}};
  } else {
    j["status"] = nullptr;
    j["link"] = {{"ok", false}, {"silent_s", nullptr}};
  }
  json hl = json::array();
  for (const auto& [name, hs] : s.health) {
    hl.push_back({{"service", name},
                  {"state", bus::health_name(hs.h.state())},
                  {"error", text(hs.h.last_error().to_string())},
                  {"steps", hs.h.steps()},
                  {"stamp_s", time::to_seconds(hs.h.hdr().stamp_ns())},
                  {"wall_age_s", wall_age(hs.wall, wall)},
                  {"stale", wall_age(hs.wall, wall) > wp.stale_s},
                  {"identity", text(hs.h.identity().to_string())},
                  {"identity_expires_s", hs.h.identity_expires_s()}});
  }
  j["health"] = hl;
  const SecurityView sv = security_view(s.health, s.utc_s);
  json exp = json::array();
  for (const auto& e : sv.expiring)
    exp.push_back(
        {{"service", e.service}, {"identity", e.identity}, {"days_left", num(e.days_left)}});
  j["security"] = {{"insecure", sv.insecure}, {"expiring", exp}};
  j["trail"] = trail_json(s.trail);
  j["truth_trail"] = trail_json(s.truth_trail);
  json e = json::array();
  for (const auto& q : s.errors) e.push_back({q[0], num(q[1]), num(q[2])});
  j["errors"] = e;
  json rej = json::object();
  for (const auto& [topic, r] : s.rejected)
    rej[topic] = {{"count", r.count}, {"reason", r.reason}, {"other_vehicle", r.other_vehicle}};
  j["rejected"] = rej;
  j["refused_requests"] = s.refused_requests;
  j["last_answer"] = s.last_answer;
  j["answers"] = s.answers;
  j["commands"] = {"arm", "start", "pause", "resume", "abort", "disarm"};
  j["can_upload"] = s.can_upload;
  return j;
}

SecurityView security_view(const std::vector<std::pair<std::string, HealthSeen>>& health,
                           std::int64_t utc_s, double warn_days) {
  SecurityView v;
  for (const auto& [name, hs] : health) {
    const std::string id = text(hs.h.identity().to_string());
    if (id.empty()) {
      v.insecure.push_back(name);
      continue;
    }
    const double days = static_cast<double>(hs.h.identity_expires_s() - utc_s) / 86400.0;
    if (days < warn_days) v.expiring.push_back({name, id, days});
  }
  std::sort(v.expiring.begin(), v.expiring.end(),
            [](const auto& a, const auto& b) { return a.days_left < b.days_left; });
  return v;
}

std::string check(const msg::NavState& n, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(n.hdr().stamp_ns(), now, future_s)
      .finite("pose.x_m", n.pose().x_m(), L::kCoord_m)
      .finite("pose.y_m", n.pose().y_m(), L::kCoord_m)
      .angle("pose.yaw_rad", n.pose().yaw_rad())
      .finite("speed_m_s", n.speed_m_s(), L::kSpeed_m_s)
      .finite("yaw_rate_rad_s", n.yaw_rate_rad_s(), L::kRate_rad_s)
      .finite("slip_left", n.slip_left(), L::kSlip)
      .finite("slip_right", n.slip_right(), L::kSlip)
      .finite("since_fix_s", n.since_fix_s(), L::kAge_s);
  return c.why();
}

std::string check(const msg::PlantTruth& t, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(t.hdr().stamp_ns(), now, future_s)
      .finite("pose.x_m", t.pose().x_m(), L::kCoord_m)
      .finite("pose.y_m", t.pose().y_m(), L::kCoord_m)
      .angle("pose.yaw_rad", t.pose().yaw_rad());
  return c.why();
}

std::string check(const msg::GuidanceReference& r, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(r.hdr().stamp_ns(), now, future_s)
      .finite("speed_m_s", r.speed_m_s(), L::kSpeed_m_s)
      .angle("heading_rad", r.heading_rad())
      .finite("heading_rate_rad_s", r.heading_rate_rad_s(), L::kRate_rad_s);
  return c.why();
}

std::string check(const msg::PathStatus& s, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(s.hdr().stamp_ns(), now, future_s)
      .require(std::string(bus::mission_state_name(s.state())) != "unknown",
               "unknown state " + std::to_string(s.state()))
      .within("progress", s.progress(), 0.0, 1.0)
      .within("remaining_m", s.remaining_m(), 0.0, L::kLength_m)
      .finite("along_track_m", s.along_track_m(), L::kLength_m)
      .finite("cross_track_m", s.cross_track_m(), L::kCoord_m)
      .finite("los_point.x_m", s.los_point().x_m(), L::kCoord_m)
      .finite("los_point.y_m", s.los_point().y_m(), L::kCoord_m);
  return c.why();
}

std::string check(const msg::Health& h, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(h.hdr().stamp_ns(), now, future_s)
      .require(std::string(bus::health_name(h.state())) != "unknown",
               "unknown health state " + std::to_string(h.state()))
      .require(!text(h.service().to_string()).empty(), "empty service name");
  return c.why();
}

std::string check(const msg::Mission& m, time::Nanos now, double future_s) {
  FieldCheck c;
  c.stamp(m.hdr().stamp_ns(), now, future_s)
      .require(!text(m.mission_id().to_string()).empty(), "empty mission_id");
  for (const auto& w : m.waypoints()) {
    c.finite("waypoint x_m", w.x_m(), L::kCoord_m)
        .finite("waypoint y_m", w.y_m(), L::kCoord_m)
        .finite("waypoint speed_m_s", w.speed_m_s(), L::kSpeed_m_s);
    if (!c.ok()) break;
  }
  return c.why();
}

}  // namespace tp::station::web
