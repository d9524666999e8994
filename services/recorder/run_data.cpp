#include "recorder/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "bus/mission_convert.hpp"
#include "plot/plot.hpp"
#include "recorder/codec.hpp"

namespace tp::recorder {
namespace {

/// Every recorded sample of type T (on any topic of that type), in bus-stamp order.
template <class T>
std::vector<T> read_all(const BagReader& bag) {
  std::vector<std::int64_t> ids;
  for (const auto& t : bag.topics()) {
    if (t.type == type_name_of<T>()) ids.push_back(t.id);
  }
  std::vector<T> out;
  if (ids.empty()) return out;
  Codec<T> codec;
  bag.for_each(
      [&](const Message& m) {
        out.push_back(codec.decode(m.data));
        return true;
      },
      ids);
  std::stable_sort(out.begin(), out.end(),
                   [](const T& a, const T& b) { return a.hdr().stamp_ns() < b.hdr().stamp_ns(); });
  return out;
}

template <class T>
void keep_vehicle(std::vector<T>& v, const std::string& id) {
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](const T& m) { return m.vehicle_id().to_string() != id; }),
          v.end());
}

bool terminal(std::uint8_t s) {
  return s == msg::MS_COMPLETED || s == msg::MS_ABORTED || s == msg::MS_FAILED;
}

/// Index of the newest element with stamp <= t, advancing `i` (the samples come in order).
template <class T>
const T* newest_at(const std::vector<T>& v, std::size_t& i, std::int64_t t) {
  while (i < v.size() && v[i].hdr().stamp_ns() <= t) ++i;
  return i == 0 ? nullptr : &v[i - 1];
}

}  // namespace

RunData load_run(const BagReader& bag, const std::string& mission_id) {
  auto missions = read_all<msg::Mission>(bag);
  auto statuses = read_all<msg::PathStatus>(bag);
  if (missions.empty())
    throw BagError(bag.path() +
                   ": no Mission recorded (record while the mission is uploaded, or later: it "
                   "is a durable topic)");
  std::string id = mission_id, vehicle;
  if (id.empty()) {
    for (auto it = statuses.rbegin(); it != statuses.rend() && id.empty(); ++it) {
      if (it->state() == msg::MS_RUNNING) {
        id = it->mission_id().to_string();
        vehicle = it->vehicle_id().to_string();
      }
    }
  }
  if (id.empty()) id = missions.back().mission_id().to_string();
  const msg::Mission* chosen = nullptr;
  for (const auto& m : missions) {
    if (m.mission_id().to_string() == id &&
        (vehicle.empty() || m.vehicle_id().to_string() == vehicle))
      chosen = &m;
  }
  if (!chosen) throw BagError(bag.path() + ": no mission '" + id + "' recorded");
  RunData run;
  try {
    run.mission = bus::from_msg(*chosen);
  } catch (const std::exception& e) {
    throw BagError(bag.path() + ": the recorded mission '" + id + "' is not valid: " + e.what());
  }
  run.vehicle_id = chosen->vehicle_id().to_string();
  keep_vehicle(statuses, run.vehicle_id);

  // The mission's time window, from guidance's own account of it.
  std::int64_t t0 = chosen->hdr().stamp_ns(), t_end = INT64_MAX;
  run.outcome = "not started";
  bool started = false;
  for (const auto& s : statuses) {
    if (s.mission_id().to_string() != id) continue;
    if (!started && s.state() == msg::MS_RUNNING) {
      started = true;
      t0 = s.hdr().stamp_ns();
      run.outcome = "not finished";
    } else if (started && terminal(s.state())) {
      t_end = s.hdr().stamp_ns();
      run.outcome = bus::mission_state_name(s.state());
      break;
    }
  }
  auto in_window = [&](std::int64_t t) { return t >= t0 && t <= t_end; };
  auto t_of = [&](std::int64_t t) { return (t - t0) * 1e-9; };

  auto truth = read_all<msg::PlantTruth>(bag);
  auto navs = read_all<msg::NavState>(bag);
  auto refs = read_all<msg::GuidanceReference>(bag);
  auto cmds = read_all<msg::TrackSpeedCommand>(bag);
  auto odos = read_all<msg::TrackOdometry>(bag);
  keep_vehicle(truth, run.vehicle_id);
  keep_vehicle(navs, run.vehicle_id);
  keep_vehicle(refs, run.vehicle_id);
  keep_vehicle(cmds, run.vehicle_id);
  keep_vehicle(odos, run.vehicle_id);
  run.truth = std::any_of(truth.begin(), truth.end(),
                          [&](const msg::PlantTruth& t) { return in_window(t.hdr().stamp_ns()); });

  std::size_t i_ref = 0, i_nav = 0;
  auto add = [&](double x, double y, double yaw, double v, double sl, double sr, std::int64_t t) {
    tp::eval::RunSample r;
    r.t_s = t_of(t);
    r.x_m = x;
    r.y_m = y;
    r.yaw_rad = yaw;
    r.speed_m_s = v;
    r.slip_left = sl;
    r.slip_right = sr;
    const auto* ref = newest_at(refs, i_ref, t);
    const auto* nav = newest_at(navs, i_nav, t);
    r.desired_heading_rad = ref ? ref->heading_rad() : yaw;
    r.desired_speed_m_s = ref ? ref->speed_m_s() : 0;
    const bool paired = nav && std::abs(static_cast<double>(nav->hdr().stamp_ns() - t)) * 1e-9 <=
                                   tp::eval::kNavPairing_s;
    r.est_x_m = paired ? nav->pose().x_m() : x;
    r.est_y_m = paired ? nav->pose().y_m() : y;
    run.samples.push_back(r);
  };
  if (run.truth) {
    for (const auto& t : truth) {
      if (!in_window(t.hdr().stamp_ns())) continue;
      add(t.pose().x_m(), t.pose().y_m(), t.pose().yaw_rad(), t.vx_m_s(), t.slip_left(),
          t.slip_right(), t.hdr().stamp_ns());
      run.slip_true.t_s.push_back(t_of(t.hdr().stamp_ns()));
      run.slip_true.a.push_back(t.slip_left());
      run.slip_true.b.push_back(t.slip_right());
    }
  } else {
    std::vector<msg::NavState> own = navs;  // add() walks `navs` separately
    for (const auto& n : own) {
      if (!in_window(n.hdr().stamp_ns()) || !n.valid()) continue;
      add(n.pose().x_m(), n.pose().y_m(), n.pose().yaw_rad(), n.speed_m_s(), n.slip_left(),
          n.slip_right(), n.hdr().stamp_ns());
    }
  }
  if (run.samples.empty())
    throw BagError(bag.path() + ": no pose of vehicle '" + run.vehicle_id +
                   "' (PlantTruth or NavState) recorded during mission '" + id + "'");
  for (const auto& n : navs) {
    if (!in_window(n.hdr().stamp_ns())) continue;
    run.slip_est.t_s.push_back(t_of(n.hdr().stamp_ns()));
    run.slip_est.a.push_back(n.slip_left());
    run.slip_est.b.push_back(n.slip_right());
  }
  for (const auto& s : statuses) {
    if (s.mission_id().to_string() != id || !in_window(s.hdr().stamp_ns())) continue;
    run.cross_track.t_s.push_back(t_of(s.hdr().stamp_ns()));
    run.cross_track.a.push_back(s.cross_track_m());
  }
  for (const auto& c : cmds) {
    if (!in_window(c.hdr().stamp_ns())) continue;
    run.track_cmd.t_s.push_back(t_of(c.hdr().stamp_ns()));
    run.track_cmd.a.push_back(c.left_rad_s());
    run.track_cmd.b.push_back(c.right_rad_s());
  }
  for (const auto& o : odos) {
    if (!in_window(o.hdr().stamp_ns())) continue;
    run.track_meas.t_s.push_back(t_of(o.hdr().stamp_ns()));
    run.track_meas.a.push_back(o.left_rad_s());
    run.track_meas.b.push_back(o.right_rad_s());
  }
  return run;
}

namespace {

tp::plot::Series series(const std::string& label, const std::vector<double>& x,
                        const std::vector<double>& y, bool dashed = false) {
  tp::plot::Series s{label, x, y};
  s.dashed = dashed;
  return s;
}

}  // namespace

std::vector<std::string> write_run_plots(const RunData& run, const std::string& dir) {
  using tp::plot::Panel;
  const auto summary = tp::eval::evaluate(run.mission, run.samples, run.outcome);
  tp::eval::write_run_files(dir, run.mission, run.samples, summary);
  std::vector<std::string> files = {"summary.json", "trajectory.csv", "trajectory.png",
                                    "history.png"};
  const std::string& id = run.mission.id;

  // Estimated vs true slip, per track.
  Panel left{id + ": left track slip", "time [s]", "slip [-]", {}, false};
  Panel right{"right track slip", "time [s]", "slip [-]", {}, false};
  if (!run.slip_true.t_s.empty()) {
    left.series.push_back(series("true (plant)", run.slip_true.t_s, run.slip_true.a));
    right.series.push_back(series("true (plant)", run.slip_true.t_s, run.slip_true.b));
  }
  if (!run.slip_est.t_s.empty()) {
    left.series.push_back(series("estimated (fusion)", run.slip_est.t_s, run.slip_est.a, true));
    right.series.push_back(series("estimated (fusion)", run.slip_est.t_s, run.slip_est.b, true));
  }
  if (!left.series.empty()) {
    tp::plot::save_png({left, right}, dir + "/slip.png", 1000, 400);
    files.push_back("slip.png");
  }

  // Cross-track error: the true distance from the path and what guidance saw (signed).
  tp::guidance::Path path(run.mission.waypoints);
  std::vector<double> t, d;
  for (const auto& r : run.samples) {
    t.push_back(r.t_s);
    d.push_back(path.distance_to_path(r.x_m, r.y_m).distance_m);
  }
  Panel ct{id + ": cross-track error", "time [s]", "error [m]", {}, false};
  ct.series.push_back(
      series(run.truth ? "truth: distance from path" : "nav: distance from path", t, d));
  if (!run.cross_track.t_s.empty())
    ct.series.push_back(
        series("guidance: signed, left +", run.cross_track.t_s, run.cross_track.a, true));
  tp::plot::save_png({ct}, dir + "/cross_track.png", 1000, 450);
  files.push_back("cross_track.png");

  // Sprocket speeds: what control asked for and what the encoders measured.
  if (!run.track_cmd.t_s.empty() || !run.track_meas.t_s.empty()) {
    Panel pl{id + ": left sprocket", "time [s]", "speed [rad/s]", {}, false};
    Panel pr{"right sprocket", "time [s]", "speed [rad/s]", {}, false};
    if (!run.track_cmd.t_s.empty()) {
      pl.series.push_back(series("commanded", run.track_cmd.t_s, run.track_cmd.a, true));
      pr.series.push_back(series("commanded", run.track_cmd.t_s, run.track_cmd.b, true));
    }
    if (!run.track_meas.t_s.empty()) {
      pl.series.push_back(series("measured", run.track_meas.t_s, run.track_meas.a));
      pr.series.push_back(series("measured", run.track_meas.t_s, run.track_meas.b));
    }
    tp::plot::save_png({pl, pr}, dir + "/tracks.png", 1000, 400);
    files.push_back("tracks.png");
  }
  return files;
}

}  // namespace tp::recorder
