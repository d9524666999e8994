// Slip-curve identification end to end over Fast DDS: deploy/ident-runs.sh records straight runs
// of the real plant process under five drawbar loads (hose pull -100..450 N) with tp-record,
// tp-slip-ident identifies the curve from the run files, and the file it writes must load with
// control's SlipCurve and match the plant's true soil model.
//
// Tolerances, measured: over 8 runs of this test's five loads (sensor seeds 1, 11, 21, 31, 41,
// 51, 61, 71; 1 cm / 10 Hz fixes, 40 s straight runs) the identified zero-force slip was within
// 0.0012 of the true 0.0300 and the slope there within 3.8 % of the true one (~8340 N per unit
// slip); asserted: 0.004 and 8 %. Each run takes ~4 s at 20x real time on an idle machine
// (31-53 s for the five on a loaded 2-core one).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/slip_curve.hpp"
#include "params/params.hpp"
#include "sim/model/plant_params.hpp"
#include "stack.hpp"
#include "vehicle/traction.hpp"

namespace fs = std::filesystem;
using tp::systest::bin_dir;
using tp::systest::Process;
using tp::systest::source_dir;

namespace {

double slope_at(const std::function<double(double)>& f, double i, double h = 0.005) {
  return (f(i + h) - f(i - h)) / (2 * h);
}

}  // namespace

TEST(SystemIdent, RecordedStraightRunsIdentifyThePlantsSlipCurve) {
  const std::string dir = std::string(getenv("TP_BUILD_DIR") ? getenv("TP_BUILD_DIR") : "build") +
                          "/test_out/system_ident";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int domain = 20 + (getpid() * 11 + 5) % 200;
  const std::vector<double> loads = {-100, 0, 150, 300, 450};
  {
    Process run("ident-runs",
                {"/bin/bash", source_dir() + "/deploy/ident-runs.sh", "--out", dir + "/out",
                 "--domain", std::to_string(domain), "--bin", bin_dir(), "--loads",
                 "-100,0,150,300,450", "--rtf", "10"},
                dir + "/ident-runs.log");
    const auto rc = run.wait(std::chrono::seconds(100));
    ASSERT_TRUE(rc.has_value()) << "ident-runs.sh did not finish in 100 s\n"
                                << tp::systest::Stack::tail(dir + "/ident-runs.log", 30);
    ASSERT_EQ(*rc, 0) << tp::systest::Stack::tail(dir + "/ident-runs.log", 30);
  }
  const std::string out = dir + "/out";
  for (double f : loads) {
    std::ostringstream name;
    name << out << "/runs/load_" << f << ".db";
    EXPECT_TRUE(fs::exists(name.str())) << name.str();
  }

  // The plant's true curve, from its soil model with the parameters the plant ran with.
  tp::sim::PlantParams pp;
  tp::params::Registry reg;
  pp.declare(reg, "");
  reg.load_yaml_file(source_dir() + "/deploy/config/vehicle.yaml");
  pp.validate();
  auto truth = [&](double i) {
    return tp::vehicle::net_force_total_n(i, pp.soil, pp.vehicle, pp.vehicle_load_n());
  };
  const double i0_true =
      tp::vehicle::slip_for_net_force_total(0.0, pp.soil, pp.vehicle, pp.vehicle_load_n()).slip;
  const double k_true = slope_at(truth, i0_true);

  // What control will load.
  const auto curve = tp::control::SlipCurve::load(out + "/slip_curve_identified.yaml");
  const double i0 = curve.zero_force_slip();
  const double k = slope_at([&](double i) { return curve.total_net_force_n(i); }, i0);
  std::cout << "identified zero-force slip " << i0 << " (true " << i0_true << "), slope " << k
            << " N/slip (true " << k_true << "), fit: " << curve.fit() << std::endl;
  EXPECT_NEAR(i0, i0_true, 0.004);
  EXPECT_NEAR(k / k_true, 1.0, 0.08);
  // The curve reaches the heaviest load near where the plant does.
  const double i450_true =
      tp::vehicle::slip_for_net_force_total(450, pp.soil, pp.vehicle, pp.vehicle_load_n()).slip;
  EXPECT_NEAR(curve.slip_for_total_force(450).slip, i450_true, 0.02);
  // On this curved soil the Wong-shaped fit is the better one and the one written.
  EXPECT_EQ(curve.fit().rfind("Wong-shaped", 0), 0u) << curve.fit();

  // Each run's net force is its load, read from the recorded load cell.
  std::ifstream csv(out + "/slip_ident_points.csv");
  ASSERT_TRUE(csv) << "no points file";
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    ASSERT_GE(c.size(), 14u) << line;
    const double load = std::stod(c[0].substr(5, c[0].size() - 8));  // load_<F>.db
    EXPECT_NEAR(std::stod(c[9]), load, 2.0) << line;
    EXPECT_EQ(c[13], "load cell") << line;
    EXPECT_EQ(c[12], "tp/nav/pose_fix") << line;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(loads.size()));
  EXPECT_TRUE(fs::exists(out + "/slip_ident.png"));
  EXPECT_TRUE(fs::exists(out + "/slip_ident.md"));
}
