#include <algorithm>
#include <cmath>

#include <abcirl/report/calibration_curves.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {
namespace {

std::string percent(double share) { return format_percent(share, 0); }

std::string list_or_none(const std::vector<std::string>& items) {
  return items.empty() ? std::string("none") : join(items, ", ");
}

// Rows of `group` for `method` split into the temperature calibration's training and test runs.
std::pair<std::vector<CalibrationRow>, std::vector<CalibrationRow>> split(
    const CalibrationGroup& group, const std::string& method) {
  std::pair<std::vector<CalibrationRow>, std::vector<CalibrationRow>> sides;
  const std::vector<CalibrationRow>& rows = group.rows.at(method);
  const std::vector<std::string>& ais = group.ais.at(method);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    (is_training_run(ais[k]) ? sides.first : sides.second).push_back(rows[k]);
  }
  return sides;
}

// The palette repeats after 10 colours: later methods are dashed.
std::string dash_of(std::size_t colour) { return colour >= 10 ? " dt 2" : ""; }

bool is_product(const std::vector<CalibrationRow>& rows) {
  return !rows.empty() && rows.front().posterior == "product";
}

std::string coverage_table(const std::vector<MethodDescription>& descriptions,
                           const CalibrationGroup& group) {
  std::vector<MarkdownTable::Column> columns = {{"method"}, {"runs", Align::kRight}};
  for (int k = 0; k < kCoverageLevels; ++k)
    columns.push_back({percent(coverage_level(k)), Align::kRight});
  columns.push_back({"mean gap", Align::kRight});
  MarkdownTable table(columns);
  for (const std::string& method : group.methods) {
    const CalibrationSummary s = summarize_calibration(group.rows.at(method));
    if (s.coverage.front().total == 0) continue;
    std::vector<std::string> cells = {code_span(short_method_label(descriptions, method)),
                                      std::to_string(s.coverage.front().total)};
    for (const Proportion& p : s.coverage) cells.push_back(format_fixed(100.0 * p.share, 0));
    cells.push_back(format_fixed(100.0 * verdict_of(s.coverage).mean_signed_gap, 1));
    table.add_row(cells);
  }
  return table.render();
}

std::string temperature_table(const CalibrationGroup& group) {
  MarkdownTable table({{"method"},
                       {"training / test runs", Align::kRight},
                       {"fitted temperature", Align::kRight},
                       {"50% before", Align::kRight},
                       {"50% after", Align::kRight},
                       {"90% before", Align::kRight},
                       {"90% after", Align::kRight},
                       {"mean abs gap before", Align::kRight},
                       {"mean abs gap after", Align::kRight}});
  int rows = 0;
  for (const std::string& method : group.methods) {
    if (!is_product(group.rows.at(method))) continue;
    const auto [training, test] = split(group, method);
    const TemperatureFit fit = fit_temperature(training, test);
    if (!std::isfinite(fit.temperature)) continue;
    const auto at = [](const std::array<Proportion, kCoverageLevels>& curve, int level_percent) {
      return percent(curve[static_cast<std::size_t>(level_percent / 5 - 1)].share);
    };
    table.add_row(
        {code_span(method), std::to_string(fit.training) + " / " + std::to_string(fit.test),
         "2^" + std::to_string(static_cast<int>(std::lround(std::log2(fit.temperature)))),
         at(fit.before, 50), at(fit.after, 50), at(fit.before, 90), at(fit.after, 90),
         format_fixed(100.0 * fit.gap_before, 1), format_fixed(100.0 * fit.gap_after, 1)});
    ++rows;
  }
  return rows == 0 ? "" : table.render();
}

}  // namespace

std::vector<CalibrationGroup> calibration_groups(const std::vector<CalibrationRecord>& records) {
  std::vector<CalibrationGroup> groups;
  for (const CalibrationRecord& record : records) {
    const std::string who = demonstrator_of(record.ai);
    auto group = std::find_if(groups.begin(), groups.end(),
                              [&](const CalibrationGroup& g) { return g.demonstrator == who; });
    if (group == groups.end()) {
      groups.push_back({who, {}, {}, {}});
      group = groups.end() - 1;
    }
    if (!group->rows.count(record.row.method)) group->methods.push_back(record.row.method);
    group->rows[record.row.method].push_back(record.row);
    group->ais[record.row.method].push_back(record.ai);
  }
  return groups;
}

// "apf-17" -> "apf".
std::string demonstrator_of(const std::string& ai) { return ai.substr(0, ai.find('-')); }

std::string short_method_label(const std::vector<MethodDescription>& descriptions,
                               const std::string& method) {
  const MethodDescription* described = find_method(descriptions, method);
  const bool sampler =
      described && (described->scheme == "smc" || described->scheme == "smc-subsample");
  if (!sampler || described->kernel.empty()) return method;
  std::string label = described->scheme;
  label += "/";
  label += described->kernel_label;
  return label;
}

std::string demonstrator_title(const std::string& who) {
  if (who == "apf") return "APF controller (misspecified for the LMDP and for RL-based ABC)";
  if (who == "lmdp") return "LMDP policy (well specified for the likelihood)";
  if (who == "rl") return "RL controller at the truth (the model every method fits, without noise)";
  return who;
}

std::string calibration_opening(const std::vector<MethodDescription>& descriptions,
                                const std::vector<CalibrationRecord>& records) {
  std::string calibrated;
  std::vector<std::string> over, under;
  for (const CalibrationGroup& group : calibration_groups(records)) {
    std::vector<std::string> good;
    for (const std::string& method : group.methods) {
      const CoverageVerdict verdict =
          verdict_of(summarize_calibration(group.rows.at(method)).coverage);
      if (verdict.runs == 0) continue;
      const std::string name =
          code_span(short_method_label(descriptions, method)) + " (" + group.demonstrator + ")";
      if (verdict.calibrated) {
        good.push_back(code_span(short_method_label(descriptions, method)));
      } else {
        (verdict.mean_signed_gap < 0.0 ? over : under).push_back(name);
      }
    }
    calibrated += std::string(calibrated.empty() ? "under the " : "; under the ") +
                  group.demonstrator + " demonstrator " + list_or_none(good);
  }
  return "Calibrated (the nominal level inside the Wilson 95% interval of the coverage at " +
         std::to_string(kCalibratedLevels) + " or more of the " + std::to_string(kCoverageLevels) +
         " levels from 5% to 95%), " + calibrated +
         ". The others are over-confident (coverage below the level on average: " +
         list_or_none(over) + ") or under-confident (" + list_or_none(under) +
         "): a generalised posterior's spread is set by its kernel's temperature (gamma, the "
         "Gaussian scale, the likelihood's beta fitted per step) rather than by the data, and an "
         "exact posterior is calibrated only under the demonstrator whose model it is (the "
         "LMDP's for `reference`; `apf-exact` only as far as its sigma steps of 0.0025 resolve "
         "the APF's consistent set).\n\n";
}

std::string coverage_text(const std::vector<MethodDescription>& descriptions,
                          const std::vector<CalibrationRecord>& records) {
  std::string text;
  for (const CalibrationGroup& group : calibration_groups(records)) {
    text += "#### Coverage at every level: " + demonstrator_title(group.demonstrator) +
            "\n\nShare of runs (%) whose truth lies in the method's highest-posterior set of "
            "each level (from calibration.csv's `truth_level`); mean gap is the mean of "
            "coverage minus level, in points (below zero: over-confident).\n\n" +
            coverage_table(descriptions, group) + "\n";
    if (group.rows.count("apf-exact")) {
      int empty = 0;
      int missed = 0;  // a set whose bins leave out the truth's
      for (const CalibrationRow& row : group.rows.at("apf-exact")) {
        empty += row.truth_level.exists() ? 0 : 1;
        missed += row.truth_level.exists() && row.truth_level.value >= 1.0 ? 1 : 0;
      }
      text +=
          "`apf-exact`: the uniform posterior on the (sigma, alpha) whose APF controller "
          "reproduces every observed heading (sigma in steps of 0.0025, alpha exact); its "
          "set is empty at that resolution on " +
          format_ratio(empty, static_cast<int>(group.rows.at("apf-exact").size())) +
          " runs, and on those the other rows' W1 and KL are measured from `reference` "
          "instead (column `against`); on " +
          std::to_string(missed) +
          " more the set found has no mass in the truth's own bin (a set thinner than the "
          "sigma steps), so its coverage falls short at every level.\n\n";
    }
    const std::string temperatures = temperature_table(group);
    if (!temperatures.empty()) {
      text += "Temperature calibration of the product posteriors (" +
              demonstrator_title(group.demonstrator) +
              "): p^tau for tau = 2^-10 .. 2^2, tau fitted on the odd draws (training) as the "
              "one whose coverage is nearest the level on average over the 19 levels (the mean "
              "absolute gap), coverage "
              "reported on the even draws (test) at tau = 1 (before) and at the fitted tau "
              "(after). For the exponential kernel tau multiplies gamma, for the Gaussian "
              "kernels it divides the scale multiple.\n\n" +
              temperatures + "\n";
    }
  }
  std::vector<CalibrationRow> references;
  for (const CalibrationRecord& record : records) {
    if (record.row.method == "reference") references.push_back(record.row);
  }
  const LaplaceCheckSummary check = summarize_laplace_checks(references);
  if (check.runs > 0) {
    text +=
        "The reference's Laplace integral over beta against a brute-force one (exact NLLs "
        "on 11 points along log beta, 1.2 sds apart around each ray's mode, on the central "
        "rays of the heaviest bins holding all but 1e-4 of the reference's mass, at most 200; "
        "libs/likelihood/reference_check.h) on " +
        std::to_string(check.runs) + " LMDP runs: total variation distance median " +
        format_fixed(check.median_tv, 4) + ", largest " + format_fixed(check.max_tv, 4) +
        "; the largest differences of posterior means " + format_fixed(check.max_mean_sigma, 4) +
        " (sigma) and " + format_fixed(check.max_mean_alpha, 4) + " (alpha), of sds " +
        format_fixed(check.max_sd_sigma, 4) + " and " + format_fixed(check.max_sd_alpha, 4) +
        ".\n\n";
  }
  return text;
}

std::optional<Figure> coverage_figure(const std::vector<MethodDescription>& descriptions,
                                      const std::vector<CalibrationRecord>& records) {
  const std::vector<CalibrationGroup> groups = calibration_groups(records);
  if (groups.empty()) return std::nullopt;
  Figure figure;
  figure.name = kCoverageFigure;
  figure.title = "Fig. 16: coverage against level in the calibration experiment";
  const int columns = static_cast<int>(groups.size());
  figure.script = svg_terminal(520 * columns + 420, 480) + "set output " +
                  gnuplot_quote(figure.name + ".svg") + "\nset multiplot\n";
  const PanelGrid grid(1, columns, Box{0.06, 0.68, 0.11, 0.9}, 0.06, 0.0);
  std::vector<std::string> methods;
  for (const CalibrationGroup& group : groups) {
    for (const std::string& method : group.methods) {
      if (std::find(methods.begin(), methods.end(), method) == methods.end())
        methods.push_back(method);
    }
  }
  for (int c = 0; c < columns; ++c) {
    const CalibrationGroup& group = groups[static_cast<std::size_t>(c)];
    figure.script += place_panel(grid.panel(0, c));
    figure.script += "set title " + gnuplot_quote(group.demonstrator + " demonstrator") +
                     "\nset xrange [0:1]\nset yrange [0:1]\nset xlabel 'level'\nset ylabel "
                     "'coverage'\nunset key\n";
    // The band: where a calibrated method's coverage falls 95% of the time (Wilson), for the
    // runs of the group's first method.
    const int runs =
        summarize_calibration(group.rows.at(group.methods.front())).coverage.front().total;
    std::string band;
    for (int k = 0; k < kCoverageLevels; ++k) {
      const double level = coverage_level(k);
      const Proportion p = wilson_interval(static_cast<int>(std::lround(level * runs)), runs);
      band += format_fixed(level, 2) + " " + format_fixed(p.low, 4) + " " +
              format_fixed(p.high, 4) + "\n";
    }
    const std::string band_file = "band-" + std::to_string(c) + ".dat";
    figure.data.push_back({band_file, band});
    std::vector<std::string> plots = {
        gnuplot_quote(band_file) + " using 1:2:3 with filledcurves fc rgb '#dddddd'",
        "x with lines lc rgb '#888888' dt 2"};
    for (const std::string& method : group.methods) {
      const CalibrationSummary s = summarize_calibration(group.rows.at(method));
      if (s.coverage.front().total == 0) continue;
      std::string data;
      for (int k = 0; k < kCoverageLevels; ++k) {
        data += format_fixed(coverage_level(k), 2) + " " +
                format_fixed(s.coverage[static_cast<std::size_t>(k)].share, 4) + "\n";
      }
      const auto colour = static_cast<std::size_t>(
          std::find(methods.begin(), methods.end(), method) - methods.begin());
      const std::string file =
          "coverage-" + std::to_string(c) + "-" + std::to_string(colour) + ".dat";
      figure.data.push_back({file, data});
      plots.push_back(
          gnuplot_quote(file) + " using 1:2 with linespoints pt 7 ps 0.4 lw 1.5 lc rgb " +
          gnuplot_quote(method_color(methods[colour], find_method(descriptions, methods[colour]))) +
          dash_of(colour));
    }
    figure.script += "plot " + join(plots, ", ") + "\n";
  }
  figure.script += "unset title\nunset xlabel\nunset ylabel\nunset border\nunset tics\n";
  figure.script += place_panel(Box{0.7, 0.99, 0.11, 0.9});
  figure.script += "set xrange [0:1]\nset yrange [0:1]\nset key left top reverse Left\n";
  std::vector<std::string> keys;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    keys.push_back("NaN with lines lw 2 lc rgb " +
                   gnuplot_quote(method_color(methods[k], find_method(descriptions, methods[k]))) +
                   dash_of(k) + " title " +
                   gnuplot_quote(short_method_label(descriptions, methods[k])));
  }
  figure.script += "plot " + join(keys, ", ") + "\nunset multiplot\n";
  figure.caption =
      "Fig. 16. Coverage of the highest-posterior sets against their level (5% to 95%) over "
      "the calibration runs, one panel per demonstrator: the dashed diagonal is calibration, "
      "the grey band where a calibrated method's coverage falls with 95% probability (Wilson "
      "intervals for that many runs). Below the diagonal is over-confidence.";
  return figure;
}

}  // namespace abcirl::report
