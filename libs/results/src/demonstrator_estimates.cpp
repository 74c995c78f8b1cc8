#include <abcirl/core/csv.h>
#include <abcirl/results/demonstrator_estimates.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {

std::vector<EstimateRecord> demonstrator_mle_fits(const std::filesystem::path& folder,
                                                  std::string_view demonstrator) {
  std::vector<EstimateRecord> fits;
  if (!stores_run_tables(folder, "estimates.csv")) return fits;
  const CsvTable table = read_run_tables(folder, "estimates.csv");
  const auto number = [&](const CsvRow& row, const char* column) -> std::optional<double> {
    const std::size_t c = table.column(column);
    if (row.text(c) == "n/a") return std::nullopt;
    return row.number(c);
  };
  const std::string prefix = std::string(demonstrator) + "-";
  for (const CsvRow& row : table.rows()) {
    if (row.text(table.column("method")) != "mle" || row.text(table.column("subset")) != "all" ||
        row.text(table.column("ai")).rfind(prefix, 0) != 0) {
      continue;
    }
    EstimateRecord r;
    r.method = "mle";
    r.subset = "all";
    r.true_sigma = number(row, "true_sigma");
    r.true_alpha = number(row, "true_alpha");
    r.sigma = number(row, "sigma");
    r.alpha = number(row, "alpha");
    r.se_sigma = number(row, "se_sigma");
    r.se_alpha = number(row, "se_alpha");
    r.robust_se_sigma = number(row, "robust_se_sigma");
    r.robust_se_alpha = number(row, "robust_se_alpha");
    r.hac_se_sigma = number(row, "hac_se_sigma");
    r.hac_se_alpha = number(row, "hac_se_alpha");
    r.bootstrap_se_sigma = number(row, "bootstrap_se_sigma");
    r.bootstrap_se_alpha = number(row, "bootstrap_se_alpha");
    r.profile_lower_sigma = number(row, "profile_lower_sigma");
    r.profile_upper_sigma = number(row, "profile_upper_sigma");
    r.sigma_identified = row.text(table.column("sigma_identified")) != "no";
    fits.push_back(r);
  }
  return fits;
}

}  // namespace abcirl
