#pragma once

// Command-line parsing shared by the programs (abcirl, abcirl-report). Header-only: only the
// programs, which link CLI11, include it; no library does.

#include <optional>

#include <CLI/CLI.hpp>

#include <abcirl/core/error.h>

namespace abcirl {

/// Parses the command line into `app`. nullopt: the command goes on. Otherwise the exit code
/// to return: CLI11's (0) after --help or --version, which CLI11 prints, and
/// ExitCode::kUsageError after a bad flag or value, whose message CLI11 prints naming the flag.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return static_cast<int>(ExitCode::kUsageError);
  }
  return std::nullopt;
}

}  // namespace abcirl
