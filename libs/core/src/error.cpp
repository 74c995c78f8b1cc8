#include <exception>
#include <iostream>

#include <abcirl/core/error.h>

namespace abcirl {

int run_command(std::string_view program, const std::function<int()>& work) {
  try {
    return work();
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

}  // namespace abcirl
