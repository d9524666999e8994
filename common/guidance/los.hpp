// tp::guidance — Line-of-Sight guidance over a whole way-point path.
//
// Hong et al., "A path tracking control algorithm for underwater mining vehicles", Eq. 7-11:
// the nearest point (x_d, y_d) on the active segment (Eq. 7-9), the desired speed interpolated
// along it (Eq. 10), and the desired heading by Line of Sight (Eq. 11):
//   psi_d = atan2(y_LOS - y, x_LOS - x),  (x_LOS, y_LOS) the path point K*L ahead of (x_d, y_d).
// The desired heading rate for Eq. 22-25 is "numerical differentiation followed by a low pass
// filtering of psi_d" (Section 3).
//
// Eq. 11 aims from the vehicle at a point on the path, so on a curve of radius R a vehicle that
// tracks psi_d perfectly settles on a circle of about R cos(theta), theta = K*L / R: it cuts
// corners (DESIGN.md, "Notes on the paper"). trackpilot's default law is therefore the path-
// tangent LOS of Fossen (Handbook of Marine Craft Hydrodynamics and Motion Control, 2011, Sec.
// 10.3.2) with the integral term of Borhaug, Pavlov and Pettersen (ILOS, IEEE CDC 2008):
//   psi_d = chi_t(s) - atan((e + sigma y_int) / Delta),   Delta = K*L,
//   dy_int/dt = U Delta e / ((e + sigma y_int)^2 + Delta^2),
// chi_t the path tangent at the nearest point (rounded across each way point so psi_d does not
// jump), e the cross-track error (left of the path positive), U the desired speed. Both laws are
// kept; the mission (or a parameter override) picks one.
//
// Corners of the tangent law (corner_model). By default ("fillet") the path the law follows is
// the polyline with a circular arc tangent to both segments at each way point (Path::
// project_filleted): chi_t and e are the filleted path's, and the heading-rate reference is the
// path's own turning, U kappa, fed forward from the arc's known curvature, plus the filtered
// rate of the LOS correction alone. The paper's differentiated, low-passed psi_d lags a curve by
// the filter's time constant; the feed-forward does not. "blend" keeps the earlier form: the
// tangent turns linearly across the way point, e is the segment's and the rate is the filtered
// difference quotient of psi_d (what the los_kinematic baseline uses, as a plain Fossen LOS).
// Measured in sim/bench (tp-tune, 5 manoeuvres x 4 scenarios): at the same gains the fillet
// lowers the objective from 0.379 to 0.313 m.
#pragma once

#include <cstddef>
#include <string>

#include "guidance/mission.hpp"
#include "guidance/path.hpp"
#include "params/params.hpp"

namespace tp::guidance {

struct GuidanceParams {
  /// "mission" follows the mission's law; "paper_los" / "tangent_los" override it.
  std::string law = "mission";
  /// Speed floor while the mission runs [m/s], so a path ending at speed 0 is still finished.
  double min_speed_m_s = 0.02;
  /// Time constant of the low-pass on d(psi_d)/dt [s]; 0 gives the raw difference quotient.
  double heading_rate_filter_tau_s = 1.0;
  /// Bound on the differentiated heading before filtering [rad/s]; a jump in psi_d (e.g. the
  /// paper law switching segment) then cannot kick the feed-forward of Eq. 22-25.
  double max_heading_rate_rad_s = 0.5;
  /// sigma of ILOS [-] (tangent law only); 0 disables the integral term.
  double ilos_gain = 0.59;  // tp-tune's value (sim/bench/tuned/trackpilot.sets)
  /// Anti-windup: |sigma y_int| is held within this [m].
  double ilos_max_offset_m = 0.3;
  /// Length over which the tangent turns across an interior way point [m] (tangent law).
  double tangent_blend_m = 0.3;
  /// How the tangent law takes a corner (tangent law only):
  ///  "blend":  the tangent turns linearly with s across the way point, the cross-track error is
  ///            the segment's and the heading rate the filtered difference quotient of psi_d;
  ///  "fillet": the path is the polyline with a circular arc at each corner (Path::
  ///            project_filleted); chi_t and the cross-track error are the filleted path's, and the
  ///            heading rate is U kappa(s + U t_p) cos(psi - chi_t), the arc's curvature previewed
  ///            t_p ahead at the speed the vehicle makes along the path (none while it faces away
  ///            from it), bounded by max_heading_rate_rad_s, plus the filtered rate of the LOS
  ///            correction term only.
  std::string corner_model = "fillet";
  /// t_p of the curvature feed-forward [s] ("fillet"): the yaw-rate reference leads the path by
  /// this much, for the lag of the heading loop.
  double curvature_preview_s = 0.1;
  /// Corners whose fillet would be tighter than this [m] keep the linear blend ("fillet"): see
  /// Path::project_filleted (hairpins).
  double min_fillet_radius_m = 0.1;

  void declare(tp::params::Registry& r, const std::string& prefix = "guidance.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;
};

/// What the controller follows. Headings in the world frame, counter-clockwise from +x.
struct Reference {
  double speed_m_s = 0;           ///< v_d (Eq. 10), >= 0
  double heading_rad = 0;         ///< psi_d, (-pi, pi]
  double heading_rate_rad_s = 0;  ///< desired yaw rate (corner_model: how it is formed)
};

/// Where the vehicle is relative to the path, for the operator and for logging.
struct Status {
  std::size_t segment = 0;   ///< active segment n (way point n to n+1)
  double u = 0;              ///< Eq. 7 on the active segment, unclamped
  Point2 nearest;            ///< (x_d, y_d), Eq. 8-9 with u clamped (extended on the end segments)
  Point2 los;                ///< the point K*L ahead along the path
  double cross_track_m = 0;  ///< signed distance from the active segment, left positive
  double along_track_m = 0;  ///< s of the nearest point [m]
  double progress = 0;       ///< along_track / path length, in [0, 1]
  double remaining_m = 0;    ///< path length - along_track, >= 0
  double heading_error_rad = 0;  ///< psi_d - yaw, wrapped to (-pi, pi]
  bool complete = false;
};

struct GuidanceOutput {
  Reference reference;
  Status status;
};

class LosGuidance {
 public:
  /// Validates both (throws MissionError / tp::params::ParamError).
  LosGuidance(const Mission& mission, const GuidanceParams& params);

  /// One guidance step for the vehicle at (x_m, y_m) with yaw yaw_rad in the world frame;
  /// dt_s [s] since the previous update (> 0). Throws std::invalid_argument on non-finite input
  /// or dt_s <= 0. Once complete the reference speed is 0 and the heading is held.
  GuidanceOutput update(double x_m, double y_m, double yaw_rad, double dt_s);

  /// The status update() would report at this pose, without changing any state (no segment
  /// switch, no filter or integral update); the reference is at rest.
  GuidanceOutput peek(double x_m, double y_m, double yaw_rad) const;

  /// Forgets the previous psi_d (the next heading rate is 0), e.g. after a pause.
  void reset_rate_filter();

  Law law() const { return law_; }
  const Path& path() const { return path_; }
  const Mission& mission() const { return mission_; }
  bool complete() const { return state_.complete; }
  double ilos_integral() const { return state_.y_int; }

 private:
  struct State {
    std::size_t segment = 0;
    bool have_prev = false;
    double prev_psi_rad = 0;  // psi_d, or with "fillet" the LOS correction term
    double rate_rad_s = 0;
    double y_int = 0;
    bool complete = false;
    double held_heading_rad = 0;
  };
  GuidanceOutput compute(double x_m, double y_m, double yaw_rad, double dt_s, State& st) const;

  Mission mission_;
  GuidanceParams params_;
  Path path_;
  Law law_;
  bool fillet_;
  State state_;
};

}  // namespace tp::guidance
