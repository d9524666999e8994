// tp-station: upload and run missions, send commands, monitor the vehicle.
#include <CLI/CLI.hpp>

#include <iostream>

#include "bus/service.hpp"
#include "guidance/mission.hpp"
#include "station/station.hpp"

int main(int argc, char** argv) {
  tp::station::StationParams params;
  tp::params::Registry reg;
  params.declare(reg);
  std::string mission_file, out_dir, command;
  bool resume_after_link_loss = false;
  CLI::App* run = nullptr;
  CLI::App* upload = nullptr;
  CLI::App* cmd = nullptr;
  CLI::App* monitor = nullptr;
  tp::bus::ServiceSpec spec{
      "station", "trackpilot operator station", [&] { params.validate(); },
      [&](CLI::App& app) {
        run = app.add_subcommand("run", "upload, arm, start and follow a mission to its end");
        run->add_option("mission", mission_file, "mission file (YAML)")
            ->required()
            ->check(CLI::ExistingFile);
        run->add_option("--out", out_dir, "folder for summary.json, trajectory.csv and plots");
        run->add_flag("--resume-after-link-loss", resume_after_link_loss,
                      "resume the mission when the vehicle paused it for link loss and the link "
                      "is back (as station.auto_resume=true)");
        upload = app.add_subcommand("upload", "upload a mission");
        upload->add_option("mission", mission_file, "mission file (YAML)")
            ->required()
            ->check(CLI::ExistingFile);
        cmd = app.add_subcommand("command", "send one mission command");
        cmd->add_option("name", command, "arm|disarm|start|pause|resume|abort")
            ->required()
            ->check(CLI::IsMember({"arm", "disarm", "start", "pause", "resume", "abort"}));
        monitor = app.add_subcommand("monitor", "print vehicle state until Ctrl-C");
        app.require_subcommand(0, 1);
        for (auto* sc : {run, upload, cmd, monitor}) sc->fallthrough();
      }};
  tp::guidance::Mission mission;
  int rc = 0;
  const int svc = tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    if (!mission_file.empty()) {
      try {
        mission = tp::guidance::load_mission_file(mission_file);
      } catch (const std::exception& e) {
        std::cerr << "station: mission rejected before upload: " << e.what() << "\n";
        rc = 2;
        return;
      }
    }
    if (resume_after_link_loss) params.auto_resume = true;
    tp::station::Station station(ctx, params);
    if (run && run->parsed()) {
      rc = station.run_mission(mission, out_dir);
    } else if (upload && upload->parsed()) {
      rc = station.upload(mission);
    } else if (cmd && cmd->parsed()) {
      rc = station.command(command);
    } else {
      rc = station.monitor();
    }
  });
  return svc != 0 ? svc : rc;
}
