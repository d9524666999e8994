// tp::guidance — a mission: the way-point path an operator uploads, and its YAML file format.
//
// Hong et al., "A path tracking control algorithm for underwater mining vehicles", Section 3:
// way points (x_i, y_i) joined by straight lines form the desired path, and each carries the
// desired speed v_i (Fig. 2). The LOS distance is K*L (K the LOS constant, L the vehicle length).
//
// Mission file format (YAML; every key not listed here is an error):
//
//   id: lane_change_0p1          # 1..63 printable characters, no spaces
//   description: "..."           # free text, UTF-8 (optional)
//   law: tangent_los             # or paper_los (optional, default tangent_los)
//   los_k: 1.0                   # K [-] (required)
//   vehicle_length_m: 0.9        # L [m] (required); K*L is the look-ahead
//   accept_radius_m: 0.05        # optional, default 0.05: done within this of the last point
//   link_loss: {policy: stop, timeout_s: 5}   # optional; policy stop|continue, default stop/5 s
//                                # (continue only where MissionLimits allows it)
//   start: {x_m: 0.5, y_m: 1.0, yaw_rad: 0.0} # optional start pose, used by the simulator
//   waypoints:                   # world frame [x_m, y_m, speed_m_s], 2..10,000
//     - [0.5, 1.0, 0.1]
//     - [2.5, 1.0, 0.1]
//
// Both readers stop at kMaxMissionWaypoints (the Mission topic's bound) with an error naming the
// count; everything else about what may be flown is MissionLimits' (validate_mission below).
//
// CSV mission files (*.csv): one way point per line, `x_m,y_m[,speed_m_s]`, an optional first
// line naming the columns (x or x_m, y or y_m, speed or speed_m_s), blank lines and '#' comments
// (whole lines or after the values) skipped. Every row has the header's column count (or the
// first row's). Without a speed column every way point gets the default speed (0.1 m/s, the
// paper's). The other mission fields take their defaults; the id is the file name without its
// extension (characters other than [A-Za-z0-9_.-] become '_'). Errors give file:line.
//
// World frame: x along the bed's 6.0 m length, y across its 3.7 m width, origin at a bed corner,
// yaw counter-clockwise from +x in (-pi, pi].
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "guidance/region.hpp"
#include "params/params.hpp"

namespace tp::guidance {

/// A mission that cannot be flown; the message names the offending way point or key.
struct MissionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One way point in the world frame, with the desired speed on arrival there (Eq. 10's v_n).
struct Waypoint {
  double x_m = 0;
  double y_m = 0;
  double speed_m_s = 0;
};

/// Which desired-heading law the guidance uses.
enum class Law {
  PaperLos,    ///< Eq. 11 as published: aim from the vehicle at the path point K*L ahead.
  TangentLos,  ///< Fossen's LOS/ILOS: path tangent minus atan(cross-track / (K*L)).
};

/// A pose in the world frame [m, m, rad].
struct Pose2 {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
};

struct Mission {
  /// What the vehicle does when it has heard nothing from the operator for the timeout.
  enum class LinkLossPolicy {
    Stop,      ///< pause the mission (speed 0); the operator resumes when the link is back
    Continue,  ///< keep following the path; the mission stops by itself at its end
  };

  std::string id;
  std::string description;
  std::vector<Waypoint> waypoints;
  double los_k = 1.0;             ///< K [-], Table 3 "LOS"
  double vehicle_length_m = 0.9;  ///< L [m], Table 1
  Law law = Law::TangentLos;
  double accept_radius_m = 0.05;  ///< complete within this distance of the last way point [m]
  LinkLossPolicy link_loss = LinkLossPolicy::Stop;
  double link_loss_timeout_s = 5.0;
  std::optional<Pose2> start;  ///< where a simulator places the vehicle; not used by guidance
  /// What the station accepts as a good run of this mission (YAML `tolerance:`): a run that
  /// reaches the end with a larger max cross-track or navigation error (against truth, in
  /// simulation) is "degraded". Unset: the station's station.degraded_* limits. Station-side
  /// only: not carried on the Mission topic.
  struct Tolerance {
    std::optional<double> cross_track_m;  ///< (0, 100] m
    std::optional<double> nav_error_m;    ///< (0, 100] m
  } tolerance;

  /// The LOS distance K*L [m] (Delta of the tangent law).
  double lookahead_m() const { return los_k * vehicle_length_m; }
};

using LinkLossPolicy = Mission::LinkLossPolicy;

/// Longest accepted mission id (fits a bounded 64-byte string with its terminator).
constexpr std::size_t kMaxMissionIdLength = 63;

/// Most way points any mission may have: the Mission topic's sequence bound (idl/mission.idl).
/// The YAML and CSV readers stop here; MissionLimits::max_waypoints may set a lower limit.
constexpr std::size_t kMaxMissionWaypoints = 10000;

/// What an operator may ask of the vehicle, checked the same way by the station (upload,
/// validate, run) and by guidance when a Mission arrives. Defaults are the paper's test bed.
struct MissionLimits {
  int max_waypoints = static_cast<int>(kMaxMissionWaypoints);  ///< [-] 2..kMaxMissionWaypoints
  /// Way points and the start pose must lie inside it (edges included).
  OperatingRegion region;
  /// [m/s] no way point faster. The station lowers it to the tracks' top speed
  /// r w_max (1 - i_0) (feasibility.hpp, effective_limits); 0.5 m/s is r w_max of Table 1's
  /// vehicle (r 0.05 m, w_max 10 rad/s) without slip.
  double max_speed_m_s = 0.5;
  /// [m] K*L at least this: below it the LOS law (Eq. 11) steers on position noise.
  double min_lookahead_m = 0.05;
  /// [m] K*L at most this: beyond it the correction atan(e / (K L)) vanishes.
  double max_lookahead_m = 10.0;
  /// [s] the mission's link-loss timeout must lie in [min, max].
  double min_link_loss_timeout_s = 0.5;
  double max_link_loss_timeout_s = 60.0;
  /// Link-loss policy "continue" (drive on without an operator) only when this is set by the
  /// operator (tp-station --allow-link-loss-continue, and the vehicle's own parameter).
  bool allow_link_loss_continue = false;

  /// Declares the limits under `prefix` and the region under `region_prefix` (an empty
  /// region_prefix leaves the region to the caller, e.g. when another part declares it).
  void declare(tp::params::Registry& r, const std::string& prefix = "mission.",
               const std::string& region_prefix = "region.");
  /// Throws tp::params::ParamError on a contradiction (min above max, a bad region).
  void validate() const;
};

/// One reason a mission cannot be flown.
struct MissionProblem {
  int waypoint = -1;   ///< way point index, -1 for the whole mission
  std::string check;   ///< mission, geometry, speed, region, los, link_loss
  std::string reason;  ///< for the operator, with the numbers and the limit
};

/// Every problem of the mission's form (what any consumer needs: id, at least two and at most
/// kMaxMissionWaypoints way points, finite values, no zero-length segment, speeds >= 0 and
/// > 0 before the last, K > 0 and L > 0, accept radius >= 0, link-loss timeout > 0, finite
/// start pose): id and way-point count first, then each way point's first problem in order,
/// then the other mission-level ones.
std::vector<MissionProblem> mission_problems(const Mission& m);
/// The form above and the limits: way point count, way points and start pose inside the region,
/// speed <= max_speed_m_s, K*L within [min_lookahead_m, max_lookahead_m], link-loss timeout
/// within its range, policy continue only when allowed. check_feasibility reports the same.
std::vector<MissionProblem> mission_problems(const Mission& m, const MissionLimits& limits);

/// Throws MissionError naming the first problem of mission_problems(m) ("mission 'id': waypoint
/// 3: ..."). The form only: readers, Path and LOS use it; operator missions need the limits.
void validate_mission(const Mission& m);
/// Throws MissionError naming the first problem of mission_problems(m, limits).
void validate_mission(const Mission& m, const MissionLimits& limits);

/// Parses the YAML text above and validates it. `source_name` (a file name, "upload", ...)
/// starts every error message. Throws MissionError.
Mission parse_mission_yaml(const std::string& text, const std::string& source_name);

/// Reads and parses a mission file, YAML or (by its .csv extension) CSV, and validates it.
/// Throws MissionError (also when the file cannot be read).
Mission load_mission_file(const std::string& path);

/// As load_mission_file but without validate_mission: a file that parses is returned as it is,
/// NaN, repeated points and all, so that check_feasibility (feasibility.hpp) can list every
/// problem with its way point. Syntax errors still throw MissionError.
Mission read_mission_file(const std::string& path);

/// Default speed of a CSV mission without a speed column [m/s] (the paper's 0.1 m/s).
constexpr double kCsvDefaultSpeed_m_s = 0.1;

/// Parses CSV text (format above) into a mission with `id` and default fields. `source_name`
/// starts every error message ("name:line: ..."). Validates unless `validate` is false.
/// Throws MissionError.
Mission parse_mission_csv(const std::string& text, const std::string& source_name,
                          const std::string& id, bool validate = true,
                          double default_speed_m_s = kCsvDefaultSpeed_m_s);

/// Writes a mission in the format above; parse_mission_yaml(to_yaml(m)) gives m back.
std::string to_yaml(const Mission& m);

/// "paper_los" / "tangent_los"; parse_law throws MissionError on anything else.
const char* to_string(Law law);
Law parse_law(const std::string& text);

/// Way points on a circular arc, for writing curved missions.
/// Centre (cx_m, cy_m) and radius_m in the world frame; the arc starts at polar angle
/// start_angle_rad (from +x, about the centre) and sweeps sweep_rad (positive counter-clockwise,
/// so the vehicle turns left). Points are spaced evenly, no more than max_step_rad apart, and both
/// ends are included. Throws MissionError on a non-positive radius/step, a zero sweep or
/// non-finite input.
std::vector<Waypoint> arc_waypoints(double cx_m, double cy_m, double radius_m,
                                    double start_angle_rad, double sweep_rad, double max_step_rad,
                                    double speed_m_s);

}  // namespace tp::guidance
