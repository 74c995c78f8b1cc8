#include <algorithm>
#include <array>
#include <cmath>

#include <abcirl/analysis/identifiability.h>
#include <abcirl/report/behaviour_sections.h>
#include <abcirl/report/figure_layout.h>
#include <abcirl/report/section_helpers.h>

namespace abcirl::report {
namespace {

using namespace section_helpers;
using namespace figure_layout;

// The method whose run-level posterior the figure shows: the study's.
constexpr const char* kShownMethod = "grid/exponential:gamma=10";

const ExperimentResults* first_with_profiles(const ResultSet& results) {
  for (const ExperimentResults& experiment : results.experiments) {
    if (!experiment.profiles.empty()) return &experiment;
  }
  return nullptr;
}

std::string range(double low, double high) {
  return low == high ? format_fixed(low, 2) : format_fixed(low, 2) + "-" + format_fixed(high, 2);
}

std::string correlation(const std::optional<double>& value) {
  return value ? format_fixed(*value, 2) : std::string("n/a");
}

// One sentence from the numbers: what the profile pins down (the 95% region), what it cannot
// (the ridge within one nat per step, and where the truth's cell lies).
std::string sentence(const Identifiability& f) {
  std::string text = ai_label(f.ai) + ": the 95% profile region (" +
                     std::to_string(f.region.cells) + (f.region.cells == 1 ? " cell" : " cells") +
                     " within 3.0 nats) is sigma " +
                     range(f.region.sigma_low, f.region.sigma_high) + ", alpha " +
                     range(f.region.alpha_low, f.region.alpha_high);
  text += f.region.cells == 1 ? ", one grid cell, so both are pinned to the grid's resolution" : "";
  text += "; within " + format_fixed(f.ridge_nats, 0) +
          " nats (one per step) the ridge spans sigma " +
          range(f.ridge.sigma_low, f.ridge.sigma_high) + " with its best alpha going from " +
          format_fixed(f.ridge_alpha_at_low_sigma, 2) + " to " +
          format_fixed(f.ridge_alpha_at_high_sigma, 2);
  if (f.ridge_correlation) {
    text += " (correlation " + format_fixed(*f.ridge_correlation, 2) +
            (std::abs(*f.ridge_correlation) >= 0.5 ? ": sigma is traded against alpha" : "") + ")";
  }
  text += ". The cell nearest the truth (" + format_parameter(f.true_sigma) + ", " +
          format_parameter(f.true_alpha) + ") is " + format_fixed(f.truth_cell_gap, 1) +
          " nats above the best (" + format_fixed(f.best_sigma, 2) + ", " +
          format_fixed(f.best_alpha, 2) + ")" +
          (f.truth_cell_gap > kJointRegionNats ? ": the data exclude it" : "") + ".";
  return text;
}

}  // namespace

std::string identifiability_section(const ResultSet& results, const std::vector<Figure>& figures) {
  const ExperimentResults* experiment = first_with_profiles(results);
  if (!experiment) return "";
  const std::vector<Identifiability> findings = identifiability_of(*experiment);
  if (findings.empty()) return "";
  std::string text = "## 12. Identifiability: what the data pin down\n\n" +
                     figure_block(figures, kIdentifiabilityFigure);
  // The two-sentence finding: how wide the regions are, and how concentrated the posteriors.
  int single = 0;
  int collapsed = 0;
  int shown = 0;
  double widest = 0.0;
  int widest_ai = findings.front().ai;
  for (const Identifiability& f : findings) {
    single += f.region.cells == 1;
    for (const PosteriorShape& shape : f.posteriors) {
      if (shape.method != kShownMethod) continue;
      ++shown;
      collapsed += shape.mode_mass > 0.99;
    }
    const double width = f.ridge.sigma_high - f.ridge.sigma_low;
    if (width > widest) {
      widest = width;
      widest_ai = f.ai;
    }
  }
  text += "Over a whole run (" + experiment->name + ", obstacle set " +
          std::to_string(findings.front().set) + ", " + std::to_string(findings.front().n_steps) +
          " steps) the likelihood's 95% region of (sigma, alpha) is a single grid cell for " +
          std::to_string(single) + " of " + std::to_string(findings.size()) + " AIs, and `" +
          method_alias(results, kShownMethod) +
          "`'s run-level posterior puts more than 99% on one cell for " +
          std::to_string(collapsed) + " of " + std::to_string(shown) +
          ". Further out the profile is a ridge: within one nat per step it is longest for " +
          ai_label(widest_ai) + " (sigma over " + format_fixed(widest, 2) +
          "), and along it sigma and alpha trade off (the correlations below), so what a single "
          "step's posterior (Fig. 2) leaves open a run of steps closes, down to the grid's "
          "cells.\n\n";
  text +=
      "The profile negative log-likelihood min over beta of NLL(sigma, alpha, beta) of "
      "docs/model.md "
      "6 at every cell of the grid (profile.csv), and each method's run-level posterior, the "
      "product of its per-step posteriors over the run (run_posteriors.csv), for set 1 of each "
      "AI. The 95% profile region is where the profile is within 3.0 nats (half the 95% point "
      "of chi-square with 2 degrees of freedom) of its lowest cell; the correlations are those "
      "of the pooled MLE's Wald posterior (estimates.csv, `corr_sigma_alpha`) and of the "
      "run-level posteriors on the grid (n/a when one cell holds all but 1e-6).\n\n";
  for (const Identifiability& f : findings) text += "- " + sentence(f) + "\n";
  text += "\n";
  MarkdownTable table({{"AI"},
                       {"truth", Align::kRight},
                       {"best cell", Align::kRight},
                       {"95% cells", Align::kRight},
                       {"ridge sigma (1 nat a step)", Align::kRight},
                       {"Wald correlation (MLE)", Align::kRight},
                       {"posterior mode, mass, correlation", Align::kLeft}});
  for (const Identifiability& f : findings) {
    std::vector<std::string> shapes;
    for (const PosteriorShape& shape : f.posteriors) {
      shapes.push_back(code_span(method_alias(results, shape.method)) + " (" +
                       format_fixed(shape.mode_sigma, 2) + ", " +
                       format_fixed(shape.mode_alpha, 2) + ") " + format_fixed(shape.mode_mass, 3) +
                       " " + correlation(shape.correlation));
    }
    table.add_row(
        {ai_label(f.ai),
         "(" + format_parameter(f.true_sigma) + ", " + format_parameter(f.true_alpha) + ")",
         "(" + format_fixed(f.best_sigma, 2) + ", " + format_fixed(f.best_alpha, 2) + ")",
         std::to_string(f.region.cells), range(f.ridge.sigma_low, f.ridge.sigma_high),
         correlation(f.wald_correlation), join(shapes, "; ")});
  }
  text += table.render() + "\n";
  return text;
}

namespace {

// Six filled contour levels: the profile's gap in nats, the posterior's log10 probability.
constexpr std::array<const char*, 6> kLevelColors = {"#FDE725", "#7AD151", "#22A884",
                                                     "#2A788E", "#414487", "#440154"};

int profile_level(double gap) {
  const std::array<double, 5> edges = {kJointRegionNats, 100.0, 500.0, 1000.0, 2000.0};
  int level = 0;
  while (level < 5 && gap > edges[static_cast<std::size_t>(level)]) ++level;
  return level;
}

int posterior_level(double log_probability) {
  const double log10p = log_probability / std::log(10.0);
  const std::array<double, 5> edges = {-1.0, -3.0, -10.0, -30.0, -100.0};
  int level = 0;
  while (level < 5 && log10p < edges[static_cast<std::size_t>(level)]) ++level;
  return level;
}

// Six flat bands: level k is drawn at k + 0.5 on [0, 6], each band one colour.
std::string palette_script(const std::string& tics) {
  std::string script = "set palette defined (";
  for (std::size_t k = 0; k < kLevelColors.size(); ++k) {
    const std::string colour = std::string(" '") + kLevelColors[k] + "'";
    script += std::string(k ? ", " : "") + std::to_string(k) + colour + ", " +
              std::to_string(k + 1) + colour;
  }
  return script + ")\nset cbrange [0:6]\nset cbtics (" + tics + ") font ',9'\n";
}

// The cells of one panel of Fig. 14 as "sigma alpha level + 0.5" rows, a blank line between
// sigmas (gnuplot's image rows): the profile's level (`profile`) or the shown posterior's.
std::string level_data(const ExperimentResults& experiment, int ai, bool profile) {
  std::string data;
  double last_sigma = -1.0;
  const auto add = [&](double sigma, double alpha, int level) {
    if (last_sigma >= 0.0 && sigma != last_sigma) data += "\n";
    last_sigma = sigma;
    data += num(sigma) + " " + num(alpha) + " " + num(level + 0.5) + "\n";
  };
  if (profile) {
    double lowest = INFINITY;
    for (const ProfileRecord& p : experiment.profiles) {
      if (p.ai == ai) lowest = std::min(lowest, p.nll);
    }
    for (const ProfileRecord& p : experiment.profiles) {
      if (p.ai == ai) add(p.sigma, p.alpha, profile_level(p.nll - lowest));
    }
  } else {
    for (const RunPosteriorRecord& p : experiment.run_posteriors) {
      if (p.ai == ai && p.method == kShownMethod) {
        add(p.sigma, p.alpha, posterior_level(p.log_posterior));
      }
    }
  }
  return data;
}

}  // namespace

std::optional<Figure> identifiability_figure(const ResultSet& results) {
  const ExperimentResults* experiment = first_with_profiles(results);
  if (!experiment) return std::nullopt;
  const std::vector<Identifiability> findings = identifiability_of(*experiment);
  if (findings.empty()) return std::nullopt;
  Figure figure;
  figure.name = kIdentifiabilityFigure;
  figure.title = "Fig. 14: profile likelihood and run-level ABC posterior over (sigma, alpha)";
  Canvas canvas;
  canvas.width = 1000;
  const int rows = static_cast<int>(findings.size());
  canvas.right = 130;
  canvas.horizontal_gap = 190;  // room for the left column's colour bar and its labels
  canvas.height = canvas.top + canvas.bottom + rows * 190 + (rows - 1) * canvas.vertical_gap;
  std::string script = header(figure.name, canvas);
  const PanelGrid grid = canvas.grid(rows, 2);
  int file_index = 0;
  for (int r = 0; r < rows; ++r) {
    const Identifiability& f = findings[static_cast<std::size_t>(r)];
    for (int c = 0; c < 2; ++c) {
      script += kPanelReset;
      if (r == 0 && c == 0) script += figure_title(figure.title.substr(9));
      script += place_panel(grid.panel(r, c));
      const std::string data = level_data(*experiment, f.ai, c == 0);
      script += "set xrange [0:1.4]\nset yrange [0:1]\n";
      script += "set title " +
                gnuplot_quote(ai_label(f.ai) + (c == 0 ? ": profile NLL above its minimum"
                                                       : ": run-level posterior of " +
                                                             method_alias(results, kShownMethod))) +
                " offset 0,-0.4\n";
      if (r == rows - 1) script += "set xlabel 'sigma'\n";
      script += "set ylabel 'alpha'\n";
      script +=
          palette_script(c == 0 ? "'<= 3 nats' 0.5, '3-100' 1.5, '100-500' 2.5, "
                                  "'500-1000' 3.5, '1000-2000' 4.5, '> 2000' 5.5"
                                : "'p >= 0.1' 0.5, '1e-3 - 0.1' 1.5, '1e-10 - 1e-3' 2.5, "
                                  "'1e-30 - 1e-10' 3.5, '1e-100 - 1e-30' 4.5, '< 1e-100' 5.5");
      const Box panel = grid.panel(r, c);
      script += "set colorbox user origin screen " + screen(panel.right + 0.01) + ", screen " +
                screen(panel.bottom) + " size screen 0.012, screen " +
                screen(panel.top - panel.bottom) + "\n";
      std::vector<std::string> plots;
      if (!data.empty()) {
        plots.push_back(add_data_file(figure, figure.name, file_index, data) +
                        " using 1:2:3 with image notitle");
      }
      plots.push_back(add_data_file(figure, figure.name, file_index,
                                    num(f.true_sigma) + " " + num(f.true_alpha) + "\n") +
                      " using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#D55E00' notitle");
      script += "plot " + join(plots) + "\n";
    }
  }
  script += "unset multiplot\n";
  figure.script = script;
  figure.caption =
      "Fig. 14. " + experiment->name +
      ", set 1 of each AI (rows): left, the profile negative log-likelihood (beta profiled "
      "out, profile.csv) above its lowest cell, in six filled levels from the 95% region (3.0 "
      "nats) up; right, the run-level posterior of `" +
      method_alias(results, kShownMethod) +
      "` (the product of its per-step posteriors, run_posteriors.csv) in six levels of "
      "probability. The orange cross marks the truth; every panel shares the axes and each "
      "column its colour scale.";
  return figure;
}

}  // namespace abcirl::report
