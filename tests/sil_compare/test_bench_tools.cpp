// The comparison and tuning tools' helpers (sim/bench): thread pool, tables, tuned-set files,
// mission set, robustness variants, baseline parameters, tunables.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "sim/bench/bench_laws.hpp"
#include "sim/bench/bench_setup.hpp"
#include "sim/bench/parallel.hpp"
#include "sim/bench/report.hpp"
#include "sim/bench/tuner.hpp"

namespace {

using namespace tp::bench;

std::string src(const std::string& rel) {
  const char* top = std::getenv("TP_SOURCE_DIR");
  return std::string(top ? top : ".") + "/" + rel;
}

TEST(ParallelFor, RunsEveryJobOnceAndCollects) {
  std::vector<std::atomic<int>> hits(100);
  std::vector<std::size_t> done;
  parallel_for(
      hits.size(), 2, [&](std::size_t i) { ++hits[i]; }, [&](std::size_t i) { done.push_back(i); });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(done.size(), hits.size());
  parallel_for(0, 2, [](std::size_t) { FAIL(); });  // nothing to do
}

TEST(ParallelFor, RethrowsTheFirstError) {
  EXPECT_THROW(parallel_for(10, 2,
                            [](std::size_t i) {
                              if (i == 3) throw std::runtime_error("job 3");
                            }),
               std::runtime_error);
}

TEST(Table, MarkdownAndText) {
  Table t({"a", "b"});
  t.add({"x", "1.0"});
  EXPECT_EQ(t.markdown(), "| a | b |\n| --- | ---: |\n| x | 1.0 |\n");
  EXPECT_EQ(t.text(), "a    b\n------\nx  1.0\n");
  EXPECT_EQ(fixed(0.12345, 3), "0.123");
  EXPECT_EQ(fixed(NAN, 3), "-");
}

TEST(Report, CsvHasOneLinePerRowAndQuotes) {
  Row r;
  r.variant = "soil c -50%";
  r.mission = "m";
  r.contender = "rpp";
  r.error = "bad, value";
  const auto csv = to_csv({r});
  EXPECT_NE(csv.find("soil c -50%,m,rpp,error,"), std::string::npos);
  EXPECT_NE(csv.find("\"bad, value\""), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
}

TEST(TunedSet, ReadsLawLosKAndSets) {
  const std::string path = ::testing::TempDir() + "/tuned.sets";
  std::ofstream(path) << "# comment\nlaw=stanley\nstanley.k_delta_1_s=4  # inline\n\nlos_k=0.6\n";
  const auto t = read_tuned_set(path);
  EXPECT_EQ(t.law, "stanley");
  EXPECT_DOUBLE_EQ(t.los_k, 0.6);
  ASSERT_EQ(t.sets.size(), 1u);
  EXPECT_EQ(t.sets[0], "stanley.k_delta_1_s=4");
  std::ofstream(path) << "no equals sign\n";
  EXPECT_THROW(read_tuned_set(path), std::runtime_error);
  std::ofstream(path) << "los_k=-1\n";
  EXPECT_THROW(read_tuned_set(path), std::runtime_error);
}

TEST(Missions, PaperManoeuvresWithoutOpenLoopAndDuplicates) {
  const auto files = paper_mission_files(src("deploy/missions"));
  for (const auto& f : files) EXPECT_EQ(f.find("open_loop_"), std::string::npos) << f;
  const auto set = load_missions(files);
  std::vector<std::string> ids;
  for (const auto& m : set.missions) ids.push_back(m.id);
  EXPECT_NE(std::find(ids.begin(), ids.end(), "circle_r1_0p1"), ids.end());
  // circle_r1_0p1_paper is the same path with another law: left out, with a note.
  EXPECT_EQ(std::find(ids.begin(), ids.end(), "circle_r1_0p1_paper"), ids.end());
  ASSERT_EQ(set.notes.size(), 1u);
  EXPECT_NE(set.notes[0].find("circle_r1_0p1_paper"), std::string::npos);
}

TEST(Variants, RelativeToTheNominalPlant) {
  const auto cfg = tp::sil::StackConfig::load(
      {src("deploy/config/vehicle.yaml"), src("deploy/config/sim.yaml")});
  const auto v = standard_variants(cfg);
  ASSERT_EQ(v.size(), 12u);
  EXPECT_EQ(v[0].name, "nominal");
  EXPECT_TRUE(v[0].sets.empty());
  EXPECT_EQ(v[1].name, "soil c -50%");
  ASSERT_EQ(v[1].sets.size(), 1u);
  EXPECT_EQ(v[1].sets[0], "soil.cohesion_pa=1280");  // 2560 Pa in vehicle.yaml
  // Every variant's sets are accepted by the stack (names and bounds).
  for (const auto& x : v)
    EXPECT_NO_THROW(tp::sil::StackConfig::load(
        {src("deploy/config/vehicle.yaml"), src("deploy/config/sim.yaml")}, x.sets))
        << x.name;
}

TEST(BaselineParams, LoadSplitsSetsAndWithApplies) {
  std::vector<std::string> rest;
  const auto b = BaselineParams::load({}, {"rpp.min_lookahead_m=0.2", "control.k_psi=1"}, &rest);
  EXPECT_EQ(b.rpp.min_lookahead_m, 0.2);
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest[0], "control.k_psi=1");
  EXPECT_EQ(b.with({"stanley.k_delta_1_s=3"}).stanley.k_delta_1_s, 3.0);
  EXPECT_THROW(b.with({"rpp.max_lookahead_m=0.1"}), tp::params::ParamError);  // below min
  EXPECT_TRUE(is_baseline_key("los_kinematic.k_heading_1_s=2"));
  EXPECT_FALSE(is_baseline_key("control.k_psi=2"));
}

TEST(Laws, NamesRoundTrip) {
  for (auto k :
       {LawKind::Trackpilot, LawKind::PurePursuit, LawKind::Stanley, LawKind::LosKinematic}) {
    EXPECT_EQ(parse_law_kind(to_string(k)), k);
  }
  EXPECT_THROW(parse_law_kind("mpc"), tp::params::ParamError);
  const auto c = default_contenders();
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[0].name, "paper_sim");
  EXPECT_DOUBLE_EQ(c[0].los_k, 1.5);  // Table 2
  EXPECT_DOUBLE_EQ(c[1].los_k, 1.0);  // Table 3
}

TEST(Tunables, DefaultsStartAtTheConfiguredValues) {
  const auto cfg = tp::sil::StackConfig::load(
      {src("deploy/config/vehicle.yaml"), src("deploy/config/sim.yaml")});
  const auto t = make_tunables(LawKind::Trackpilot, cfg, BaselineParams{});
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].name, "control.k_v_p");
  EXPECT_DOUBLE_EQ(t[0].value, 4.2);  // preset trackpilot
  EXPECT_EQ(t[5].name, "los_k");
  EXPECT_THROW(make_tunables(LawKind::Stanley, cfg, BaselineParams{}, {"control.k_psi"}),
               tp::params::ParamError);
}

}  // namespace
