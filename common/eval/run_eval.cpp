#include "eval/run_eval.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "plot/plot.hpp"

namespace tp::eval {
namespace {

double wrap(double a) {
  return tp::guidance::wrap_angle_rad(a);
}

bool finite_sample(const RunSample& r) {
  for (double v : {r.t_s, r.x_m, r.y_m, r.yaw_rad, r.speed_m_s, r.desired_heading_rad,
                   r.desired_speed_m_s, r.est_x_m, r.est_y_m}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string json_string(const std::string& text) {
  std::ostringstream o;
  o << '"';
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      o << '\\' << c;
    } else if (c < 0x20) {
      o << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    } else {
      o << c;
    }
  }
  o << '"';
  return o.str();
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o << std::setprecision(9) << v;
  return o.str();
}

std::ofstream open_out(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << std::setprecision(9);
  return f;
}

}  // namespace

RunSummary evaluate(const tp::guidance::Mission& mission, const std::vector<RunSample>& samples,
                    const std::string& outcome, double settle_s) {
  const tp::guidance::Path path(mission.waypoints);
  RunSummary s;
  s.mission_id = mission.id;
  s.outcome = outcome;
  s.path_length_m = path.length_m();
  s.settle_s = settle_s;
  double sum_ct2 = 0, sum_h2 = 0, sum_v2 = 0;
  std::size_t n_settled = 0;
  // A sample with a non-finite value (a broken recording) is left out, not averaged in.
  std::vector<RunSample> good;
  good.reserve(samples.size());
  std::copy_if(samples.begin(), samples.end(), std::back_inserter(good), finite_sample);
  s.samples = good.size();
  for (const auto& r : good) {
    const double ct = path.distance_to_path(r.x_m, r.y_m).distance_m;
    s.max_cross_track_m = std::max(s.max_cross_track_m, ct);
    sum_ct2 += ct * ct;
    s.max_nav_error_m =
        std::max(s.max_nav_error_m, std::hypot(r.est_x_m - r.x_m, r.est_y_m - r.y_m));
    if (r.t_s >= settle_s) {
      const double eh = std::abs(wrap(r.desired_heading_rad - r.yaw_rad));
      s.max_heading_error_rad = std::max(s.max_heading_error_rad, eh);
      sum_h2 += eh * eh;
      const double ev = r.desired_speed_m_s - r.speed_m_s;
      sum_v2 += ev * ev;
      ++n_settled;
    }
  }
  if (!good.empty()) {
    s.duration_s = good.back().t_s - good.front().t_s;
    s.rms_cross_track_m = std::sqrt(sum_ct2 / good.size());
  }
  if (n_settled > 0) {
    s.rms_heading_error_rad = std::sqrt(sum_h2 / n_settled);
    s.rms_speed_error_m_s = std::sqrt(sum_v2 / n_settled);
  }
  return s;
}

std::string format_summary(const RunSummary& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << s.mission_id << ": " << s.outcome << " in "
    << std::setprecision(1) << s.duration_s << " s; cross-track max " << std::setprecision(3)
    << s.max_cross_track_m << " m, RMS " << s.rms_cross_track_m << " m; heading max "
    << std::setprecision(1) << s.max_heading_error_rad * 180 / M_PI << " deg, RMS "
    << s.rms_heading_error_rad * 180 / M_PI << " deg; speed RMS " << std::setprecision(4)
    << s.rms_speed_error_m_s << " m/s; nav error max " << std::setprecision(3) << s.max_nav_error_m
    << " m";
  return o.str();
}

std::string to_json(const RunSummary& s) {
  std::ostringstream o;
  o << "{\n"
    << "  \"mission_id\": " << json_string(s.mission_id) << ",\n"
    << "  \"outcome\": " << json_string(s.outcome) << ",\n"
    << "  \"duration_s\": " << json_number(s.duration_s) << ",\n"
    << "  \"path_length_m\": " << json_number(s.path_length_m) << ",\n"
    << "  \"max_cross_track_m\": " << json_number(s.max_cross_track_m) << ",\n"
    << "  \"rms_cross_track_m\": " << json_number(s.rms_cross_track_m) << ",\n"
    << "  \"max_heading_error_rad\": " << json_number(s.max_heading_error_rad) << ",\n"
    << "  \"rms_heading_error_rad\": " << json_number(s.rms_heading_error_rad) << ",\n"
    << "  \"rms_speed_error_m_s\": " << json_number(s.rms_speed_error_m_s) << ",\n"
    << "  \"max_nav_error_m\": " << json_number(s.max_nav_error_m) << ",\n"
    << "  \"settle_s\": " << json_number(s.settle_s) << ",\n"
    << "  \"samples\": " << s.samples << "\n}\n";
  return o.str();
}

void write_run_files(const std::string& dir, const tp::guidance::Mission& mission,
                     const std::vector<RunSample>& samples, const RunSummary& summary) {
  std::filesystem::create_directories(dir);
  open_out(dir + "/summary.json") << to_json(summary);
  {
    auto f = open_out(dir + "/trajectory.csv");
    f << "t_s,x_m,y_m,yaw_rad,speed_m_s,desired_heading_rad,desired_speed_m_s,slip_left,"
         "slip_right,est_x_m,est_y_m\n";
    for (const auto& r : samples) {
      f << r.t_s << ',' << r.x_m << ',' << r.y_m << ',' << r.yaw_rad << ',' << r.speed_m_s << ','
        << r.desired_heading_rad << ',' << r.desired_speed_m_s << ',' << r.slip_left << ','
        << r.slip_right << ',' << r.est_x_m << ',' << r.est_y_m << '\n';
    }
  }
  using tp::plot::Panel;
  using tp::plot::Series;
  Series want{"desired path", {}, {}};
  want.markers = true;
  for (const auto& w : mission.waypoints) {
    want.x.push_back(w.x_m);
    want.y.push_back(w.y_m);
  }
  Series got{"vehicle (mass centre)", {}, {}}, est{"navigation estimate", {}, {}};
  // The soil bin of the paper's experiments (Section 5), when the path lies on it.
  Series bed{"test bed 6.0 m x 3.7 m", {0, 6, 6, 0, 0}, {0, 0, 3.7, 3.7, 0}};
  bed.auto_color = false;
  bed.color = {150, 150, 150};
  bed.width_px = 1;
  bool on_bed = true;
  for (const auto& w : mission.waypoints) {
    on_bed = on_bed && w.x_m >= 0 && w.x_m <= 6 && w.y_m >= 0 && w.y_m <= 3.7;
  }
  est.width_px = 1;
  const tp::guidance::Path path(mission.waypoints);
  Series t_h{"heading", {}, {}}, t_hd{"desired heading", {}, {}};
  Series t_v{"speed", {}, {}}, t_vd{"desired speed", {}, {}}, t_ct{"distance from path", {}, {}};
  t_hd.dashed = t_vd.dashed = true;
  // Headings are plotted unwrapped (continuous through +-180 deg), like the paper's figures.
  double yaw_unwrapped = 0, yaw_d_unwrapped = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& r = samples[i];
    if (i == 0) {
      yaw_unwrapped = r.yaw_rad;
      yaw_d_unwrapped = r.desired_heading_rad;
    } else {
      yaw_unwrapped += wrap(r.yaw_rad - samples[i - 1].yaw_rad);
      yaw_d_unwrapped += wrap(r.desired_heading_rad - samples[i - 1].desired_heading_rad);
    }
    got.x.push_back(r.x_m);
    got.y.push_back(r.y_m);
    est.x.push_back(r.est_x_m);
    est.y.push_back(r.est_y_m);
    t_h.x.push_back(r.t_s);
    t_h.y.push_back(yaw_unwrapped * 180 / M_PI);
    t_hd.x.push_back(r.t_s);
    t_hd.y.push_back(yaw_d_unwrapped * 180 / M_PI);
    t_v.x.push_back(r.t_s);
    t_v.y.push_back(r.speed_m_s);
    t_vd.x.push_back(r.t_s);
    t_vd.y.push_back(r.desired_speed_m_s);
    t_ct.x.push_back(r.t_s);
    t_ct.y.push_back(path.distance_to_path(r.x_m, r.y_m).distance_m);
  }
  std::ostringstream title;
  title << mission.id << ": max error " << std::fixed << std::setprecision(3)
        << summary.max_cross_track_m << " m, RMS " << summary.rms_cross_track_m << " m";
  Panel traj{title.str(), "x [m]", "y [m]", {want, got, est}, true};
  if (on_bed) traj.series.push_back(bed);
  tp::plot::save_png({traj}, dir + "/trajectory.png", 1000, 800);
  Panel ph{mission.id + ": heading", "time [s]", "heading [deg]", {t_hd, t_h}, false};
  Panel pv{"speed", "time [s]", "speed [m/s]", {t_vd, t_v}, false};
  Panel pc{"tracking error", "time [s]", "distance from path [m]", {t_ct}, false};
  tp::plot::save_png({ph, pv, pc}, dir + "/history.png", 1000, 360);
}

}  // namespace tp::eval
