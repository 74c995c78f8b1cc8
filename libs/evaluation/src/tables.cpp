#include <algorithm>

#include <abcirl/core/format.h>
#include <abcirl/evaluation/tables.h>

namespace abcirl {
namespace {

constexpr int kCompactDigits = 8;  // per-step tables (docs/formats.md)

std::string prefix(const RunLabel& label) {
  return label.experiment + "," + label.ai + "," + label.set;
}

std::string compact(double value) { return format_significant(value, kCompactDigits); }

// Notes never hold commas (tables are unquoted CSV); keep them that way.
std::string note_cell(const std::string& note) {
  std::string text = note;
  for (char& c : text) {
    if (c == ',' || c == '\n') c = ';';
  }
  return text;
}

}  // namespace

std::string cell(const Measured& value) {
  return value.exists() ? format_double(value.value) : std::string("n/a");
}

void write_runs_table(std::ostream& out, const RunLabel& label,
                      const std::optional<RunTruth>& truth, const RunSummary& summary,
                      bool header) {
  if (header) {
    out << "experiment,ai,set,sigma,alpha,secondary_alpha,steps,goals_collected,collisions,"
           "primary_share\n";
  }
  const std::string na = "n/a";
  out << prefix(label) << ',' << (truth ? format_double(truth->primary.sigma) : na) << ','
      << (truth ? format_double(truth->primary.alpha) : na) << ','
      << (truth && truth->secondary ? format_double(truth->secondary->alpha) : na) << ','
      << summary.steps << ',' << summary.goals_collected << ',' << summary.collisions << ','
      << format_double(summary.primary_share) << '\n';
}

void write_r2_table(std::ostream& out, const RunLabel& label,
                    const std::vector<MethodResults>& methods, bool header) {
  if (header) out << "experiment,ai,set,method,subset,predictor,n_steps,r2,r2_positions,note\n";
  for (const MethodResults& method : methods) {
    for (const Subset subset : kSubsets) {
      const SubsetMetrics& metrics = method.subsets[static_cast<std::size_t>(subset)];
      for (const Predictor predictor : kPredictors) {
        const auto p = static_cast<std::size_t>(predictor);
        out << prefix(label) << ',' << method.method << ',' << to_string(subset) << ','
            << to_string(predictor) << ',' << metrics.predictor_steps[p] << ','
            << cell(metrics.r2[p]) << ',' << cell(metrics.r2_positions[p]) << ','
            << note_cell(metrics.r2[p].note) << '\n';
      }
    }
  }
}

// Calls `write_row` with the row's leading cells (prefix, method, subset, n_steps) for every
// method and subset that has steps: epsilon and entropy rows exist only for those.
template <typename WriteRow>
void for_each_nonempty_subset(std::ostream& out, const RunLabel& label,
                              const std::vector<MethodResults>& methods,
                              const WriteRow& write_row) {
  for (const MethodResults& method : methods) {
    for (const Subset subset : kSubsets) {
      const SubsetMetrics& metrics = method.subsets[static_cast<std::size_t>(subset)];
      if (metrics.n_steps == 0) continue;
      out << prefix(label) << ',' << method.method << ',' << to_string(subset) << ','
          << metrics.n_steps;
      write_row(metrics);
      out << '\n';
    }
  }
}

void write_epsilon_table(std::ostream& out, const RunLabel& label,
                         const std::vector<MethodResults>& methods, bool header) {
  if (header) {
    out << "experiment,ai,set,method,subset,n_steps";
    for (int e = 0; e < kEpsilonBins; ++e) out << ",p" << e;
    out << '\n';
  }
  for_each_nonempty_subset(out, label, methods, [&](const SubsetMetrics& metrics) {
    for (const double p : metrics.epsilon) out << ',' << compact(p);
  });
}

void write_entropy_table(std::ostream& out, const RunLabel& label,
                         const std::vector<MethodResults>& methods, bool header) {
  if (header) {
    out << "experiment,ai,set,method,subset,n_steps,mean,median,near_max_share";
    for (int b = 0; b < kEntropyBins; ++b) out << ",h" << b;
    out << '\n';
  }
  for_each_nonempty_subset(out, label, methods, [&](const SubsetMetrics& metrics) {
    out << ',' << format_double(metrics.entropy_mean) << ','
        << format_double(metrics.entropy_median) << ',' << format_double(metrics.near_max_share);
    for (const int count : metrics.entropy_histogram) out << ',' << count;
  });
}

// The HAC, bootstrap and profile-interval cells of a row that has none.
constexpr const char* kNoIntervals = "n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a";

void write_estimates_table(std::ostream& out, const RunLabel& label,
                           const std::optional<RunTruth>& truth,
                           const std::vector<MethodResults>& methods,
                           const std::vector<EstimateRow>& extra, bool header) {
  if (header) {
    out << "experiment,ai,set,method,subset,n_steps,true_sigma,true_alpha,sigma,alpha,beta,"
           "se_sigma,se_alpha,se_log_beta,robust_se_sigma,robust_se_alpha,robust_se_log_beta,"
           "hac_se_sigma,hac_se_alpha,hac_se_log_beta,hac_bandwidth,bootstrap_se_sigma,"
           "bootstrap_se_alpha,bootstrap_se_log_beta,profile_lower_sigma,profile_upper_sigma,"
           "corr_sigma_alpha,nll,profile_gap,sigma_identified,status,evaluations,note\n";
  }
  const auto truth_cells = [&](Subset subset) -> std::string {
    if (!truth) return "n/a,n/a";
    if (subset == Subset::kSecondary) {
      if (!truth->secondary) return "n/a,n/a";
      return format_double(truth->secondary->sigma) + "," + format_double(truth->secondary->alpha);
    }
    return format_double(truth->primary.sigma) + "," + format_double(truth->primary.alpha);
  };
  for (const MethodResults& method : methods) {
    for (const Subset subset : kSubsets) {
      const SubsetMetrics& metrics = method.subsets[static_cast<std::size_t>(subset)];
      if (metrics.n_steps == 0) continue;
      // A method whose estimate is an extra row (a sampler's run posterior) has that row only.
      const bool replaced = std::any_of(extra.begin(), extra.end(), [&](const EstimateRow& row) {
        return row.method == method.method && row.subset == subset;
      });
      if (replaced) continue;
      out << prefix(label) << ',' << method.method << ',' << to_string(subset) << ','
          << metrics.n_steps << ',' << truth_cells(subset) << ',';
      if (metrics.pooled) {
        out << format_double(metrics.pooled->theta.sigma) << ','
            << format_double(metrics.pooled->theta.alpha) << ",n/a,n/a,n/a,n/a,n/a,n/a,n/a,"
            << kNoIntervals << ",n/a,n/a,n/a,n/a,pooled-grid-cell,0,\n";
      } else {
        out << "n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a," << kNoIntervals
            << ",n/a,n/a,n/a,n/a,none,0,particles are not on a fixed support\n";
      }
    }
  }
  for (const EstimateRow& row : extra) {
    out << prefix(label) << ',' << row.method << ',' << to_string(row.subset) << ',' << row.n_steps
        << ',' << truth_cells(row.subset) << ',' << cell(row.sigma) << ',' << cell(row.alpha) << ','
        << cell(row.beta) << ',' << cell(row.se_sigma) << ',' << cell(row.se_alpha) << ','
        << cell(row.se_log_beta) << ',' << cell(row.robust_se_sigma) << ','
        << cell(row.robust_se_alpha) << ',' << cell(row.robust_se_log_beta) << ','
        << cell(row.hac_se_sigma) << ',' << cell(row.hac_se_alpha) << ','
        << cell(row.hac_se_log_beta) << ',' << cell(row.hac_bandwidth) << ','
        << cell(row.bootstrap_se_sigma) << ',' << cell(row.bootstrap_se_alpha) << ','
        << cell(row.bootstrap_se_log_beta) << ',' << cell(row.profile_lower_sigma) << ','
        << cell(row.profile_upper_sigma) << ',' << cell(row.corr_sigma_alpha) << ','
        << cell(row.nll) << ',' << cell(row.profile_gap) << ',' << row.sigma_identified << ','
        << note_cell(row.status) << ',' << row.evaluations << ',' << note_cell(row.note) << '\n';
  }
}

std::string forecast_score_header() {
  std::string header = "log_score,crps,spread,mode_error";
  for (int b = 0; b < kPitBins; ++b) header += ",pit" + std::to_string(b);
  return header;
}

void write_forecast_score_cells(std::ostream& out, const ForecastScoreSums& sums) {
  const double n = sums.n;
  out << format_double(sums.log_score / n) << ',' << format_double(sums.crps / n) << ','
      << format_double(sums.spread / n) << ',' << format_double(sums.mode_error / n);
  for (const int count : sums.pit.counts) out << ',' << count;
}

void write_scores_table(std::ostream& out, const RunLabel& label,
                        const std::vector<MethodResults>& methods,
                        const std::vector<ForecastScores>& baselines, bool header) {
  if (header) {
    out << "experiment,ai,set,method,subset,n_steps,temperature_name,temperature,"
        << forecast_score_header() << ",note\n";
  }
  const auto write = [&](const ForecastScores& scores) {
    for (const Subset subset : kSubsets) {
      const auto s = static_cast<std::size_t>(subset);
      const ForecastScoreSums& sums = scores.subsets[s];
      if (sums.n == 0) continue;  // no steps: no row
      out << prefix(label) << ',' << scores.name << ',' << to_string(subset) << ',' << sums.n << ','
          << (scores.temperature[s] ? scores.temperature_name : "n/a") << ','
          << (scores.temperature[s] ? format_double(*scores.temperature[s]) : "n/a") << ',';
      write_forecast_score_cells(out, sums);
      out << ",\n";
    }
  };
  for (const MethodResults& method : methods) write(method.forecasts);
  for (const ForecastScores& baseline : baselines) write(baseline);
}

void write_snapshots_table(std::ostream& out, const RunLabel& label,
                           const std::vector<MethodResults>& methods, bool header) {
  if (header) out << "experiment,ai,set,method,t,cell,sigma,alpha,probability\n";
  for (const MethodResults& method : methods) {
    for (const auto& [t, probability] : method.snapshots) {
      for (Eigen::Index i = 0; i < probability.size(); ++i) {
        const FieldParameters& theta = (*method.particles)[static_cast<std::size_t>(i)];
        out << prefix(label) << ',' << method.method << ',' << t << ',' << i << ','
            << format_double(theta.sigma) << ',' << format_double(theta.alpha) << ','
            << format_double(probability(i)) << '\n';
      }
    }
  }
}

void write_steps_header(std::ostream& out) {
  out << "t,controller,observed_heading,map_cell,map_sigma,map_alpha,map_heading,"
         "predictive_mode_heading,one_step_ahead_heading,entropy,p_eps0,p_eps_le2,mean_eps,"
         "p_eps_gt90,forecast_mode,forecast_log_score,forecast_crps\n";
}

void write_step_row(std::ostream& out, const StepRecord& step) {
  out << step.t << ',' << to_string(step.controller) << ',' << step.observed_heading << ','
      << step.map_particle << ',' << format_double(step.map.sigma) << ','
      << format_double(step.map.alpha) << ',' << step.map_heading << ','
      << step.predictive_mode_heading << ','
      << (step.one_step_ahead_heading == 0 ? std::string("n/a")
                                           : std::to_string(step.one_step_ahead_heading))
      << ',' << compact(step.entropy) << ',' << compact(step.p_eps0) << ','
      << compact(step.p_eps_le2) << ',' << compact(step.mean_eps) << ',' << compact(step.p_eps_gt90)
      << ',' << step.forecast.mode << ',' << compact(step.forecast.log_score) << ','
      << compact(step.forecast.crps) << '\n';
}

void write_steps_table(std::ostream& out, const MethodResults& method) {
  write_steps_header(out);
  for (const StepRecord& step : method.steps) write_step_row(out, step);
}

void write_posteriors_header(std::ostream& out, Eigen::Index cells) {
  out << "t";
  for (Eigen::Index i = 0; i < cells; ++i) out << ",p" << i;
  out << '\n';
}

void write_posterior_row(std::ostream& out, int t, const Eigen::VectorXd& probability) {
  out << t;
  for (Eigen::Index i = 0; i < probability.size(); ++i) out << ',' << compact(probability(i));
  out << '\n';
}

void write_posteriors_table(std::ostream& out, const MethodResults& method) {
  write_posteriors_header(out, method.posteriors.empty() ? 0 : method.posteriors.front().size());
  for (std::size_t k = 0; k < method.posteriors.size(); ++k) {
    write_posterior_row(out, method.steps[k].t, method.posteriors[k]);
  }
}

void write_timings_table(std::ostream& out, const RunLabel& label,
                         const std::vector<TimingRow>& rows, bool header) {
  if (header) out << "experiment,ai,set,method,phase,seconds,evaluations\n";
  for (const TimingRow& row : rows) {
    out << prefix(label) << ',' << row.method << ',' << row.phase << ','
        << format_significant(row.seconds, 6) << ',' << row.evaluations << '\n';
  }
}

}  // namespace abcirl
