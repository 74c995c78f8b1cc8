#include <cerrno>
#include <exception>
#include <filesystem>
#include <iostream>
#include <system_error>

#include <abcirl/core/error.h>

namespace abcirl {

int run_command(std::string_view program, const std::function<int()>& work) {
  try {
    return work();
  } catch (const UsageError& error) {
    std::cerr << program << ": error: " << error.what() << '\n';
    return static_cast<int>(ExitCode::kUsageError);
  } catch (const std::filesystem::filesystem_error& error) {
    // The system's reason and the path(s), without libstdc++'s "filesystem error:" prefix.
    std::string paths;
    if (!error.path1().empty()) paths += " '" + error.path1().string() + "'";
    if (!error.path2().empty()) paths += " and '" + error.path2().string() + "'";
    std::string what = error.what();
    const std::string prefix = "filesystem error: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const std::size_t bracket = what.find(" [");
    if (bracket != std::string::npos) what = what.substr(0, bracket);
    std::cerr << program << ": error:" << paths << ": " << what << '\n';
    return static_cast<int>(ExitCode::kUsageError);
  } catch (const InputError& error) {
    std::cerr << program << ": error: " << error.what() << '\n';
    return static_cast<int>(ExitCode::kInputError);
  } catch (const NumericalError& error) {
    std::cerr << program << ": numerical failure: " << error.what() << '\n';
    return static_cast<int>(ExitCode::kNumericalError);
  } catch (const Interrupted&) {
    std::cerr << '\n'
              << program
              << ": interrupted; finished results are kept, rerun to complete the rest\n";
    return static_cast<int>(ExitCode::kInterrupted);
  } catch (const std::exception& error) {
    std::cerr << program << ": internal error: " << error.what() << '\n';
    return static_cast<int>(ExitCode::kInternalError);
  }
}

std::string describe_bad_value(const std::string& where, const std::string& name,
                               const std::string& value, const std::string& expected) {
  std::string message = where.empty() ? std::string() : where + ": ";
  message += "'" + name + "' = " + value + ": expected " + expected;
  return message;
}

void throw_file_error(const std::string& what, const std::string& path) {
  const int code = errno == 0 ? EIO : errno;
  throw std::filesystem::filesystem_error(what, path,
                                          std::error_code(code, std::generic_category()));
}

}  // namespace abcirl
