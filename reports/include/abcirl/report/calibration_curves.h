#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/evaluation/calibration.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/results/method_description.h>

namespace abcirl::report {

/// One demonstrator's rows of a calibration.csv, by method in table order.
struct CalibrationGroup {
  std::string demonstrator;          ///< "apf", "lmdp", "rl"
  std::vector<std::string> methods;  ///< in table order
  std::map<std::string, std::vector<CalibrationRow>> rows;
  std::map<std::string, std::vector<std::string>> ais;  ///< each row's run label ("apf-17")
};
std::vector<CalibrationGroup> calibration_groups(const std::vector<CalibrationRecord>& records);

/// The demonstrator of a calibration run label: "apf" for "apf-17".
std::string demonstrator_of(const std::string& ai);
/// A legend's label: a sampler's (smc, smc-subsample) scheme named without its long parameter
/// list, from the method's typed description; any other method's label as it is.
std::string short_method_label(const std::vector<MethodDescription>& descriptions,
                               const std::string& method);
/// "APF controller (...)" for "apf", and so on.
std::string demonstrator_title(const std::string& demonstrator);

/// The section's two opening sentences, read from the coverage curves: which methods are
/// calibrated under which demonstrator, and why the others are not.
std::string calibration_opening(const std::vector<MethodDescription>& descriptions,
                                const std::vector<CalibrationRecord>& records);
/// The coverage at every level, per demonstrator and method; the APF runs whose consistent set
/// is empty; the temperature calibration of the product posteriors; the Laplace check.
std::string coverage_text(const std::vector<MethodDescription>& descriptions,
                          const std::vector<CalibrationRecord>& records);

/// Fig. 16: coverage against level, one panel per demonstrator, with the diagonal and the
/// Wilson 95% band of a calibrated method; std::nullopt without records.
std::optional<Figure> coverage_figure(const std::vector<MethodDescription>& descriptions,
                                      const std::vector<CalibrationRecord>& records);
inline constexpr const char* kCoverageFigure = "fig16-calibration-coverage";

}  // namespace abcirl::report
