// tp-netns-truth: writes every PlantTruth sample to a file, one line each, so a system test can
// see what the vehicle really did on a host it cannot join itself (a network namespace):
//   steady_ns stamp_ns x_m y_m yaw_rad vx_m_s
// and every Health sample to another (--health): steady_ns stamp_ns service state
// steady_ns is CLOCK_MONOTONIC at reception (the test's clock too); stamp_ns is bus time.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "bus/mission_convert.hpp"
#include "bus/service.hpp"
#include "bus/topics.hpp"

int main(int argc, char** argv) {
  tp::params::Registry reg;
  std::string out_file, health_file;
  tp::bus::ServiceSpec spec{
      "truth_recorder", "records the plant's truth for system tests", {}, [&](CLI::App& app) {
        app.add_option("--out", out_file, "truth file")->required();
        app.add_option("--health", health_file, "health file")->required();
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    std::FILE* f = std::fopen(out_file.c_str(), "w");
    std::FILE* h = std::fopen(health_file.c_str(), "w");
    if (!f || !h) throw std::runtime_error("cannot write " + out_file + " or " + health_file);
    auto truth =
        ctx.bus.reader<tp::msg::PlantTruth>(tp::bus::topic::kPlantTruth, tp::bus::qos::kState);
    auto health =
        ctx.bus.reader<tp::msg::Health>(tp::bus::topic::kHealth, tp::bus::qos::kDiagnostics);
    std::uint64_t seen = ctx.bus.notifier().generation();
    while (!ctx.stop.load()) {
      seen = ctx.bus.notifier().wait(seen, std::chrono::milliseconds(100));
      const auto got = truth->take();
      const long long wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count();
      for (const auto& t : got) {
        if (t.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
        std::fprintf(f, "%lld %lld %.5f %.5f %.5f %.5f\n", wall,
                     static_cast<long long>(t.hdr().stamp_ns()), t.pose().x_m(), t.pose().y_m(),
                     t.pose().yaw_rad(), t.vx_m_s());
      }
      if (!got.empty()) std::fflush(f);
      const auto states = health->take();
      for (const auto& m : states) {
        if (m.vehicle_id().to_string() != ctx.bus.vehicle_id()) continue;
        // A service run without DDS Security on purpose (TP_INSECURE=1) warns all the time and
        // is otherwise fine: "ok" here, so the tests' readiness checks keep their meaning.
        const bool only_insecure =
            m.state() == tp::msg::HEALTH_WARN &&
            m.last_error().to_string().find("WITHOUT DDS Security") != std::string::npos;
        std::fprintf(h, "%lld %lld %s %s\n", wall, static_cast<long long>(m.hdr().stamp_ns()),
                     m.service().to_string().c_str(),
                     only_insecure ? "ok" : tp::bus::health_name(m.state()));
      }
      if (!states.empty()) std::fflush(h);
    }
    std::fclose(f);
    std::fclose(h);
  });
}
