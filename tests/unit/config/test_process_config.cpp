// tp::config: ControlConfig presets and the slip curve file, the repo's deploy/config files
// loading into every process's configuration, and tp::sil::StackConfig's --set handling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "config/process_config.hpp"
#include "control/control_presets.hpp"
#include "params/params.hpp"
#include "sim/model/plant_config.hpp"
#include "sim/sil/sil_runner.hpp"

using tp::config::ControlConfig;
using tp::params::ParamError;
using tp::params::Registry;

namespace {

std::string source_dir() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return d ? d : "";
}
std::string config_dir() {
  return source_dir() + "/deploy/config";
}
std::vector<std::string> deploy_files() {
  return {config_dir() + "/vehicle.yaml", config_dir() + "/sim.yaml"};
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/tp_config_" + name;
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParamError thrown";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(source_dir().empty()) << "TP_SOURCE_DIR is not set (run through ctest)";
  }
};

}  // namespace

TEST_F(ConfigTest, KnownSectionsEndWithADotAndCoverEveryProcess) {
  const auto& s = tp::config::known_sections();
  for (const auto& sec : s) EXPECT_EQ(sec.back(), '.') << sec;
  for (const char* want : {"vehicle.", "soil.", "plant.", "sensors.", "guidance.", "control.",
                           "fusion.", "motor_io."}) {
    EXPECT_NE(std::find(s.begin(), s.end(), want), s.end()) << want;
  }
}

TEST_F(ConfigTest, ResolvePath) {
  EXPECT_EQ(tp::config::resolve_path("/abs/curve.yaml", "/base"), "/abs/curve.yaml");
  EXPECT_EQ(tp::config::resolve_path("curve.yaml", "/base/dir"), "/base/dir/curve.yaml");
  EXPECT_EQ(tp::config::resolve_path("curve.yaml", ""), "./curve.yaml");
  EXPECT_EQ(tp::config::resolve_path("", "/base"), "");
}

TEST_F(ConfigTest, ValidateAppliesTheNamedPreset) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.set("control.preset", "paper_exp");
  c.validate(config_dir());
  // Hong et al. Table 3 with Table 1's inertia.
  EXPECT_EQ(c.controller.gains.k_v_p, 60.0);
  EXPECT_EQ(c.controller.gains.k_v_i, 0.2);
  EXPECT_EQ(c.controller.gains.k_psi_d, 0.1);
  EXPECT_EQ(c.controller.gains.k_psi_p, 0.5);
  EXPECT_EQ(c.controller.gains.k_psi, 0.1);
  EXPECT_EQ(c.controller.model_inertia_kg_m2, 5988.0);
  // Limits and mass are not the preset's business.
  EXPECT_EQ(c.controller.model_mass_kg, 167.0);
  EXPECT_EQ(c.curve().points().size(), 36u) << "slip_curve_plant.yaml has 36 points";
}

TEST_F(ConfigTest, PaperSimPresetFromAFile) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.load_yaml_file(write_file("paper_sim.yaml", "control: {preset: paper_sim}\n"));
  c.validate(config_dir());
  EXPECT_EQ(c.controller.gains.k_v_p, 20.0);
  EXPECT_EQ(c.controller.gains.k_v_i, 3.0);
  EXPECT_EQ(c.controller.gains.k_psi, 0.02);
  EXPECT_EQ(c.controller.model_inertia_kg_m2, 5988.0);
}

TEST_F(ConfigTest, GainSetInAFileWithANamedPresetIsRejected) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.load_yaml_file(
      write_file("gain_and_preset.yaml", "control:\n  preset: paper_exp\n  k_psi: 0.7\n"));
  const auto why = error_of([&] { c.validate(config_dir()); });
  EXPECT_TRUE(contains(why, "control.preset")) << why;
  EXPECT_TRUE(contains(why, "paper_exp")) << why;
  EXPECT_TRUE(contains(why, "custom")) << why;
}

TEST_F(ConfigTest, GainSetWithTheDefaultPresetIsRejectedToo) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.load_yaml_file(write_file("gain_only.yaml", "control: {k_v_p: 33}\n"));
  const auto why = error_of([&] { c.validate(config_dir()); });
  EXPECT_TRUE(contains(why, "control.preset")) << why;
  EXPECT_TRUE(contains(why, "trackpilot")) << why;
}

TEST_F(ConfigTest, CustomPresetKeepsTheFileGains) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.load_yaml_file(write_file("custom.yaml",
                              "control:\n  preset: custom\n  k_v_p: 33\n  k_psi_p: 12.5\n"
                              "  model_inertia_kg_m2: 250\n"));
  c.validate(config_dir());
  EXPECT_EQ(c.controller.gains.k_v_p, 33.0);
  EXPECT_EQ(c.controller.gains.k_psi_p, 12.5);
  EXPECT_EQ(c.controller.gains.k_v_i, 3.26) << "unset gains keep their defaults";
  EXPECT_EQ(c.controller.gains.k_psi_d, 22.5);
  EXPECT_EQ(c.controller.gains.k_psi, 10.7);
  EXPECT_EQ(c.controller.model_inertia_kg_m2, 250.0);
}

TEST_F(ConfigTest, UnknownPresetIsRejectedWhenSet) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  const auto why = error_of([&] { r.set("control.preset", "paper"); });
  EXPECT_TRUE(contains(why, "control.preset")) << why;
  EXPECT_TRUE(contains(why, "custom")) << why;
}

TEST_F(ConfigTest, MissingSlipCurveFileNamesTheParameter) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  r.set("control.slip_curve_file", "no_such_curve.yaml");
  const auto why = error_of([&] { c.validate(config_dir()); });
  EXPECT_EQ(why.rfind("control.slip_curve_file: ", 0), 0u) << why;
  EXPECT_TRUE(contains(why, "no_such_curve.yaml")) << why;
}

TEST_F(ConfigTest, SlipCurveFileIsResolvedAgainstBaseDir) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  // The default "slip_curve_plant.yaml" exists only in deploy/config.
  EXPECT_THROW(c.validate(::testing::TempDir() + "/tp_config_nowhere"), ParamError);
  ControlConfig c2;
  Registry r2;
  c2.declare(r2);
  r2.set("control.slip_curve_file", config_dir() + "/slip_curve_paper.yaml");  // absolute
  c2.validate("/nonexistent_base");
  EXPECT_GE(c2.curve().points().size(), 2u);
}

TEST_F(ConfigTest, DeployFilesLoadIntoControlConfig) {
  Registry r;
  ControlConfig c;
  c.declare(r);
  tp::params::load_config_files(r, deploy_files(), tp::config::known_sections());
  c.validate(config_dir());
  EXPECT_EQ(c.preset, "trackpilot");
  EXPECT_EQ(c.rate_hz, 20.0);
  EXPECT_EQ(c.vehicle.half_gauge_m, 0.275);
  EXPECT_EQ(c.vehicle.sprocket_radius_m, 0.05);
  // The trackpilot preset is the ControlGains defaults with the physical inertia.
  EXPECT_EQ(c.controller.gains.k_psi, 10.7);
  EXPECT_EQ(c.controller.model_inertia_kg_m2, 19.1);
  EXPECT_NEAR(c.curve().zero_force_slip(), 0.03, 0.001);
}

TEST_F(ConfigTest, DeployFilesLoadIntoGuidanceFusionAndMotorIoConfigs) {
  {
    Registry r;
    tp::config::GuidanceConfig g;
    g.declare(r);
    tp::params::load_config_files(r, deploy_files(), tp::config::known_sections());
    EXPECT_NO_THROW(g.validate());
    EXPECT_EQ(g.rate_hz, 20.0);
  }
  {
    Registry r;
    tp::config::FusionConfig f;
    f.declare(r);
    tp::params::load_config_files(r, deploy_files(), tp::config::known_sections());
    EXPECT_NO_THROW(f.validate());
    EXPECT_EQ(f.rate_hz, 50.0);
    EXPECT_EQ(f.vehicle.inertia_kg_m2, 19.1);
  }
  {
    Registry r;
    tp::config::MotorIoConfig m;
    m.declare(r);
    tp::params::load_config_files(r, deploy_files(), tp::config::known_sections());
    EXPECT_NO_THROW(m.validate());
    EXPECT_EQ(m.rate_hz, 100.0);
    EXPECT_EQ(m.loop_priority, 30);
    EXPECT_EQ(m.driver, "sim");
  }
}

TEST_F(ConfigTest, DeployFilesLoadIntoPlantConfig) {
  Registry r;
  tp::sim::PlantConfig p;
  p.declare(r);
  tp::params::load_config_files(r, deploy_files(), tp::config::known_sections());
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.sensors.seed, 7) << "sim.yaml sets sensors.seed: 7 (default 1)";
  EXPECT_EQ(p.rate_hz, 1000.0);
  EXPECT_EQ(p.clock_period_s, 0.005);
  EXPECT_EQ(p.plant.soil.cohesion_pa, 2560.0);
  EXPECT_EQ(p.plant.soil.motion_resistance_n, 344.0);
  EXPECT_EQ(p.plant.vehicle.mass_kg, 167.0);
}

TEST_F(ConfigTest, LaterFilesOverrideTheDeployFiles) {
  Registry r;
  tp::config::MotorIoConfig m;
  m.declare(r);
  auto files = deploy_files();
  files.push_back(write_file("override.yaml", "motor_io: {rate_hz: 200}\ncontrol: {rate_hz: 5}\n"));
  tp::params::load_config_files(r, files, tp::config::known_sections());
  EXPECT_EQ(m.rate_hz, 200.0);
}

TEST_F(ConfigTest, MotorIoCommandTimeoutMustCoverTwoLoopPeriods) {
  Registry r;
  tp::config::MotorIoConfig m;
  m.declare(r);
  r.set("motor_io.rate_hz", "10");              // period 0.1 s
  r.set("motor_io.command_timeout_s", "0.19");  // < 2 periods
  const auto why = error_of([&] { m.validate(); });
  EXPECT_TRUE(contains(why, "command_timeout_s")) << why;
  r.set("motor_io.command_timeout_s", "0.2");
  EXPECT_NO_THROW(m.validate());
}

TEST_F(ConfigTest, StackConfigLoadsTheDeployFiles) {
  const auto c = tp::sil::StackConfig::load(deploy_files());
  EXPECT_EQ(c.plant.sensors.seed, 7);
  EXPECT_EQ(c.control.rate_hz, 20.0);
  EXPECT_EQ(c.fusion.rate_hz, 50.0);
  EXPECT_EQ(c.motor_io.rate_hz, 100.0);
  EXPECT_NEAR(c.control.curve().zero_force_slip(), 0.03, 0.001);
}

TEST_F(ConfigTest, StackConfigSetReachesEveryProcessThatDeclaresIt) {
  const auto c =
      tp::sil::StackConfig::load(deploy_files(), {"vehicle.mass_kg=170", "guidance.rate_hz=10"});
  EXPECT_EQ(c.plant.plant.vehicle.mass_kg, 170.0);
  EXPECT_EQ(c.control.vehicle.mass_kg, 170.0);
  EXPECT_EQ(c.fusion.vehicle.mass_kg, 170.0);
  EXPECT_EQ(c.guidance.rate_hz, 10.0);
}

TEST_F(ConfigTest, StackConfigSetThatNoProcessDeclaresNamesIt) {
  const auto why =
      error_of([&] { tp::sil::StackConfig::load(deploy_files(), {"control.no_such_gain=1"}); });
  EXPECT_TRUE(contains(why, "control.no_such_gain")) << why;
  EXPECT_TRUE(contains(why, "unknown parameter")) << why;
}

TEST_F(ConfigTest, StackConfigSetWithABadValueIsRejected) {
  const auto why =
      error_of([&] { tp::sil::StackConfig::load(deploy_files(), {"control.rate_hz=1000"}); });
  EXPECT_TRUE(contains(why, "control.rate_hz")) << why;
}
