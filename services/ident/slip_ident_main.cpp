// tp-slip-ident: identifies the net-track-force vs slip curve (Hong et al., Fig. 11) from
// recorded straight runs under different loads (run files of tp-record), and writes the
// slip-curve file control loads.
//
//   tp-slip-ident RUN.db[=LOAD_N] ... --out DIR [--config vehicle.yaml] [--reference true.yaml]
//
// Per run: the steady window of the track speed plateau, the slip (Eq. 4-5: encoder sprocket
// speeds, speed over ground from the fixes or the navigation state) and the total net force
// (the mean drawbar pull of the load cell, or LOAD_N given after the file name). Then the
// paper's least-squares line and a Wong-shaped curve (common/ident), R^2 and RMS residual of
// each, their zero-force slips, and the better one (smaller residual standard deviation,
// which counts the Wong curve's third parameter) written as DIR/slip_curve_identified.yaml,
// checked by loading it with control's SlipCurve. DIR also gets slip_ident.png (points, both
// fits, the reference curve when given), slip_ident.md and slip_ident_points.csv.
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "config/process_config.hpp"
#include "control/slip_curve.hpp"
#include "ident/bag_series.hpp"
#include "ident/slip_fit.hpp"
#include "params/params.hpp"
#include "plot/plot.hpp"
#include "recorder/bag.hpp"
#include "vehicle/vehicle_params.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tp::ident;

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

std::string fixed(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

struct Input {
  std::string path;
  double load_n = std::numeric_limits<double>::quiet_NaN();
};

Input parse_input(const std::string& arg) {
  Input in{arg};
  const auto eq = arg.rfind('=');
  if (eq != std::string::npos && !fs::exists(arg)) {
    in.path = arg.substr(0, eq);
    const std::string v = arg.substr(eq + 1);
    try {
      std::size_t used = 0;
      in.load_n = std::stod(v, &used);
      if (used != v.size() || !std::isfinite(in.load_n)) throw std::invalid_argument(v);
    } catch (const std::exception&) {
      throw IdentError(arg + ": '" + v + "' after '=' is not a load in N");
    }
  }
  return in;
}

/// The reference curve's zero-force slip and slope there (central difference over +-h).
struct CurveFacts {
  double zero_slip = NAN, slope_n = NAN;
};
CurveFacts facts_of(const tp::control::SlipCurve& c, double h = 0.005) {
  CurveFacts f;
  const auto z = c.slip_for_total_force(0.0);
  if (z.clamped) return f;
  f.zero_slip = z.slip;
  f.slope_n = (c.total_net_force_n(z.slip + h) - c.total_net_force_n(z.slip - h)) / (2 * h);
  return f;
}

tp::plot::Series curve_series(const std::string& label, const std::function<double(double)>& f,
                              double lo, double hi, bool dashed) {
  tp::plot::Series s;
  s.label = label;
  s.dashed = dashed;
  for (int k = 0; k <= 200; ++k) {
    const double x = lo + (hi - lo) * k / 200.0;
    s.x.push_back(x);
    s.y.push_back(f(x));
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"identify the net track force vs slip curve (Fig. 11) from recorded straight runs"};
  std::vector<std::string> inputs, configs;
  std::string out, reference, model = "best", tracks = "auto", ground = "auto", vehicle_id;
  RunOptions ro;
  tp::vehicle::VehicleParams vp;
  double slip_min = -0.1, slip_max = 0.0;
  int curve_points = 40;
  app.add_option("runs", inputs, "run files (tp-record SQLite), each RUN.db or RUN.db=LOAD_N")
      ->required();
  app.add_option("--out", out, "output folder (curve YAML, PNG, Markdown, CSV)");
  app.add_option("--config", configs, "vehicle parameter files (vehicle.sprocket_radius_m ...)")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  app.add_option("--reference", reference,
                 "a slip-curve file to compare with (e.g. the plant's, from tp-soil-curve)")
      ->check(CLI::ExistingFile);
  app.add_option("--model", model, "curve to write: best, line or wong")
      ->check(CLI::IsMember({"best", "line", "wong"}));
  app.add_option("--tracks", tracks, "track angles from: auto, odometry, feedback")
      ->check(CLI::IsMember({"auto", "odometry", "feedback"}));
  app.add_option("--ground", ground, "speed over ground from: auto, fix, nav")
      ->check(CLI::IsMember({"auto", "fix", "nav"}));
  app.add_option("--vehicle-id", vehicle_id, "vehicle to analyse (default: the first recorded)");
  app.add_option("--settle", ro.settle_s, "skip this long after the plateau starts [s]")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--end-margin", ro.end_margin_s, "and this long before it ends [s]")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--plateau-tol", ro.plateau_tol, "relative track speed band of the plateau")
      ->check(CLI::Range(0.001, 0.5));
  app.add_option("--min-window", ro.min_window_s, "shortest usable steady window [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--slip-min", slip_min, "lowest slip of the written curve")
      ->check(CLI::Range(-0.9, 0.0));
  app.add_option("--slip-max", slip_max,
                 "highest slip of the written curve (0: the largest run slip for the line, "
                 "max(0.6, that) for the Wong curve)")
      ->check(CLI::Range(0.0, 0.95));
  app.add_option("--curve-points", curve_points, "points of a written Wong curve")
      ->check(CLI::Range(4, 1000));
  TP_CLI_PARSE(app, argc, argv);

  try {
    tp::params::Registry reg;
    vp.declare(reg, "vehicle.");
    tp::params::load_config_files(reg, configs, tp::config::known_sections());
    vp.validate();
  } catch (const std::exception& e) {
    std::cerr << "tp-slip-ident: bad parameter: " << e.what() << "\n";
    return 2;
  }
  ro.sprocket_radius_m = vp.sprocket_radius_m;
  ro.half_gauge_m = vp.half_gauge_m;

  // --- one point per run --------------------------------------------------------------------
  struct Row {
    std::string file;
    BagSeries bag;
    RunPoint rp;
  };
  std::vector<Row> rows;
  int bad = 0;
  for (const auto& arg : inputs) {
    try {
      const Input in = parse_input(arg);
      Row r;
      r.file = in.path;
      r.bag = read_bag_series(in.path, {vehicle_id, tracks, ground});
      RunOptions o = ro;
      o.load_override_n = in.load_n;
      if (r.bag.load_topic.empty() && !std::isfinite(in.load_n)) {
        throw IdentError(in.path +
                         ": no drawbar pull recorded (tp/test_rig/drawbar_pull): give "
                         "the load as " +
                         in.path + "=LOAD_N");
      }
      r.rp = analyse_run(r.bag.series, o);
      std::cout << "tp-slip-ident: " << fs::path(in.path).filename().string() << ": window "
                << fixed(r.rp.t0_s, 1) << "-" << fixed(r.rp.t1_s, 1) << " s, sprockets "
                << fixed(r.rp.left_rad_s, 4) << "/" << fixed(r.rp.right_rad_s, 4)
                << " rad/s, speed " << fixed(r.rp.speed_m_s, 5) << " m/s (" << r.bag.ground_topic
                << "), slip " << fixed(r.rp.point.slip, 4) << ", net force "
                << fixed(r.rp.point.net_force_n, 1) << " N (" << r.rp.load_source << ", sd "
                << fixed(r.rp.load_std_n, 1) << " N), heading " << fixed(r.rp.heading_change_deg, 2)
                << " deg" << std::endl;
      rows.push_back(std::move(r));
    } catch (const std::exception& e) {
      std::cerr << "tp-slip-ident: " << arg << ": " << e.what() << "\n";
      ++bad;
    }
  }
  if (bad) {
    std::cerr << "tp-slip-ident: " << bad << " of " << inputs.size()
              << " runs unusable (see above); nothing identified\n";
    return 2;
  }
  std::vector<SlipPoint> pts;
  double max_slip = -1;
  for (const auto& r : rows) {
    pts.push_back(r.rp.point);
    max_slip = std::max(max_slip, r.rp.point.slip);
  }

  // --- fits -----------------------------------------------------------------------------------
  LineFit line;
  std::optional<WongFit> wong;
  try {
    line = fit_line(pts);
  } catch (const IdentError& e) {
    std::cerr << "tp-slip-ident: cannot fit a line: " << e.what() << "\n";
    return 2;
  }
  std::string wong_why;
  try {
    wong = fit_wong(pts);
  } catch (const IdentError& e) {
    wong_why = e.what();
  }
  std::cout << "tp-slip-ident: line: slope " << num(line.slope_n, 5) << " N/slip, zero-force slip "
            << fixed(line.zero_force_slip, 4) << ", R^2 " << fixed(line.stats.r2, 5) << ", RMS "
            << fixed(line.stats.rms_residual_n, 2) << " N" << std::endl;
  if (wong) {
    std::cout << "tp-slip-ident: Wong: A " << fixed(wong->f_max_total_n, 1) << " N, l_c/K "
              << num(wong->shape, 5) << ", R " << fixed(wong->resistance_n, 1)
              << " N, zero-force slip " << fixed(wong->zero_force_slip, 4) << ", slope there "
              << num(wong->slope_at_zero_n, 5) << " N/slip, R^2 " << fixed(wong->stats.r2, 5)
              << ", RMS " << fixed(wong->stats.rms_residual_n, 2) << " N; at full slip "
              << fixed(wong->force_n(1.0), 1) << " N (paper: about 589 N maximum)" << std::endl;
  } else {
    std::cout << "tp-slip-ident: Wong: not fitted: " << wong_why << std::endl;
  }
  std::string chosen = model;
  if (chosen == "best") {
    chosen = wong && wong->stats.residual_std_n < line.stats.residual_std_n ? "wong" : "line";
  }
  if (chosen == "wong" && !wong) {
    std::cerr << "tp-slip-ident: --model wong, but " << wong_why << "\n";
    return 2;
  }

  std::optional<tp::control::SlipCurve> ref;
  CurveFacts rf;
  if (!reference.empty()) {
    try {
      ref = tp::control::SlipCurve::load(reference);
      rf = facts_of(*ref);
      std::cout << "tp-slip-ident: reference " << reference << ": zero-force slip "
                << fixed(rf.zero_slip, 4) << ", slope there " << num(rf.slope_n, 5) << " N/slip"
                << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "tp-slip-ident: reference: " << e.what() << "\n";
      return 2;
    }
  }

  // --- the curve file -------------------------------------------------------------------------
  const double hi = slip_max > 0 ? slip_max : chosen == "line" ? max_slip : std::max(0.6, max_slip);
  double fmax = -1e300, fmin = 1e300, smin = 1;
  for (const auto& p : pts) {
    fmax = std::max(fmax, p.net_force_n);
    fmin = std::min(fmin, p.net_force_n);
    smin = std::min(smin, p.slip);
  }
  std::ostringstream src, fit;
  src << "tp-slip-ident: " << rows.size() << " straight runs, net force " << fixed(fmin, 0)
      << " to " << fixed(fmax, 0) << " N at slip " << fixed(smin, 4) << " to "
      << fixed(max_slip, 4);
  CurveFile file;
  try {
    if (chosen == "line") {
      fit << "linear least squares, " << num(line.slope_n, 6)
          << " N per unit slip (total of both tracks), zero force at slip "
          << fixed(line.zero_force_slip, 4) << ", R^2 " << fixed(line.stats.r2, 4) << ", RMS "
          << fixed(line.stats.rms_residual_n, 1) << " N";
      file = slip_curve_file([&](double i) { return line.force_n(i); }, slip_min, hi, 2,
                             line.zero_force_slip, src.str(), fit.str(),
                             {"Net track force (both tracks) vs slip, identified from recorded "
                              "straight runs under different loads",
                              "by tp-slip-ident (Hong et al. Fig. 11): the least-squares line.",
                              "Beyond the measured slips the line is extrapolated."});
    } else {
      fit << "Wong-shaped, F = A g(i; l_c/K) - R: A " << fixed(wong->f_max_total_n, 1)
          << " N, l_c/K " << num(wong->shape, 5) << ", R " << fixed(wong->resistance_n, 1)
          << " N; zero force at slip " << fixed(wong->zero_force_slip, 4) << ", R^2 "
          << fixed(wong->stats.r2, 4) << ", RMS " << fixed(wong->stats.rms_residual_n, 1) << " N";
      file = slip_curve_file([&](double i) { return wong->force_n(i); }, slip_min, hi, curve_points,
                             wong->zero_force_slip, src.str(), fit.str(),
                             {"Net track force (both tracks) vs slip, identified from recorded "
                              "straight runs under different loads",
                              "by tp-slip-ident (Hong et al. Fig. 11): Wong's law shape "
                              "(common/ident/slip_fit.hpp)."});
    }
  } catch (const IdentError& e) {
    std::cerr << "tp-slip-ident: " << e.what() << "\n";
    return 2;
  }
  std::cout << "tp-slip-ident: chose the " << chosen << " fit (residual sd line "
            << fixed(line.stats.residual_std_n, 2) << " N"
            << (wong ? ", Wong " + fixed(wong->stats.residual_std_n, 2) + " N" : "") << ")"
            << std::endl;
  if (out.empty()) {
    std::cout << file.yaml;
    return 0;
  }

  try {
    fs::create_directories(out);
    const std::string yaml_path = out + "/slip_curve_identified.yaml";
    {
      std::ofstream f(yaml_path);
      if (!(f << file.yaml)) throw std::runtime_error("cannot write " + yaml_path);
    }
    const auto loaded = tp::control::SlipCurve::load(yaml_path);  // what control will do
    const CurveFacts lf = facts_of(loaded);

    // Plot.
    const double x_lo = std::min(slip_min, smin - 0.02), x_hi = std::max(hi, max_slip + 0.02);
    tp::plot::Panel p{"net track force vs slip: identified from recorded straight runs (Fig. 11)",
                      "slip [-]",
                      "total net force of both tracks [N]",
                      {},
                      false};
    tp::plot::Series ps;
    ps.label = "runs (" + std::to_string(pts.size()) + ")";
    ps.markers = true;
    ps.auto_color = false;  // black circles, the fits take the palette
    for (const auto& q : pts) {
      ps.x.insert(ps.x.end(), {q.slip, NAN});
      ps.y.insert(ps.y.end(), {q.net_force_n, NAN});
    }
    p.series.push_back(ps);
    p.series.push_back(curve_series(
        "line fit, R^2 " + fixed(line.stats.r2, 4), [&](double i) { return line.force_n(i); }, x_lo,
        x_hi, false));
    if (wong) {
      p.series.push_back(curve_series(
          "Wong fit, R^2 " + fixed(wong->stats.r2, 4), [&](double i) { return wong->force_n(i); },
          x_lo, x_hi, false));
    }
    if (ref) {
      p.series.push_back(curve_series(
          "reference curve (dashed)", [&](double i) { return ref->total_net_force_n(i); }, x_lo,
          x_hi, true));
    }
    tp::plot::save_png({p}, out + "/slip_ident.png", 1000, 650);

    // Points.
    std::ofstream csv(out + "/slip_ident_points.csv");
    csv << "file,t0_s,t1_s,left_rad_s,right_rad_s,speed_m_s,slip_left,slip_right,slip,"
           "net_force_n,load_std_n,heading_change_deg,ground,load\n";
    for (const auto& r : rows) {
      csv << fs::path(r.file).filename().string() << ',' << r.rp.t0_s << ',' << r.rp.t1_s << ','
          << num(r.rp.left_rad_s, 8) << ',' << num(r.rp.right_rad_s, 8) << ','
          << num(r.rp.speed_m_s, 8) << ',' << num(r.rp.slip_left, 6) << ','
          << num(r.rp.slip_right, 6) << ',' << num(r.rp.point.slip, 6) << ','
          << num(r.rp.point.net_force_n, 6) << ',' << num(r.rp.load_std_n, 4) << ','
          << num(r.rp.heading_change_deg, 4) << ',' << r.bag.ground_topic << ',' << r.rp.load_source
          << "\n";
    }

    // Markdown.
    std::ofstream md(out + "/slip_ident.md");
    md << "### Slip-curve identification (Hong et al. Fig. 11) from recorded runs\n\n"
       << rows.size() << " straight runs recorded from the bus (" << rows.front().bag.tracks_topic
       << ", " << rows.front().bag.ground_topic << ", "
       << (rows.front().bag.load_topic.empty() ? "loads given" : rows.front().bag.load_topic)
       << "); steady window per run from the track speed plateau.\n\n"
       << "| run | window [s] | speed [m/s] | slip | net force [N] |\n|---|---|---|---|---|\n";
    for (const auto& r : rows) {
      md << "| " << fs::path(r.file).filename().string() << " | " << fixed(r.rp.t0_s, 1) << "-"
         << fixed(r.rp.t1_s, 1) << " | " << fixed(r.rp.speed_m_s, 4) << " | "
         << fixed(r.rp.point.slip, 4) << " | " << fixed(r.rp.point.net_force_n, 1) << " |\n";
    }
    md << "\n| | zero-force slip | slope at zero force [N/slip] | net force at slip 1 [N] | "
          "R^2 | RMS residual [N] |\n"
       << "|---|---|---|---|---|---|\n"
       << "| paper (Fig. 11, line fit of experiments) | about 0.03 | - | about 589 (max. "
          "measured) | - | - |\n"
       << "| line fit | " << fixed(line.zero_force_slip, 4) << " | " << fixed(line.slope_n, 0)
       << " | " << fixed(line.force_n(1.0), 0) << " (extrapolated) | " << fixed(line.stats.r2, 4)
       << " | " << fixed(line.stats.rms_residual_n, 2) << " |\n";
    if (wong) {
      md << "| Wong fit (A " << fixed(wong->f_max_total_n, 0) << " N, l_c/K "
         << fixed(wong->shape, 2) << ", R " << fixed(wong->resistance_n, 0) << " N) | "
         << fixed(wong->zero_force_slip, 4) << " | " << fixed(wong->slope_at_zero_n, 0) << " | "
         << fixed(wong->force_n(1.0), 0) << " | " << fixed(wong->stats.r2, 4) << " | "
         << fixed(wong->stats.rms_residual_n, 2) << " |\n";
    }
    if (ref) {
      md << "| reference `" << fs::path(reference).filename().string() << "` | "
         << fixed(rf.zero_slip, 4) << " | " << fixed(rf.slope_n, 0) << " | "
         << fixed(ref->total_net_force_n(ref->max_slip()), 0) << " (at slip "
         << fixed(ref->max_slip(), 2) << ") | - | - |\n";
    }
    md << "\nWritten: `slip_curve_identified.yaml` (" << chosen << " fit, " << file.points.size()
       << " points, slip " << fixed(slip_min, 2) << " to " << fixed(hi, 3)
       << "); loaded back with control's SlipCurve: zero-force slip " << fixed(lf.zero_slip, 4)
       << ". Plot: `slip_ident.png`.\n";
    if (!csv || !md) throw std::runtime_error("cannot write the report files in " + out);
    std::cout << "tp-slip-ident: wrote " << yaml_path << " (loads: zero-force slip "
              << fixed(lf.zero_slip, 4) << ", slope " << num(lf.slope_n, 5)
              << " N/slip), slip_ident.png, slip_ident.md, slip_ident_points.csv" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "tp-slip-ident: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
