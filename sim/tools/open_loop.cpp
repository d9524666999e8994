// tp-open-loop: the open-loop validation runs of Hong et al., Section 4 (Fig. 4 and Fig. 5) on
// the simulated plant: a pre-scheduled sprocket-speed history, no feedback, the plant's true
// path plotted.
//  - Fig. 4, straight run: deploy/missions/open_loop_straight.yaml (both sprockets 2.06 rad/s,
//    ~0.1 m/s, the paper's "total travel of 1.5 m").
//  - Fig. 5, turning: the track speed ratio omega_L/omega_R "gradually changed from 1.4 to 2.5".
//    Two readings of it are run: the schedule deploy/missions/open_loop_turning.yaml (ratio
//    rising 1.4 -> 2.5 in one run), and one run per ratio held constant (the paper's figure
//    shows a path per ratio), same mean sprocket speed, drawn on one plot.
// Writes PNGs (common/plot), open_loop.csv and open_loop.md (the figures, with the paper's
// values beside them where it states any) into --out.
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "plot/plot.hpp"
#include "sim/sil/sil_runner.hpp"

namespace {

namespace fs = std::filesystem;
using tp::sil::TruthSample;

std::vector<double> unwrapped_yaw(const std::vector<TruthSample>& tr) {
  std::vector<double> out;
  double acc = 0, prev = tr.empty() ? 0 : tr.front().yaw_rad;
  for (const auto& s : tr) {
    acc += std::remainder(s.yaw_rad - prev, 2 * M_PI);
    prev = s.yaw_rad;
    out.push_back(tr.front().yaw_rad + acc);
  }
  return out;
}

double path_length(const std::vector<TruthSample>& tr, std::size_t a, std::size_t b) {
  double d = 0;
  for (std::size_t k = a + 1; k <= b && k < tr.size(); ++k) {
    d += std::hypot(tr[k].x_m - tr[k - 1].x_m, tr[k].y_m - tr[k - 1].y_m);
  }
  return d;
}

/// Index of the first sample at or after t_s (size() when none).
std::size_t index_at(const std::vector<TruthSample>& tr, double t_s) {
  std::size_t k = 0;
  while (k < tr.size() && tr[k].t_s < t_s - 1e-9) ++k;
  return k;
}

struct RunFigures {
  std::string name;
  double ratio = NAN;                    ///< omega_L / omega_R commanded (NAN: not a turn)
  double duration_s = 0;                 ///< schedule length
  double travelled_m = 0;                ///< path length of the mass centre
  double displacement_m = 0;             ///< start to end, straight line
  double lateral_m = 0;                  ///< end offset across the start heading (left positive)
  double final_heading_deg = 0;          ///< heading change, unwrapped, CCW positive
  double radius_m = NAN;                 ///< steady turning radius of the mass centre
  double radius_no_slip_m = NAN;         ///< kinematic radius without slip, b (rho + 1) / (rho - 1)
  double speed_m_s = 0;                  ///< mean speed over the steady part
  double slip_left = 0, slip_right = 0;  ///< mean over the steady part
};

/// Figures of a run; the steady part is [t0, t1] of schedule time.
RunFigures figures(const std::string& name, const std::vector<TruthSample>& tr, double t0,
                   double t1, double duration_s) {
  RunFigures f;
  f.name = name;
  f.duration_s = duration_s;
  if (tr.size() < 2) throw std::runtime_error(name + ": the run produced no samples");
  const auto yaw = unwrapped_yaw(tr);
  const auto& a = tr.front();
  const auto& e = tr.back();
  f.travelled_m = path_length(tr, 0, tr.size() - 1);
  f.displacement_m = std::hypot(e.x_m - a.x_m, e.y_m - a.y_m);
  f.lateral_m = -std::sin(a.yaw_rad) * (e.x_m - a.x_m) + std::cos(a.yaw_rad) * (e.y_m - a.y_m);
  f.final_heading_deg = (yaw.back() - yaw.front()) * 180 / M_PI;
  const std::size_t i0 = index_at(tr, t0), i1 = std::min(index_at(tr, t1), tr.size() - 1);
  if (i1 <= i0) throw std::runtime_error(name + ": steady window is empty");
  const double len = path_length(tr, i0, i1), dpsi = yaw[i1] - yaw[i0];
  f.speed_m_s = len / (tr[i1].t_s - tr[i0].t_s);
  if (std::abs(dpsi) > 1e-3) f.radius_m = len / std::abs(dpsi);
  double sl = 0, sr = 0;
  for (std::size_t k = i0; k <= i1; ++k) {
    sl += tr[k].slip_left;
    sr += tr[k].slip_right;
  }
  f.slip_left = sl / static_cast<double>(i1 - i0 + 1);
  f.slip_right = sr / static_cast<double>(i1 - i0 + 1);
  return f;
}

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

tp::plot::Series path_series(const std::string& label, const std::vector<TruthSample>& tr) {
  tp::plot::Series s;
  s.label = label;
  for (const auto& p : tr) {
    s.x.push_back(p.x_m);
    s.y.push_back(p.y_m);
  }
  return s;
}

/// The soil bin's outline (6.0 m x 3.7 m, Section 5), dashed grey.
tp::plot::Series bed_outline() {
  tp::plot::Series s;
  s.label = "test bed 6.0 x 3.7 m";
  s.x = {0, 6.0, 6.0, 0, 0};
  s.y = {0, 0, 3.7, 3.7, 0};
  s.color = {150, 150, 150};
  s.auto_color = false;
  s.dashed = true;
  s.width_px = 1;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"open-loop validation runs of Hong et al. Fig. 4-5 on the simulated plant"};
  const std::string src = TP_SOURCE_DIR;
  std::vector<std::string> configs, sets;
  std::string out, straight = src + "/deploy/missions/open_loop_straight.yaml",
                   turning = src + "/deploy/missions/open_loop_turning.yaml";
  std::vector<double> ratios = {1.4, 1.6, 1.8, 2.0, 2.2, 2.5};
  double hold_s = 15.0;
  app.add_option("--out", out, "output folder (PNGs, open_loop.csv, open_loop.md)")->required();
  app.add_option("--config", configs,
                 "parameter files, layered (default: deploy/config/vehicle.yaml, sim.yaml)")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--set", sets, "override a parameter: name=value")->allow_extra_args(false);
  app.add_option("--straight", straight, "straight-run schedule (Fig. 4)")
      ->check(CLI::ExistingFile);
  app.add_option("--turning", turning, "rising-ratio turning schedule (Fig. 5)")
      ->check(CLI::ExistingFile);
  app.add_option("--ratios", ratios, "constant omega_L/omega_R ratios, one run each")
      ->check(CLI::Range(1.0001, 20.0))
      ->delimiter(',');
  app.add_option("--hold", hold_s, "time each constant ratio is held [s]")
      ->check(CLI::Range(2.0, 600.0));
  TP_CLI_PARSE(app, argc, argv);
  if (configs.empty()) {
    configs = {src + "/deploy/config/vehicle.yaml", src + "/deploy/config/sim.yaml"};
  }

  tp::sil::StackConfig cfg;
  try {
    cfg = tp::sil::StackConfig::load(configs, sets);
  } catch (const std::exception& e) {
    std::cerr << "tp-open-loop: bad parameter: " << e.what() << "\n";
    return 2;
  }
  try {
    fs::create_directories(out);
    const double b = cfg.plant.plant.vehicle.half_gauge_m;
    std::vector<RunFigures> rows;

    // --- Fig. 4: straight run -------------------------------------------------------------
    const auto s_sched = tp::sim::OpenLoopSchedule::load_file(straight);
    std::cout << "tp-open-loop: straight run " << straight << " (" << s_sched.end_time_s() << " s)"
              << std::endl;
    const auto s_tr = tp::sil::run_open_loop(cfg, s_sched, 0.5, 1.85, 0.0);
    // Steady: after the ramp up (second point) + 1 s, until the ramp down starts.
    const auto& sp = s_sched.points();
    const double s_t0 = sp.size() > 2 ? sp[1].t_s + 1.0 : 0.0;
    const double s_t1 = sp.size() > 2 ? sp[sp.size() - 3].t_s : s_sched.end_time_s();
    rows.push_back(figures("straight (Fig. 4)", s_tr, s_t0, s_t1, s_sched.end_time_s()));
    rows.back().ratio =
        sp.size() > 1 && sp[1].right_rad_s != 0 ? sp[1].left_rad_s / sp[1].right_rad_s : NAN;
    {
      tp::plot::Panel p{"Fig. 4: open-loop straight run (plant truth)", "x [m]", "y [m]", {}, true};
      p.series.push_back(bed_outline());
      p.series.push_back(path_series("mass centre", s_tr));
      tp::plot::Panel v{"speed and track slips", "t [s]", "[m/s], [-]", {}, false};
      tp::plot::Series spd, sl;
      spd.label = "speed [m/s]";
      sl.label = "left/right slip [-]";
      for (const auto& q : s_tr) {
        spd.x.push_back(q.t_s);
        spd.y.push_back(q.speed_m_s);
        sl.x.push_back(q.t_s);
        sl.y.push_back(q.slip_left);
      }
      v.series = {spd, sl};
      tp::plot::save_png({p, v}, out + "/open_loop_straight.png", 1000, 500);
    }

    // --- Fig. 5: rising ratio, one run --------------------------------------------------------
    const auto t_sched = tp::sim::OpenLoopSchedule::load_file(turning);
    std::cout << "tp-open-loop: turning run " << turning << " (" << t_sched.end_time_s() << " s)"
              << std::endl;
    const auto t_tr = tp::sil::run_open_loop(cfg, t_sched, 0.5, 3.0, 0.0);
    const auto& tp_ = t_sched.points();
    {
      RunFigures f = figures(
          "turning, ratio rising (Fig. 5)", t_tr, tp_.size() > 2 ? tp_[1].t_s : 0,
          tp_.size() > 2 ? tp_[tp_.size() - 3].t_s : t_sched.end_time_s(), t_sched.end_time_s());
      f.radius_m = NAN;  // the ratio changes all along: radii per ratio below
      rows.push_back(f);
    }
    // Radius of the rising-ratio run as the ratio passes each schedule point: over +-0.5 s.
    struct Passing {
      double t_s, ratio, radius_m;
    };
    std::vector<Passing> passing;
    {
      const auto yaw = unwrapped_yaw(t_tr);
      for (std::size_t k = 1; k + 2 < tp_.size(); ++k) {
        if (tp_[k].right_rad_s <= 0) continue;
        const std::size_t i0 = index_at(t_tr, tp_[k].t_s - 0.5);
        const std::size_t i1 = std::min(index_at(t_tr, tp_[k].t_s + 0.5), t_tr.size() - 1);
        if (i1 <= i0) continue;
        const double dpsi = std::abs(yaw[i1] - yaw[i0]);
        passing.push_back({tp_[k].t_s, tp_[k].left_rad_s / tp_[k].right_rad_s,
                           dpsi > 1e-4 ? path_length(t_tr, i0, i1) / dpsi : NAN});
      }
    }

    // --- Fig. 5: one run per constant ratio -------------------------------------------------
    // Same mean sprocket speed as the rising schedule's first plateau (or the straight run).
    double sum_rad_s = 2 * 2.06;
    if (tp_.size() > 1) sum_rad_s = tp_[1].left_rad_s + tp_[1].right_rad_s;
    tp::plot::Panel turn{"Fig. 5: open-loop turns at constant omega_L/omega_R (plant truth)",
                         "x [m]",
                         "y [m]",
                         {},
                         true};
    std::vector<double> rho_x, r_plant, r_kin;
    for (double rho : ratios) {
      const double wr = sum_rad_s / (1 + rho), wl = sum_rad_s - wr;
      const tp::sim::OpenLoopSchedule sched(
          {{0.0, 0.0, 0.0}, {1.0, wl, wr}, {1.0 + hold_s, wl, wr}, {2.0 + hold_s, 0.0, 0.0}},
          "constant ratio");
      const auto tr = tp::sil::run_open_loop(cfg, sched, 0.5, 3.0, 0.0);
      std::ostringstream name;
      name << "turning, ratio " << std::setprecision(3) << rho;
      RunFigures f = figures(name.str(), tr, 3.0, 1.0 + hold_s, sched.end_time_s());
      f.ratio = rho;
      f.radius_no_slip_m = b * (rho + 1) / (rho - 1);
      rows.push_back(f);
      std::cout << "tp-open-loop: " << f.name << ": radius " << num(f.radius_m) << " m (no slip "
                << num(f.radius_no_slip_m) << " m), heading " << num(f.final_heading_deg, 1)
                << " deg" << std::endl;
      turn.series.push_back(path_series(name.str(), tr));
      rho_x.push_back(rho);
      r_plant.push_back(f.radius_m);
      r_kin.push_back(f.radius_no_slip_m);
    }
    {
      tp::plot::Panel rising{
          "Fig. 5: ratio rising 1.4 -> 2.5 in one run (plant truth)", "x [m]", "y [m]", {}, true};
      rising.series.push_back(path_series("mass centre", t_tr));
      tp::plot::Series marks;
      marks.label = "ratio 1.4, 1.5 .. 2.5";
      marks.markers = true;
      for (const auto& q : passing) {  // markers only: NaN between them breaks the line
        const std::size_t i = std::min(index_at(t_tr, q.t_s), t_tr.size() - 1);
        marks.x.insert(marks.x.end(), {t_tr[i].x_m, NAN});
        marks.y.insert(marks.y.end(), {t_tr[i].y_m, NAN});
      }
      rising.series.push_back(marks);
      tp::plot::save_png({turn, rising}, out + "/open_loop_turning.png", 1000, 650);
      tp::plot::Panel rad{"steady turning radius vs track speed ratio",
                          "omega_L / omega_R [-]",
                          "radius [m]",
                          {},
                          false};
      tp::plot::Series sp_, sk, sr;
      sp_.label = "plant, ratio held";
      sp_.x = rho_x;
      sp_.y = r_plant;
      sp_.markers = true;
      sk.label = "kinematic, no slip: b (rho + 1) / (rho - 1)";
      sk.x = rho_x;
      sk.y = r_kin;
      sk.dashed = true;
      sr.label = "plant, ratio rising (at each 0.1 step)";
      sr.markers = true;
      for (const auto& q : passing) {
        sr.x.push_back(q.ratio);
        sr.y.push_back(q.radius_m);
      }
      rad.series = {sp_, sk, sr};
      tp::plot::save_png({rad}, out + "/open_loop_radius.png", 900, 550);
    }

    // --- table -------------------------------------------------------------------------------
    std::ofstream csv(out + "/open_loop.csv");
    csv << "run,ratio,duration_s,travelled_m,displacement_m,lateral_m,final_heading_deg,"
           "radius_m,radius_no_slip_m,speed_m_s,slip_left,slip_right\n";
    for (const auto& f : rows) {
      csv << '"' << f.name << "\"," << num(f.ratio, 4) << ',' << num(f.duration_s, 2) << ','
          << num(f.travelled_m, 4) << ',' << num(f.displacement_m, 4) << ',' << num(f.lateral_m, 4)
          << ',' << num(f.final_heading_deg, 2) << ',' << num(f.radius_m, 4) << ','
          << num(f.radius_no_slip_m, 4) << ',' << num(f.speed_m_s, 4) << ',' << num(f.slip_left, 4)
          << ',' << num(f.slip_right, 4) << "\n";
    }
    std::ofstream md(out + "/open_loop.md");
    const auto& st = rows.front();
    md << "### Open-loop runs (Hong et al. Fig. 4-5), simulated plant\n\n"
       << "Plant truth, no feedback; sprocket-speed schedules `"
       << fs::path(straight).filename().string() << "`, `" << fs::path(turning).filename().string()
       << "`, and one run per constant ratio (" << hold_s
       << " s held, omega_L + omega_R = " << num(sum_rad_s, 2) << " rad/s). Half gauge b = " << b
       << " m.\n\n"
       << "| run | omega_L/omega_R | travelled [m] | final heading [deg] | turning radius [m] | "
          "no-slip radius [m] | speed [m/s] | slip L / R |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& f : rows) {
      md << "| " << f.name << " | " << num(f.ratio, 2) << " | " << num(f.travelled_m) << " | "
         << num(f.final_heading_deg, 1) << " | " << num(f.radius_m) << " | "
         << num(f.radius_no_slip_m) << " | " << num(f.speed_m_s, 4) << " | " << num(f.slip_left)
         << " / " << num(f.slip_right) << " |\n";
    }
    md << "\nStraight run: travelled " << num(st.travelled_m) << " m (paper: \"a total travel of "
       << "1.5 m\"), lateral drift " << num(st.lateral_m * 100, 2) << " cm, final heading "
       << num(st.final_heading_deg, 2)
       << " deg. The paper's 2.4 cm is the gap between its simulation and its experiment at the "
          "end of the run; there is no experiment here to compare with.\n\n"
       << "Turning: the paper raises omega_L/omega_R from 1.4 to 2.5 and states no radii; its "
          "simulation matched its experiment for ratios below 2.0 only. Rising-ratio run, "
          "radius as each ratio is passed:\n\n| ratio | radius [m] |\n|---|---|\n";
    for (const auto& q : passing)
      md << "| " << num(q.ratio, 2) << " | " << num(q.radius_m) << " |\n";
    md << "\nPlots: `open_loop_straight.png`, `open_loop_turning.png`, `open_loop_radius.png`.\n";
    if (!csv || !md) throw std::runtime_error("cannot write the table files in " + out);
    std::cout << "tp-open-loop: straight travelled " << num(st.travelled_m) << " m, lateral "
              << num(st.lateral_m * 100, 2) << " cm, heading " << num(st.final_heading_deg, 2)
              << " deg; rising-ratio turn heading " << num(rows[1].final_heading_deg, 1)
              << " deg; wrote " << out << "/open_loop.{md,csv}, open_loop_*.png" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "tp-open-loop: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
