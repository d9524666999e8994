// tp::guidance — a mission: the way-point path an operator uploads, and its YAML file format.
//
// Hong et al., "A path tracking control algorithm for underwater mining vehicles", Section 3:
// way points (x_i, y_i) joined by straight lines form the desired path, and each carries the
// desired speed v_i (Fig. 2). The LOS distance is K*L (K the LOS constant, L the vehicle length).
//
// Mission file format (YAML; every key not listed here is an error):
//
//   id: lane_change_0p1          # 1..63 printable characters, no spaces
//   description: "..."           # free text (optional)
//   law: tangent_los             # or paper_los (optional, default tangent_los)
//   los_k: 1.0                   # K [-] (required)
//   vehicle_length_m: 0.9        # L [m] (required); K*L is the look-ahead
//   accept_radius_m: 0.05        # optional, default 0.05: done within this of the last point
//   link_loss: {policy: stop, timeout_s: 5}   # optional; policy stop|continue, default stop/5 s
//   start: {x_m: 0.5, y_m: 1.0, yaw_rad: 0.0} # optional start pose, used by the simulator
//   waypoints:                   # world frame [x_m, y_m, speed_m_s], at least two
//     - [0.5, 1.0, 0.1]
//     - [2.5, 1.0, 0.1]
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

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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

  /// The LOS distance K*L [m] (Delta of the tangent law).
  double lookahead_m() const { return los_k * vehicle_length_m; }
};

using LinkLossPolicy = Mission::LinkLossPolicy;

/// Longest accepted mission id (fits a bounded 64-byte string with its terminator).
constexpr std::size_t kMaxMissionIdLength = 63;

/// Throws MissionError naming the first problem: bad id, fewer than two way points, NaN/inf,
/// zero-length segment, negative speed, zero speed on a way point other than the last, K*L <= 0,
/// negative accept radius, non-positive link-loss timeout, non-finite start pose.
void validate_mission(const Mission& m);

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
