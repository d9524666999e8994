#include "control/control_presets.hpp"

#include "params/params.hpp"

namespace tp::control {
namespace {

const std::vector<ControlPreset>& all_presets() {
  static const std::vector<ControlPreset> presets = [] {
    std::vector<ControlPreset> v;
    ControlPreset sim;
    sim.name = "paper_sim";
    sim.gains = {20.0, 3.0, 0.1, 0.05, 0.02};  // k_vP, k_vI, k_psiD, k_psiP, k_psi
    sim.model_inertia_kg_m2 = 5988.0;
    sim.los_k = 1.5;
    sim.doc =
        "Hong et al. Table 2 (TRACSIM simulations); I = 5988 kg m^2 from Table 1; "
        "Table 2's 'k_v 0.02' is the k_psi of Eq. 24-25";
    v.push_back(sim);

    ControlPreset exp;
    exp.name = "paper_exp";
    exp.gains = {60.0, 0.2, 0.1, 0.5, 0.1};  // k_sigma1, k_sigma2, k_delta1, k_delta2, k_psi
    exp.model_inertia_kg_m2 = 5988.0;
    exp.los_k = 1.0;
    exp.doc =
        "Hong et al. Table 3 (scale-vehicle experiments); I = 5988 kg m^2 assumed "
        "(Table 1; Table 3 does not say)";
    v.push_back(exp);

    ControlPreset start;
    start.name = "trackpilot_start";
    start.gains = {20.0, 50.0, 10.0, 50.0, 3.0};
    start.model_inertia_kg_m2 = 19.1;
    start.los_k = 1.0;
    start.doc =
        "trackpilot's analytical starting point for the physical I = 19.1 kg m^2: heading error "
        "decays at ~0.9 1/s at 0.1 m/s on the linearised slip-curve model (control_presets.hpp); "
        "where tp-tune started";
    v.push_back(start);

    ControlPreset tp;
    tp.name = "trackpilot";
    tp.gains = ControlGains{};  // the struct defaults are this preset
    tp.model_inertia_kg_m2 = 19.1;
    tp.los_k = 0.25;
    tp.doc =
        "trackpilot default: the gains tp-tune found from trackpilot_start over the paper's "
        "manoeuvres and robustness scenarios (sim/bench/tuned/trackpilot.sets, with K = 0.25); "
        "heading error decays at ~1.8 1/s at 0.1 m/s (control_presets.hpp)";
    v.push_back(tp);
    return v;
  }();
  return presets;
}

}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& p : all_presets()) names.push_back(p.name);
  return names;
}

const ControlPreset& find_preset(const std::string& name) {
  for (const auto& p : all_presets()) {
    if (p.name == name) return p;
  }
  std::string known;
  for (const auto& p : all_presets()) known += (known.empty() ? "" : ", ") + p.name;
  throw tp::params::ParamError("control preset '" + name + "' is unknown; known presets: " + known);
}

const ControlPreset& apply_preset(const std::string& name, ControllerParams& params) {
  const ControlPreset& p = find_preset(name);
  params.gains = p.gains;
  params.model_inertia_kg_m2 = p.model_inertia_kg_m2;
  return p;
}

}  // namespace tp::control
