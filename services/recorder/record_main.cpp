// tp-record: records every trackpilot topic of a run (or the --topics given) into one SQLite
// file until SIGINT/SIGTERM, printing a progress line every few seconds.
//
//   tp-record --out run.db --domain N --profile deploy/dds/trackpilot.xml [--topics a,b]
//             [--exclude c,d] [--overwrite]
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>

#include "bus/service.hpp"
#include "recorder/recorder.hpp"

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  tp::recorder::RecorderParams params;
  tp::params::Registry reg;
  params.declare(reg);
  std::string out, topic_list, exclude_list;
  bool overwrite = false;
  std::vector<tp::recorder::TopicSpec> topics;
  tp::bus::ServiceSpec spec{
      "recorder", "records every trackpilot topic of a run into one SQLite file",
      [&] {
        params.validate();
        topics = tp::recorder::select_topics(tp::recorder::split_list(topic_list));
        if (!exclude_list.empty()) {
          for (const auto& x : tp::recorder::select_topics(tp::recorder::split_list(exclude_list)))
            topics.erase(std::remove_if(topics.begin(), topics.end(),
                                        [&](const auto& t) { return t.name == x.name; }),
                         topics.end());
        }
        if (topics.empty()) throw tp::params::ParamError("no topics left to record");
      },
      [&](CLI::App& app) {
        app.add_option("--out", out, "run file to create (SQLite)")->required();
        app.add_option("--topics", topic_list, "comma-separated topic names (default: all)");
        app.add_option("--exclude", exclude_list,
                       "comma-separated topic names not to record (e.g. tp/vision/frame)");
        app.add_flag("--overwrite", overwrite, "replace --out if it exists");
      }};
  return tp::bus::run_service(argc, argv, spec, reg, [&](tp::bus::ServiceContext& ctx) {
    tp::recorder::BagWriter bag(out, overwrite);
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    bag.set_metadata("recorder.command_line", command_line(argc, argv));
    bag.set_metadata("recorder.host", host);
    bag.set_metadata("recorder.domain_id", std::to_string(ctx.bus.domain_id()));
    bag.set_metadata("recorder.started_wall_ns", std::to_string(wall_ns()));
    bag.set_metadata("recorder.closed_cleanly", "0");
    tp::bus::HealthReporter health(ctx.bus, ctx.service);
    tp::recorder::Recorder rec(ctx.bus, bag, topics, params);
    std::cerr << "recorder: recording " << topics.size() << " topics into " << out << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    health.set(tp::msg::HEALTH_OK);
    rec.run(ctx.stop, std::cerr, [&] {
      const auto now = ctx.clock.now();
      std::int64_t dropped = 0;
      for (const auto& s : rec.stats()) dropped += s.dropped;
      health.set(dropped ? tp::msg::HEALTH_WARN : tp::msg::HEALTH_OK,
                 dropped ? std::to_string(dropped) + " samples dropped (disk too slow)" : "");
      health.step(std::max<tp::time::Nanos>(now, 0));
      return now;
    });
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bag.set_metadata("recorder.ended_wall_ns", std::to_string(wall_ns()));
    bag.set_metadata("recorder.closed_cleanly", "1");
    bag.close();
    std::cerr << "recorder: closed " << out << " after " << std::fixed << std::setprecision(1)
              << elapsed << " s: " << rec.progress_line(elapsed) << std::endl;
    for (const auto& s : rec.stats()) {
      std::cout << std::left << std::setw(34) << s.topic << std::right << std::setw(9) << s.messages
                << " msgs " << std::setw(11) << s.bytes << " bytes"
                << (s.dropped ? "  dropped " + std::to_string(s.dropped) : "") << "\n";
    }
  });
}
