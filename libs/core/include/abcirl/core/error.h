#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace abcirl {

/// Process exit codes of every abcirl command (README, "Exit codes").
enum class ExitCode : int {
  kSuccess = 0,
  kInternalError = 1,   ///< a bug or an unexpected system failure
  kUsageError = 2,      ///< a bad command-line flag or value, or a path that cannot be used
  kInputError = 3,      ///< a config or data file is malformed or out of range
  kNumericalError = 4,  ///< an optimiser or numerical method failed
  kInterrupted = 130,   ///< SIGINT or SIGTERM; finished results are kept
};

/// Bad input found at a boundary (config, flag, imported file). The message names the place
/// (file:line:column or the parameter), the bad value and what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A bad command-line flag value (`--shard 0/1`, `--name ..`), or a results folder that another
/// process is writing. A kind of InputError, so that library callers that catch bad input
/// catch it too; commands exit with ExitCode::kUsageError for it, as CLI11 does for the flags
/// it checks itself, so that every bad flag value has one exit code.
class UsageError : public InputError {
 public:
  explicit UsageError(const std::string& message) : InputError(message) {}
};

/// A numerical method failed (for example an optimiser returned an error status).
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

/// Thrown when a run is interrupted by SIGINT or SIGTERM (see interrupt.h).
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Runs a command's work and maps what escapes it to the exit codes above, with one line on
/// stderr that starts with `program`: UsageError 2, InputError 3, NumericalError 4, Interrupted
/// 130, a std::filesystem::filesystem_error 2 (a path that cannot be read or written: a folder
/// that is a file, a read-only or full file system, a name or path too long; the message names
/// the path and the system's reason), any other exception 1. Returns `work`'s own code when it
/// returns. Every abcirl executable's main() is this call, so the codes in the README hold for all
/// of them.
int run_command(std::string_view program, const std::function<int()>& work);

/// Builds "where: parameter 'name' = value: expected what".
std::string describe_bad_value(const std::string& where, const std::string& name,
                               const std::string& value, const std::string& expected);

/// Throws std::filesystem::filesystem_error for `path` with the reason `errno` holds now
/// ("cannot write '<path>': No space left on device"), which run_command() maps to exit 2.
[[noreturn]] void throw_file_error(const std::string& what, const std::string& path);

}  // namespace abcirl
