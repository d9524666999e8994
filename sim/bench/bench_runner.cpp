#include "sim/bench/bench_runner.hpp"

#include <chrono>

namespace tp::bench {
namespace {

tp::baselines::PathTrackingInputs inputs_of(const tp::guidance::StepOutput& g,
                                            const tp::estimation::NavSolution& nav) {
  tp::baselines::PathTrackingInputs in;
  in.v_d_m_s = g.reference.speed_m_s;
  in.psi_d_rad = g.reference.heading_rad;
  in.psi_rate_d_rad_s = g.reference.heading_rate_rad_s;
  in.along_track_m = g.status.along_track_m;
  in.x_m = nav.estimate.x_m;
  in.y_m = nav.estimate.y_m;
  in.psi_rad = nav.estimate.yaw_rad;
  in.v_m_s = nav.estimate.speed_m_s;
  in.yaw_rate_rad_s = nav.yaw_rate_rad_s;  // as tp-fusion publishes it
  return in;
}

/// `law` as the control process of the in-process stack, counting what it does.
class LawControl : public tp::sil::StackControl {
 public:
  LawControl(TrackLaw& law, BenchResult& res) : law_(law), res_(res) {}
  Command update(const tp::guidance::StepOutput& g, const tp::estimation::NavSolution& nav,
                 double dt_s) override {
    const auto c = law_.update(inputs_of(g, nav), dt_s);
    ++res_.control_steps;
    if (!c.valid) ++res_.invalid_commands;
    if (c.rate_limited || c.speed_limited) ++res_.limited_commands;
    return {c.valid, c.left_rad_s, c.right_rad_s};
  }
  void reset() override { law_.reset(); }

 private:
  TrackLaw& law_;
  BenchResult& res_;
};

}  // namespace

BenchResult run_law(const tp::sil::StackConfig& cfg, const tp::guidance::Mission& mission,
                    TrackLaw& law, const tp::sil::SilOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  BenchResult res;
  LawControl control(law, res);
  res.run = tp::sil::run_stack(cfg, mission, control, opt);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

BenchResult run_contender(const std::vector<std::string>& files,
                          const std::vector<std::string>& sets, const Contender& contender,
                          const BaselineParams& baselines, const tp::guidance::Mission& mission,
                          const tp::sil::SilOptions& opt) {
  std::vector<std::string> all_sets = sets;
  all_sets.insert(all_sets.end(), contender.sets.begin(), contender.sets.end());
  const auto cfg = tp::sil::StackConfig::load(files, all_sets);
  const auto m = mission_for(contender, mission);
  auto law = make_law(
      contender.kind, cfg,
      contender.baseline_sets.empty() ? baselines : baselines.with(contender.baseline_sets), m);
  return run_law(cfg, m, *law, opt);
}

}  // namespace tp::bench
