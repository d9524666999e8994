#include "cli/cli.hpp"

#include <iostream>

namespace tp::cli {

std::string version_line(const std::string& name) {
  return name + " " + version() + " (git " + git_revision() + ")";
}

void add_version_flag(CLI::App& app, const std::string& program) {
  if (app.get_option_no_throw("--version")) return;
  const std::string line = version_line(program);
  app.add_flag_callback(
      "--version",
      [line] {
        std::cout << line << "\n";
        throw CLI::Success();
      },
      "print the version and git revision, then exit");
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  std::string program = argc > 0 && argv[0] ? argv[0] : "trackpilot";
  if (const auto slash = program.rfind('/'); slash != std::string::npos) {
    program = program.substr(slash + 1);
  }
  add_version_flag(app, program);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Success (--version), CallForHelp and CallForAllHelp carry exit code 0; exit() prints help
    // to stdout, and for an error the message and hint to stderr.
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace tp::cli
