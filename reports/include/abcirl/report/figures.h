#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

/// Parameters of Fig. 1, which illustrates the model rather than a result (report Fig. 1):
/// a goal at the origin and eight stationary obstacles on a circle around it.
struct FieldFigureOptions {
  double sigma = 0.62;
  double alpha = 0.98;
  double obstacle_radius = 1.5;  ///< distance of the eight obstacles from the goal
  double half_width = 3.0;       ///< the plotted square is [-w, w]^2
  int grid_points = 121;         ///< per axis
};

/// Fig. 1: the attractive field g, the repulsive field r and alpha r + (1 - alpha) g.
Figure field_figure(const FieldFigureOptions& options = {});

/// Fig. 2: five consecutive posteriors of every method (snapshots.csv) as heat maps, with the
/// true parameters marked, above the task space at those steps. std::nullopt when no
/// experiment stored snapshots.
std::optional<Figure> posterior_figure(const ResultSet& results);

/// Figs. 3-4: R-squared of every run by experiment (rows), controller (columns), AI and
/// method. `positive_only` draws the range [0, 1] (Fig. 4).
Figure r2_figure(const ResultSet& results, const std::string& predictor, bool positive_only,
                 const std::string& name);

/// Fig. 5: R-squared over all steps against the share of primary control, per run.
Figure share_figure(const ResultSet& results);

/// Fig. 6: the aggregate posterior predictive distribution over epsilon, log scale.
Figure epsilon_log_figure(const ResultSet& results);

/// Fig. 7: the first five 2-degree bins of the epsilon distribution.
Figure epsilon_bins_figure(const ResultSet& results);

/// Fig. 8: histograms of the posterior entropy of every step.
Figure entropy_histogram_figure(const ResultSet& results);

/// Fig. 9: the entropy time series of the first run of each AI. std::nullopt when no
/// experiment has per-step tables.
std::optional<Figure> entropy_series_figure(const ResultSet& results);

/// Every figure of the report, in the order the report shows them.
std::vector<Figure> build_figures(const ResultSet& results);

/// The figure named `name`, or nullptr.
const Figure* find_figure(const std::vector<Figure>& figures, const std::string& name);

/// Steps averaged into one point of Fig. 9, so that a line has at most ~200 points and the
/// SVG stays small.
int entropy_series_block(int steps);

}  // namespace abcirl::report
