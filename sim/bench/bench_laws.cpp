#include "sim/bench/bench_laws.hpp"

#include <filesystem>

#include "control/control_presets.hpp"
#include "control/track_speed_controller.hpp"
#include "guidance/path.hpp"

namespace tp::bench {
namespace {

using tp::baselines::PathTrackingInputs;
using tp::baselines::TrackCommand;

class TrackpilotLaw : public TrackLaw {
 public:
  explicit TrackpilotLaw(const tp::sil::StackConfig& cfg)
      : ctrl_(cfg.control.controller, cfg.control.vehicle, cfg.control.curve()) {}
  TrackCommand update(const PathTrackingInputs& in, double dt_s) override {
    tp::control::ControlInputs c;
    c.v_d_m_s = in.v_d_m_s;
    c.psi_d_rad = in.psi_d_rad;
    c.psi_rate_d_rad_s = in.psi_rate_d_rad_s;
    c.v_m_s = in.v_m_s;
    c.psi_rad = in.psi_rad;
    c.yaw_rate_rad_s = in.yaw_rate_rad_s;
    const auto o = ctrl_.update(c, dt_s);
    TrackCommand t;
    t.left_rad_s = o.left_rad_s;
    t.right_rad_s = o.right_rad_s;
    t.speed_limited = o.saturated;
    t.valid = o.valid;
    t.reason = o.reason;
    return t;
  }
  void reset() override { ctrl_.reset(); }

 private:
  tp::control::TrackSpeedController ctrl_;
};

/// Any baseline class with update(in, dt) and reset().
template <class Law>
class BaselineLaw : public TrackLaw {
 public:
  explicit BaselineLaw(Law law) : law_(std::move(law)) {}
  TrackCommand update(const PathTrackingInputs& in, double dt_s) override {
    return law_.update(in, dt_s);
  }
  void reset() override { law_.reset(); }

 private:
  Law law_;
};

template <class Law>
std::unique_ptr<TrackLaw> wrap(Law law) {
  return std::make_unique<BaselineLaw<Law>>(std::move(law));
}

}  // namespace

void BaselineParams::declare(tp::params::Registry& r) {
  rpp.declare(r, "rpp.");
  stanley.declare(r, "stanley.");
  los_kinematic.declare(r, "los_kinematic.");
}

void BaselineParams::validate() const {
  rpp.validate();
  stanley.validate();
  los_kinematic.validate();
}

BaselineParams BaselineParams::load(const std::vector<std::string>& files,
                                    const std::vector<std::string>& sets,
                                    std::vector<std::string>* rest) {
  BaselineParams b;
  tp::params::Registry r;
  b.declare(r);
  for (const auto& f : files) r.load_yaml_file(f);
  for (const auto& s : sets) {
    if (r.has(s.substr(0, s.find('=')))) {
      r.set_assignment(s);
    } else if (rest) {
      rest->push_back(s);
    }
  }
  b.validate();
  return b;
}

BaselineParams BaselineParams::with(const std::vector<std::string>& sets) const {
  BaselineParams b = *this;
  tp::params::Registry r;
  b.declare(r);
  for (const auto& s : sets) r.set_assignment(s);
  b.validate();
  return b;
}

bool is_baseline_key(const std::string& assignment) {
  BaselineParams b;
  tp::params::Registry r;
  b.declare(r);
  return r.has(assignment.substr(0, assignment.find('=')));
}

const char* to_string(LawKind k) {
  switch (k) {
    case LawKind::Trackpilot:
      return "trackpilot";
    case LawKind::PurePursuit:
      return "rpp";
    case LawKind::Stanley:
      return "stanley";
    case LawKind::LosKinematic:
      return "los_kinematic";
  }
  return "?";
}

LawKind parse_law_kind(const std::string& text) {
  for (LawKind k :
       {LawKind::Trackpilot, LawKind::PurePursuit, LawKind::Stanley, LawKind::LosKinematic}) {
    if (text == to_string(k)) return k;
  }
  throw tp::params::ParamError("law '" + text +
                               "' is unknown; known: trackpilot, rpp, stanley, los_kinematic");
}

std::unique_ptr<TrackLaw> make_law(LawKind kind, const tp::sil::StackConfig& cfg,
                                   const BaselineParams& baselines,
                                   const tp::guidance::Mission& mission) {
  const auto& vehicle = cfg.control.vehicle;
  switch (kind) {
    case LawKind::Trackpilot:
      return std::make_unique<TrackpilotLaw>(cfg);
    case LawKind::PurePursuit:
      return wrap(tp::baselines::RegulatedPurePursuit(baselines.rpp, vehicle,
                                                      tp::guidance::Path(mission.waypoints)));
    case LawKind::Stanley:
      return wrap(tp::baselines::Stanley(baselines.stanley, vehicle,
                                         tp::guidance::Path(mission.waypoints)));
    case LawKind::LosKinematic:
      return wrap(tp::baselines::LosKinematic(baselines.los_kinematic, vehicle));
  }
  throw tp::params::ParamError("unknown law kind");
}

std::vector<std::string> law_stack_sets(LawKind kind) {
  switch (kind) {
    case LawKind::Trackpilot:
      return {"guidance.law=tangent_los"};
    case LawKind::LosKinematic:
      return {"guidance.law=tangent_los", "guidance.corner_model=blend", "guidance.ilos_gain=0"};
    case LawKind::PurePursuit:
    case LawKind::Stanley:
      return {};
  }
  return {};
}

Contender tuned_contender(const TunedSet& tuned, const std::string& file) {
  Contender c;
  c.kind = parse_law_kind(tuned.law);
  c.name = tuned.law + "_tuned";
  c.los_k = tuned.los_k;
  // The page names the file as it stands in the source tree, not one machine's absolute path.
  const auto in_tree = file.rfind("sim/bench/");
  const std::string shown = in_tree != std::string::npos
                                ? file.substr(in_tree)
                                : std::filesystem::path(file).filename().string();
  c.doc = tuned.law + " with the parameters tp-tune found (" + shown + ")";
  c.sets = law_stack_sets(c.kind);
  for (const auto& s : tuned.sets) (is_baseline_key(s) ? c.baseline_sets : c.sets).push_back(s);
  return c;
}

std::vector<Contender> default_contenders() {
  const std::string paper_curve = "control.slip_curve_file=slip_curve_paper.yaml";
  std::vector<Contender> c;
  for (const char* preset : {"paper_sim", "paper_exp"}) {
    const auto& p = tp::control::find_preset(preset);
    c.push_back({preset,
                 LawKind::Trackpilot,
                 {std::string("control.preset=") + preset, paper_curve, "guidance.law=paper_los"},
                 {},
                 p.los_k,
                 p.doc + "; Eq. 11 LOS, linear slip curve of Fig. 11"});
  }
  auto own = law_stack_sets(LawKind::Trackpilot);
  own.insert(own.begin(), "control.preset=trackpilot");
  c.push_back({"trackpilot",
               LawKind::Trackpilot,
               own,
               {},
               0.0,
               "trackpilot default: preset trackpilot, tangent LOS with fillet corners, plant slip "
               "curve"});
  c.push_back({"rpp",
               LawKind::PurePursuit,
               {},
               {},
               0.0,
               "Regulated Pure Pursuit (Nav2 style) + kinematic drive, no slip model"});
  c.push_back({"stanley",
               LawKind::Stanley,
               {},
               {},
               0.0,
               "Stanley (heading + atan(k e / v)) + kinematic drive, no slip model"});
  c.push_back({"los_kinematic",
               LawKind::LosKinematic,
               law_stack_sets(LawKind::LosKinematic),
               {},
               0.0,
               "tangent LOS + kinematic track-speed law, no slip or force model"});
  return c;
}

tp::guidance::Mission mission_for(const Contender& contender, const tp::guidance::Mission& m) {
  tp::guidance::Mission out = m;
  if (contender.los_k > 0) out.los_k = contender.los_k;
  return out;
}

}  // namespace tp::bench
