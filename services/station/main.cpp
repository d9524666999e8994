// tp-station: upload and run missions, send commands, monitor the vehicle.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

#include "bus/service.hpp"
#include "guidance/mission.hpp"
#include "station/station.hpp"
#include "station/web.hpp"

int main(int argc, char** argv) {
  tp::station::StationParams params;
  tp::params::Registry reg;
  params.declare(reg);
  tp::station::WebParams web_params;
  web_params.declare(reg);
  std::string web_bind = "127.0.0.1";
  int web_port = 8080, run_web_port = -1;
  std::string mission_file, out_dir, command;
  bool resume_after_link_loss = false;
  bool force = false;
  bool allow_link_loss_continue = false;
  CLI::App* validate = nullptr;
  CLI::App* run = nullptr;
  CLI::App* upload = nullptr;
  CLI::App* cmd = nullptr;
  CLI::App* monitor = nullptr;
  CLI::App* serve = nullptr;
  tp::bus::ServiceSpec spec{
      "station", "trackpilot operator station",
      [&] {
        // The operator's explicit permission, as mission.allow_link_loss_continue=true.
        if (allow_link_loss_continue) params.feasibility.limits.allow_link_loss_continue = true;
        params.validate();
        web_params.validate();
      },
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
        run->add_option("--web", run_web_port, "also serve the web page on this port (0: any)")
            ->check(CLI::Range(0, 65535));
        tp::station::add_web_options(*run, web_params);
        serve = app.add_subcommand("serve", "serve the web page (map, status, health, commands)");
        serve->add_option("--port", web_port, "TCP port (0: any free port, printed)")
            ->check(CLI::Range(0, 65535));
        serve->add_option("--bind", web_bind, "address to listen on (default 127.0.0.1)");
        tp::station::add_web_options(*serve, web_params);
        serve->add_option("--mission", mission_file, "mission file the page shows and uploads")
            ->check(CLI::ExistingFile);
        validate = app.add_subcommand("validate",
                                      "check a mission (YAML or CSV) before upload: "
                                      "every finding with its way point; exit 1 on errors");
        validate->add_option("mission", mission_file, "mission file (YAML or CSV)")
            ->required()
            ->check(CLI::ExistingFile);
        validate->fallthrough();
        for (auto* sc : {run, upload, serve})
          sc->add_flag("--force", force,
                       "send a mission with feasibility errors anyway (never one outside the "
                       "mission limits)");
        for (auto* sc : {run, upload, serve, validate})
          sc->add_flag("--allow-link-loss-continue", allow_link_loss_continue,
                       "accept a mission whose link-loss policy is 'continue' (the vehicle drives "
                       "on without an operator; the vehicle must allow it too)");
        app.require_subcommand(0, 1);
        for (auto* sc : {run, upload, cmd, monitor, serve}) sc->fallthrough();
      },
      // validate needs no bus: it ends after the parameters, before a participant.
      [&]() -> std::optional<int> {
        if (!validate || !validate->parsed()) return std::nullopt;
        return tp::station::validate_mission_file(mission_file, params, std::cout);
      }};
  tp::guidance::Mission mission;
  int rc = 0;
  const int svc = tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    // The page's upload button sends the --mission file: it is checked like upload's.
    if ((run && run->parsed()) || (upload && upload->parsed()) ||
        (serve && serve->parsed() && !mission_file.empty())) {
      rc = tp::station::check_before_upload(mission_file, params, force);
      if (rc != 0) return;
    }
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
    if (serve && serve->parsed()) {
      tp::station::WebServer web(ctx, params, web_params);
      if (!mission_file.empty()) web.set_mission_file(mission);
      rc = web.serve(web_bind, web_port);
      return;
    }
    tp::station::Station station(ctx, params);
    if (run && run->parsed() && run_web_port >= 0) {
      tp::station::WebServer web(ctx, params, web_params);
      web.set_mission_file(mission);
      try {
        const int port = web.start(web_bind, run_web_port);
        std::cerr << "station: serving http://" << web_bind << ":" << port << "/" << std::endl;
      } catch (const std::exception& e) {
        std::cerr << "station: web: " << e.what() << "\n";
        rc = 1;
        return;
      }
      rc = station.run_mission(mission, out_dir);
    } else if (run && run->parsed()) {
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
