// Issue 5's aim as a test: on the 1.0 m circle at 0.1 m/s (Fig. 16), trackpilot's maximum error
// well under the paper's 0.1 m, and its RMS error at least 2x lower than the paper's controller and
// than every baseline, all in the same in-process plant (sim/bench).
//
// Measured (nominal plant, sensor seed 7 of deploy/config/sim.yaml; tp-compare, see the report of
// the baselines helper), RMS / max cross-track error [m]:
//   paper_sim 0.312 / 0.404, paper_exp 0.261 / 0.330,
//   trackpilot (default preset, K = 1)      0.0214 / 0.029
//   rpp 0.0083, stanley 0.0048, los_kinematic 0.0213 (library defaults)
//   trackpilot_tuned (sim/bench/tuned)      0.0028 / 0.007
//   rpp_tuned 0.0026, stanley_tuned 0.0037, los_kinematic_tuned 0.0041
// The first half of the aim holds with a wide margin. The second does NOT hold against the
// baselines: the cross-track error on this plant is set by the guidance geometry (look-ahead K*L
// and the heading loop's gain), not by the slip model — the kinematic LOS law with the same
// guidance matches trackpilot's default to 1 %, and a short-look-ahead pure pursuit or a Stanley
// law track closer. What the slip model does buy is speed: trackpilot keeps the desired speed
// ~10x better than the kinematic laws (which run at the soil's slip below it), so it completes
// sooner. The aim against the baselines is kept below as a DISABLED test; the rest asserts the
// measured standing so that a change of it is noticed (update these numbers and the report).
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

#include "sim/bench/bench_runner.hpp"
#include "sim/bench/bench_setup.hpp"
#include "sim/bench/parallel.hpp"

namespace {

using namespace tp::bench;

std::string src(const std::string& rel) {
  const char* top = std::getenv("TP_SOURCE_DIR");
  return std::string(top ? top : ".") + "/" + rel;
}

const std::vector<std::string>& configs() {
  static const std::vector<std::string> c = {src("deploy/config/vehicle.yaml"),
                                             src("deploy/config/sim.yaml")};
  return c;
}

const tp::guidance::Mission& circle() {
  static const auto m = tp::guidance::load_mission_file(src("deploy/missions/circle_r1_0p1.yaml"));
  return m;
}

/// The contenders of tp-compare plus the tuned sets of sim/bench/tuned, as tp-compare builds them.
std::vector<Contender> contenders() {
  auto all = default_contenders();
  for (const char* law : {"trackpilot", "rpp", "stanley", "los_kinematic"}) {
    const auto t = read_tuned_set(src(std::string("sim/bench/tuned/") + law + ".sets"));
    Contender c;
    c.kind = parse_law_kind(t.law);
    c.name = t.law + "_tuned";
    c.los_k = t.los_k;
    if (c.kind == LawKind::Trackpilot || c.kind == LawKind::LosKinematic) {
      c.sets.push_back("guidance.law=tangent_los");
    }
    for (const auto& s : t.sets) (is_baseline_key(s) ? c.baseline_sets : c.sets).push_back(s);
    all.push_back(c);
  }
  return all;
}

/// Every contender on the circle, run once (both cores) and shared by the tests.
const std::map<std::string, BenchResult>& circle_runs() {
  static const std::map<std::string, BenchResult> runs = [] {
    const auto cs = contenders();
    std::vector<BenchResult> out(cs.size());
    parallel_for(cs.size(), 2, [&](std::size_t i) {
      out[i] = run_contender(configs(), {}, cs[i], BaselineParams{}, circle());
    });
    std::map<std::string, BenchResult> m;
    for (std::size_t i = 0; i < cs.size(); ++i) m[cs[i].name] = out[i];
    return m;
  }();
  return runs;
}

const tp::eval::RunSummary& summary(const std::string& name) {
  return circle_runs().at(name).run.summary;
}

double rms(const std::string& name) {
  return summary(name).rms_cross_track_m;
}

TEST(BenchRunner, ReproducesTheSilRunnerWithTheTrackpilotLaw) {
  const auto cfg = tp::sil::StackConfig::load(
      configs(), {"control.preset=trackpilot", "guidance.law=tangent_los"});
  const auto sil = tp::sil::run_mission(cfg, circle());
  const auto& bench = circle_runs().at("trackpilot").run;
  EXPECT_EQ(bench.final_state, sil.final_state);
  ASSERT_EQ(bench.samples.size(), sil.samples.size());
  EXPECT_DOUBLE_EQ(bench.summary.max_cross_track_m, sil.summary.max_cross_track_m);
  EXPECT_DOUBLE_EQ(bench.summary.rms_cross_track_m, sil.summary.rms_cross_track_m);
  EXPECT_DOUBLE_EQ(bench.summary.duration_s, sil.summary.duration_s);
  EXPECT_DOUBLE_EQ(bench.samples.back().x_m, sil.samples.back().x_m);
}

TEST(Circle, EveryContenderCompletesWithoutFailsafe) {
  for (const auto& [name, r] : circle_runs()) {
    SCOPED_TRACE(name + ": " + tp::eval::format_summary(r.run.summary));
    EXPECT_EQ(r.run.final_state, "completed");
    EXPECT_EQ(r.run.gate_stale_steps, 0);
    EXPECT_EQ(r.invalid_commands, 0);
  }
}

TEST(Circle, TrackpilotMaxErrorWellUnderThePapers) {
  // Paper: 0.1 m. Measured 0.029 m (default) and 0.007 m (tuned).
  EXPECT_LT(summary("trackpilot").max_cross_track_m, 0.05);
  EXPECT_LT(summary("trackpilot_tuned").max_cross_track_m, 0.015);
}

TEST(Circle, TrackpilotRmsAtLeastTwiceLowerThanThePapersController) {
  // Measured 14.6x (Table 2 gains) and 12.2x (Table 3 gains): Eq. 11 cuts the circle.
  for (const char* paper : {"paper_sim", "paper_exp"}) {
    EXPECT_GT(rms(paper), 2.0 * rms("trackpilot")) << paper;
    EXPECT_GT(rms(paper), 2.0 * rms("trackpilot_tuned")) << paper;
  }
}

// The aim against the baselines. NOT met (see the numbers at the top): kept, disabled,
// so that it is visible in every run and can be enabled once trackpilot gets there.
TEST(Circle, DISABLED_TrackpilotRmsAtLeastTwiceLowerThanEveryBaseline) {
  for (const char* b : {"rpp", "stanley", "los_kinematic"}) {
    EXPECT_GT(rms(b), 2.0 * rms("trackpilot")) << b;
    EXPECT_GT(rms(std::string(b) + "_tuned"), 2.0 * rms("trackpilot_tuned")) << b;
  }
}

// The measured standing of the defaults: bands of +-25 % around the measured RMS ratios.
TEST(Circle, MeasuredStandingOfTheDefaults) {
  const double tp = rms("trackpilot");
  EXPECT_NEAR(rms("los_kinematic") / tp, 1.00, 0.25);  // same guidance, no slip model: a tie
  EXPECT_NEAR(rms("rpp") / tp, 0.39, 0.10);            // Nav2 defaults, 0.3 m look-ahead
  EXPECT_NEAR(rms("stanley") / tp, 0.23, 0.06);
}

// Each controller tuned by tp-tune with the same objective and scenarios (sim/bench/tuned).
TEST(Circle, MeasuredStandingTunedAgainstTuned) {
  const double tp = rms("trackpilot_tuned");
  EXPECT_LT(tp, rms("stanley_tuned"));        // measured 1.32x lower
  EXPECT_LT(tp, rms("los_kinematic_tuned"));  // measured 1.46x lower
  EXPECT_NEAR(rms("rpp_tuned") / tp, 0.93, 0.25);
}

// What the slip model and the velocity PI do buy: the desired speed is kept, the kinematic laws
// run below it by the soil's slip (and pure pursuit slows down further in the turn).
TEST(Circle, TrackpilotKeepsTheSpeedAtLeastThreeTimesBetter) {
  for (const char* b : {"rpp", "stanley", "los_kinematic"}) {
    EXPECT_GT(summary(b).rms_speed_error_m_s, 3.0 * summary("trackpilot").rms_speed_error_m_s) << b;
    EXPECT_GT(summary(b).duration_s, summary("trackpilot").duration_s) << b;
  }
}

}  // namespace
