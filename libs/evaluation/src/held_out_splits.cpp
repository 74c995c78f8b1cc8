#include <map>
#include <optional>

#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;

using RunInfo = HeldOutRun;
using Fit = HeldOutFit;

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
  std::map<std::pair<std::string, int>, std::pair<std::vector<double>, int>> betas;
  std::string sets;
  for (const RunInfo& run : train) {
    sets += (sets.empty() ? "" : ";") + run.set;
    const CsvTable table = CsvTable::read(run_root / run.id / "estimates.csv");
    const std::size_t method = table.column("method"), subset = table.column("subset"),
                      sigma = table.column("sigma"), alpha = table.column("alpha"),
                      beta = table.column("beta");
    for (const CsvRow& row : table.rows()) {
      const auto key = std::make_pair(row.text(method), static_cast<int>(subset_of(row, subset)));
      if (!values.count(key)) {
        fits.push_back({key.first, subset_of(row, subset), std::nullopt, std::nullopt, "", ""});
        values[key];
      }
      const std::optional<double> s = optional_number(row, sigma), a = optional_number(row, alpha);
      if (s && a) {
        values[key].first.push_back(*s);
        values[key].second.push_back(*a);
        const std::optional<double> b = optional_number(row, beta);
        if (b) betas[key].first.push_back(*b);
        ++betas[key].second;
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
      const auto& [fitted_betas, estimates] = betas.at({fit.method, static_cast<int>(fit.subset)});
      if (!fitted_betas.empty() && static_cast<int>(fitted_betas.size()) == estimates) {
        fit.beta = median(fitted_betas);
      }
    }
  }
  return fits;
}

}  // namespace

std::vector<HeldOutSplit> held_out_splits(const fs::path& out,
                                          const std::vector<std::string>& runs) {
  const fs::path run_root = out / "runs";
  std::vector<std::string> ais;
  std::map<std::string, std::vector<RunInfo>> by_ai;
  for (const std::string& id : runs) {
    const CsvTable table = CsvTable::read(run_root / id / "runs.csv");
    if (table.rows().empty()) continue;
    const CsvRow& row = table.rows().front();
    RunInfo info{id, row.text(table.column("experiment")), row.text(table.column("ai")),
                 row.text(table.column("set"))};
    if (info.ai == "n/a" || !fs::exists(stored_file(run_root / id / "trajectory.transitions.csv")))
      continue;
    if (!by_ai.count(info.ai)) ais.push_back(info.ai);
    by_ai[info.ai].push_back(info);
  }
  std::vector<HeldOutSplit> splits;
  for (const std::string& ai : ais) {
    const std::vector<RunInfo>& group = by_ai.at(ai);
    if (group.size() < 2) continue;
    const auto train = static_cast<long>(group.size() / 2);
    HeldOutSplit split{
        ai, {group.begin(), group.begin() + train}, {group.begin() + train, group.end()}, {}};
    split.fits = fit_on(run_root, split.train);
    splits.push_back(std::move(split));
  }
  return splits;
}

}  // namespace abcirl
