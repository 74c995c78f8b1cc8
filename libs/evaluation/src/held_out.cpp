#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <abcirl/abc/simulator.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;

struct RunInfo {
  std::string id;
  std::string experiment;
  std::string ai;
  std::string set;
};

struct Fit {
  std::string method;
  Subset subset = Subset::kAll;
  std::optional<FieldParameters> theta;
  std::string train_sets;
  std::string note;
};

std::optional<double> optional_number(const CsvRow& row, std::size_t column) {
  if (row.text(column) == "n/a") return std::nullopt;
  return row.number(column);
}

Subset subset_of(const CsvRow& row, std::size_t column) {
  for (const Subset subset : kSubsets) {
    if (row.text(column) == to_string(subset)) return subset;
  }
  row.fail(column, "all, primary or secondary");
}

// The fits of every (method, subset) of estimates.csv on the training runs, in table order.
std::vector<Fit> fit_on(const fs::path& run_root, const std::vector<RunInfo>& train) {
  std::vector<Fit> fits;
  std::map<std::pair<std::string, int>, std::pair<std::vector<double>, std::vector<double>>> values;
  std::string sets;
  for (const RunInfo& run : train) {
    sets += (sets.empty() ? "" : ";") + run.set;
    const CsvTable table = CsvTable::read(run_root / run.id / "estimates.csv");
    const std::size_t method = table.column("method"), subset = table.column("subset"),
                      sigma = table.column("sigma"), alpha = table.column("alpha");
    for (const CsvRow& row : table.rows()) {
      const auto key = std::make_pair(row.text(method), static_cast<int>(subset_of(row, subset)));
      if (!values.count(key)) {
        fits.push_back({key.first, subset_of(row, subset), std::nullopt, "", ""});
        values[key];
      }
      const std::optional<double> s = optional_number(row, sigma), a = optional_number(row, alpha);
      if (s && a) {
        values[key].first.push_back(*s);
        values[key].second.push_back(*a);
      }
    }
  }
  for (Fit& fit : fits) {
    const auto& [sigmas, alphas] = values.at({fit.method, static_cast<int>(fit.subset)});
    fit.train_sets = sets;
    if (sigmas.empty()) {
      fit.note = "no estimate on the training runs";
    } else {
      fit.theta = FieldParameters{median(sigmas), median(alphas)};
    }
  }
  return fits;
}

void write_scored(std::ostream& out, const RunInfo& run, const Fit& fit, const ScoreSums& sums) {
  out << run.experiment << ',' << run.ai << ',' << run.set << ',' << fit.method << ','
      << to_string(fit.subset) << ',' << sums.n << ',' << fit.train_sets << ',';
  if (!fit.theta || sums.n == 0) {
    out << "n/a,n/a,n/a,n/a," << (fit.theta ? "no step after the first" : fit.note) << '\n';
    return;
  }
  out << format_double(fit.theta->sigma) << ',' << format_double(fit.theta->alpha) << ','
      << format_double(sums.log_score / sums.n) << ',' << format_double(sums.angular_error / sums.n)
      << ",\n";
}

void score_test_run(std::ostream& out, const fs::path& folder, const RunInfo& run,
                    const std::vector<Fit>& fits, FieldEvaluation mode) {
  const Trajectory trajectory =
      read_trajectory({folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"});
  std::vector<FieldParameters> particles;
  std::vector<int> particle_of(fits.size(), -1);
  for (std::size_t f = 0; f < fits.size(); ++f) {
    if (!fits[f].theta) continue;
    particle_of[f] = static_cast<int>(particles.size());
    particles.push_back(*fits[f].theta);
  }
  std::vector<ScoreSums> sums(fits.size());
  std::array<int, 3> subset_steps{};
  if (!particles.empty()) {
    const StepSimulator simulator(particles, mode);
    for (int k = 0; k < trajectory.size(); ++k) {
      const Transition& step = trajectory.transitions[static_cast<std::size_t>(k)];
      for (const Subset subset : kSubsets) {
        if (contains(subset, step.controller)) ++subset_steps[static_cast<std::size_t>(subset)];
      }
      if (k == 0) continue;  // the steps scores.csv scores
      const std::vector<int> headings =
          simulator.simulate(step, trajectory.obstacles[static_cast<std::size_t>(k)], particles);
      for (std::size_t f = 0; f < fits.size(); ++f) {
        if (particle_of[f] < 0 || !contains(fits[f].subset, step.controller)) continue;
        const int heading = headings[static_cast<std::size_t>(particle_of[f])];
        sums[f].add(HeadingPredictive::point(heading).log_score(step.heading),
                    epsilon_degrees(heading, step.heading));
      }
    }
  }
  for (std::size_t f = 0; f < fits.size(); ++f) {
    if (subset_steps[static_cast<std::size_t>(fits[f].subset)] == 0 && fits[f].theta) continue;
    write_scored(out, run, fits[f], sums[f]);
  }
  // The baselines predict without a fit: their held-out score is their score on the run.
  const CsvTable scores = CsvTable::read(folder / "scores.csv");
  const std::size_t method = scores.column("method");
  for (const CsvRow& row : scores.rows()) {
    const std::string& name = row.text(method);
    if (name != "uniform-prior" && name != "true-theta") continue;
    out << run.experiment << ',' << run.ai << ',' << run.set << ',' << name << ','
        << row.text(scores.column("subset")) << ',' << row.text(scores.column("n_steps"))
        << ",none,n/a,n/a," << row.text(scores.column("log_score")) << ','
        << row.text(scores.column("angular_error")) << ',' << row.text(scores.column("note"))
        << '\n';
  }
}

}  // namespace

void write_held_out_table(const fs::path& out, const std::vector<std::string>& runs,
                          FieldEvaluation mode) {
  const fs::path run_root = out / "runs";
  std::vector<std::string> ais;
  std::map<std::string, std::vector<RunInfo>> by_ai;
  for (const std::string& id : runs) {
    const CsvTable table = CsvTable::read(run_root / id / "runs.csv");
    if (table.rows().empty()) continue;
    const CsvRow& row = table.rows().front();
    RunInfo info{id, row.text(table.column("experiment")), row.text(table.column("ai")),
                 row.text(table.column("set"))};
    if (info.ai == "n/a" || !fs::exists(run_root / id / "trajectory.transitions.csv")) continue;
    if (!by_ai.count(info.ai)) ais.push_back(info.ai);
    by_ai[info.ai].push_back(info);
  }
  AtomicFile file(out / (std::string(kHeldOutTable) + ".csv"));
  file.stream() << "experiment,ai,set,method,subset,n_steps,train_sets,sigma,alpha,log_score,"
                   "angular_error,note\n";
  for (const std::string& ai : ais) {
    const std::vector<RunInfo>& group = by_ai.at(ai);
    if (group.size() < 2) continue;
    const std::size_t train = group.size() / 2;
    const std::vector<Fit> fits =
        fit_on(run_root, {group.begin(), group.begin() + static_cast<long>(train)});
    for (std::size_t k = train; k < group.size(); ++k) {
      score_test_run(file.stream(), run_root / group[k].id, group[k], fits, mode);
    }
  }
  file.commit();
}

}  // namespace abcirl
