// tp::cli — the command-line conventions every trackpilot binary shares.
//
// Exit codes (README, "Exit codes"): 0 ok (also --help and --version), 1 a run-time failure,
// 2 any usage, option or parameter error. CLI11 returns 105-109 for its parse errors, which
// systemd's RestartPreventExitStatus=2 would not recognise: a typo in host.env would restart a
// service every 2 s for ever. parse() maps every CLI11 error to 2.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace tp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/// Project version ("0.1.0") and the git revision the build was configured from.
const char* version();
const char* git_revision();
/// "NAME 0.1.0 (git 2ccfcf1abcde)".
std::string version_line(const std::string& name);

/// Adds --version to `app`, printing version_line(program) (parse() does it with the name the
/// binary was started as).
void add_version_flag(CLI::App& app, const std::string& program);

/// Parses the command line. Returns std::nullopt to go on, or the exit code to return now:
/// 0 after --help or --version (printed to stdout), 2 after a usage error (message on stderr).
std::optional<int> parse(CLI::App& app, int argc, char** argv);

}  // namespace tp::cli

/// Replaces CLI11_PARSE: returns from main with 0 (help, version) or 2 (usage error).
#define TP_CLI_PARSE(app, argc, argv)                                                        \
  do {                                                                                       \
    if (const auto tp_cli_rc_ = ::tp::cli::parse((app), (argc), (argv))) return *tp_cli_rc_; \
  } while (false)
