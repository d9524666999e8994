// tp::bench — what the comparison and tuning tools run over: the paper's manoeuvres, the
// robustness variants of the plant and sensors, and the parameter set a tuning run writes.
#pragma once

#include <string>
#include <vector>

#include "guidance/mission.hpp"
#include "sim/sil/sil_runner.hpp"

namespace tp::bench {

/// Every *.yaml mission file in `dir` except the open-loop schedules (open_loop_*), sorted.
std::vector<std::string> paper_mission_files(const std::string& dir);

struct MissionSet {
  std::vector<tp::guidance::Mission> missions;
  std::vector<std::string> notes;  ///< why a file was left out
};

/// Loads the files; a mission whose way points equal an earlier one's is left out with a note
/// (circle_r1_0p1_paper differs from circle_r1_0p1 only in its law, and every contender sets
/// its own law). Throws tp::guidance::MissionError on a bad file.
MissionSet load_missions(const std::vector<std::string>& files);

/// A change of the plant or its sensors that the controllers do not know about.
struct Variant {
  std::string name;               ///< short, for tables ("soil c -50%")
  std::vector<std::string> sets;  ///< plant/sensor overrides, "name=value"
  std::string doc;
};

/// The nominal case (no sets) followed by the robustness variants, relative to `nominal`:
/// soil cohesion, shear modulus K and motion resistance each at 0.5x and 1.5x (the plant's only:
/// the controllers keep their slip curves), a hose pull of 50, 100 and 150 N whose direction
/// sways +-90 deg about +y with a 40 s period, sensor noise x3 (gyro noise and bias walk, fix
/// position and yaw noise), and fix dropouts (half the fixes lost, plus a 15 s gap from t = 20 s).
std::vector<Variant> standard_variants(const tp::sil::StackConfig& nominal);

/// A parameter set written by tp-tune: "name=value" lines ('#' comments), plus an optional
/// "los_k=K" line for the LOS constant (not a process parameter: it belongs to the mission) and
/// an optional "law=NAME" line naming the controller it is for (default trackpilot).
struct TunedSet {
  std::string law = "trackpilot";
  std::vector<std::string> sets;
  double los_k = 0.0;  ///< 0: keep the missions' own
};

/// Throws std::runtime_error when the file cannot be read or a line is not name=value.
TunedSet read_tuned_set(const std::string& path);

}  // namespace tp::bench
