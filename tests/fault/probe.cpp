// tp-fault-probe: what the fault tests observe, written to one file, a line per sample, each
// starting with its kind, CLOCK_MONOTONIC at reception [ns] and the sample's stamp [ns]:
//   T wall stamp x y yaw vx left_rad_s right_rad_s          PlantTruth (what the vehicle did)
//   D wall stamp left right enable                          MotorDrive (what reached the driver)
//   C wall stamp left right active                          TrackSpeedCommand
//   S wall stamp state stop_cause last_command_id accepted  PathStatus (stop_cause: STOP_*)
//   O wall stamp latched stop_cause cmd_left cmd_right      TrackOdometry
//   N wall stamp valid x y since_fix_s                      NavState
//   H wall stamp service state error...                     Health (error: rest of the line)
// Samples of other vehicles are counted, not written (--others-file: their count per topic at
// exit). It runs on the vehicle host (inside its network namespace when there is one).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "bus/mission_convert.hpp"
#include "bus/service.hpp"
#include "bus/topics.hpp"

namespace {

long long steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  tp::params::Registry reg;
  std::string out_file;
  tp::bus::ServiceSpec spec{
      "fault_probe", "records what the fault tests observe", {}, [&](CLI::App& app) {
        app.add_option("--out", out_file, "observation file")->required();
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    std::FILE* f = std::fopen(out_file.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + out_file);
    namespace topic = tp::bus::topic;
    namespace qos = tp::bus::qos;
    auto& b = ctx.bus;
    auto truth = b.reader<tp::msg::PlantTruth>(topic::kPlantTruth, qos::kState);
    auto drive = b.reader<tp::msg::MotorDrive>(topic::kMotorDrive, qos::kCommands);
    auto cmd = b.reader<tp::msg::TrackSpeedCommand>(topic::kTrackSpeedCommand, qos::kCommands);
    auto status = b.reader<tp::msg::PathStatus>(topic::kPathStatus, qos::kState);
    auto odo = b.reader<tp::msg::TrackOdometry>(topic::kTrackOdometry, qos::kSensors);
    auto nav = b.reader<tp::msg::NavState>(topic::kNavState, qos::kState);
    auto health = b.reader<tp::msg::Health>(topic::kHealth, qos::kDiagnostics);
    std::map<std::string, long long> others;
    const std::string me = b.vehicle_id();
    auto mine = [&](const std::string& id, const char* t) {
      if (id == me) return true;
      ++others[t];
      return false;
    };
    std::uint64_t seen = b.notifier().generation();
    while (!ctx.stop.load()) {
      seen = b.notifier().wait(seen, std::chrono::milliseconds(20));
      const long long w = steady_ns();
      bool any = false;
      for (const auto& m : truth->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kPlantTruth)) continue;
        std::fprintf(f, "T %lld %lld %.5f %.5f %.5f %.5f %.6f %.6f\n", w,
                     static_cast<long long>(m.hdr().stamp_ns()), m.pose().x_m(), m.pose().y_m(),
                     m.pose().yaw_rad(), m.vx_m_s(), m.left_rad_s(), m.right_rad_s());
        any = true;
      }
      for (const auto& m : drive->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kMotorDrive)) continue;
        std::fprintf(f, "D %lld %lld %.6f %.6f %d\n", w, static_cast<long long>(m.hdr().stamp_ns()),
                     m.left_rad_s(), m.right_rad_s(), m.enable() ? 1 : 0);
        any = true;
      }
      for (const auto& m : cmd->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kTrackSpeedCommand)) continue;
        std::fprintf(f, "C %lld %lld %.6f %.6f %d\n", w, static_cast<long long>(m.hdr().stamp_ns()),
                     m.left_rad_s(), m.right_rad_s(), m.active() ? 1 : 0);
        any = true;
      }
      for (const auto& m : status->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kPathStatus)) continue;
        std::fprintf(f, "S %lld %lld %s %d %u %d\n", w, static_cast<long long>(m.hdr().stamp_ns()),
                     tp::bus::mission_state_name(m.state()), static_cast<int>(m.stop_cause()),
                     m.last_command_id(), m.last_command_accepted() ? 1 : 0);
        any = true;
      }
      for (const auto& m : odo->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kTrackOdometry)) continue;
        std::fprintf(f, "O %lld %lld %d %d %.6f %.6f\n", w,
                     static_cast<long long>(m.hdr().stamp_ns()), m.latched() ? 1 : 0,
                     static_cast<int>(m.stop_cause()), m.cmd_left_rad_s(), m.cmd_right_rad_s());
        any = true;
      }
      for (const auto& m : nav->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kNavState)) continue;
        std::fprintf(f, "N %lld %lld %d %.5f %.5f %.3f\n", w,
                     static_cast<long long>(m.hdr().stamp_ns()), m.valid() ? 1 : 0, m.pose().x_m(),
                     m.pose().y_m(), m.since_fix_s());
        any = true;
      }
      for (const auto& m : health->take()) {
        if (!mine(m.vehicle_id().to_string(), topic::kHealth)) continue;
        std::fprintf(f, "H %lld %lld %s %s %s\n", w, static_cast<long long>(m.hdr().stamp_ns()),
                     m.service().to_string().c_str(), tp::bus::health_name(m.state()),
                     one_line(m.last_error().to_string()).c_str());
        any = true;
      }
      if (any) std::fflush(f);
    }
    std::fclose(f);
    std::ofstream o(out_file + ".others");
    for (const auto& [t, n] : others) o << t << " " << n << "\n";
  });
}
