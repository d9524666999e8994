// tp-replay: publishes a recorded run onto the bus with its recorded timing, scaled by --rate.
//
//   tp-replay run.db --domain N [--rate 2.0] [--profile deploy/dds/trackpilot.xml] [--loop]
//             [--topics a,b] [--wait-for topic,...] [--include-commands]
//             [--allow-production-domain]
//
// --domain has no default, and the production domain (0, deploy/hosts) is refused unless
// --allow-production-domain. Command and mission topics (TrackSpeedCommand, MotorDrive,
// MissionCommand, Mission) are not written unless --include-commands; the skipped ones are
// listed.
//
// Exit codes: 0 done (or stopped by SIGINT/SIGTERM), 1 runtime failure, 2 bad options (also a
// missing or refused --domain, a command topic in --topics without --include-commands) or a
// missing or damaged run file, 3 a --wait-for topic found no reader.
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "bus/bus.hpp"
#include "bus/service.hpp"
#include "cli/cli.hpp"
#include "recorder/replay.hpp"
#include "recorder/tool_main.hpp"
#include "recorder/topic_table.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"publishes a recorded trackpilot run onto the bus", "tp-replay"};
  std::string bag_path, topics, wait_for;
  tp::recorder::ReplayOptions opt;
  tp::bus::BusOptions bus_opt;
  bus_opt.name = "replay";
  bool no_check = false;
  bool allow_production = false;
  app.add_option("bag", bag_path, "run file written by tp-record")->required();
  app.add_option("--rate", opt.rate, "recorded seconds per wall second (2.0: twice as fast)");
  app.add_flag("--loop", opt.loop, "start again at the end until stopped");
  app.add_option("--topics", topics, "comma-separated topics to replay (default: all recorded)");
  app.add_option("--wait-for", wait_for,
                 "comma-separated topics: start once each has a matched reader");
  app.add_option("--wait-timeout", opt.wait_timeout_s, "wall seconds to wait for --wait-for");
  app.add_option("--start-delay", opt.start_delay_s,
                 "wall seconds for discovery before the first message (without --wait-for)");
  app.add_flag("--no-check", no_check, "skip the integrity check of the file before replaying");
  app.add_option("--domain", bus_opt.domain_id, "DDS domain id to replay onto (required)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--allow-production-domain", allow_production,
               "allow --domain " + std::to_string(tp::recorder::kProductionDomain) +
                   ", the vehicle's production domain (only with no vehicle on it)");
  app.add_flag("--include-commands", opt.include_commands,
               "also write command and mission topics (TrackSpeedCommand, MotorDrive, "
               "MissionCommand, Mission): a vehicle on the domain would act on them");
  app.add_option("--profile", bus_opt.profile_file, "Fast DDS XML profile file")
      ->check(CLI::ExistingFile);
  app.add_option("--participant-profile", bus_opt.participant_profile,
                 "participant profile name in the XML file");
  tp::bus::add_security_options(app, bus_opt.security, bus_opt.name);
  // --help and --version are 0; every usage error is 2 (CLI11's own codes are 105-109).
  TP_CLI_PARSE(app, argc, argv);
  const std::string refused = tp::recorder::check_replay_domain(
      app.count("--domain") ? std::optional<int>(bus_opt.domain_id) : std::nullopt,
      allow_production);
  if (!refused.empty()) {
    std::cerr << "tp-replay: " << refused << "\n";
    return 2;
  }
  opt.topics = tp::recorder::split_list(topics);
  opt.wait_for = tp::recorder::split_list(wait_for);
  try {
    opt.validate();
  } catch (const std::exception& e) {
    std::cerr << "tp-replay: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<tp::recorder::BagReader> bag;
  try {
    bag = std::make_unique<tp::recorder::BagReader>(bag_path);
    if (!no_check) {
      const auto problems = bag->verify();
      if (!problems.empty()) {
        std::cerr << "tp-replay: bag '" << bag_path << "' is damaged: " << problems.front()
                  << (problems.size() > 1 ? " (and more)" : "") << "\n";
        return 2;
      }
    }
    std::vector<std::pair<std::string, std::string>> recorded;
    for (const auto& t : bag->topics()) recorded.emplace_back(t.name, t.qos_class);
    // Before any participant: a command topic asked for without --include-commands is a usage
    // error, and the operator sees what will not be written.
    const auto sel = tp::recorder::select_replay_topics(recorded, opt.topics, opt.include_commands);
    if (sel.replay.empty() && !sel.skipped.empty()) {
      std::cerr << "tp-replay: nothing to replay: every selected topic commands the vehicle "
                   "(--include-commands writes them)\n";
      return 2;
    }
  } catch (const tp::recorder::BagError& e) {
    std::cerr << "tp-replay: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "tp-replay: " << e.what() << " in " << bag_path << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return tp::recorder::run_tool("tp-replay", [&] {
    std::unique_ptr<tp::bus::Bus> bus_ptr;
    try {
      bus_ptr = std::make_unique<tp::bus::Bus>(bus_opt);
    } catch (const tp::bus::SecurityConfigError& e) {
      std::cerr << "tp-replay: " << e.what() << "\n";
      return 2;
    }
    tp::bus::Bus& bus = *bus_ptr;
    tp::recorder::Replayer replayer(bus, *bag, opt, std::cerr);
    std::cerr << "tp-replay: replaying " << bag_path << " (" << bag->message_count()
              << " msgs) onto domain " << bus_opt.domain_id << " at rate " << opt.rate
              << (opt.loop ? ", looping" : "") << std::endl;
    const auto r = replayer.run(g_stop);
    if (!replayer.waited_ok()) return 3;
    std::cerr << "tp-replay: published " << r.published << " msgs in " << r.passes
              << (r.passes == 1 ? " pass" : " passes")
              << (r.failed ? ", " + std::to_string(r.failed) + " failed" : "")
              << (r.stopped ? " (stopped)" : "") << std::endl;
    return r.failed ? 1 : 0;
  });
}
