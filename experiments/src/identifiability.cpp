#include "identifiability.h"

#include <abcirl/core/format.h>

namespace abcirl {

void write_profile_table(std::ostream& out, const RunLabel& label,
                         const std::optional<ProfileGrid>& profile, bool header) {
  if (header) out << "experiment,ai,set,subset,n_steps,sigma,alpha,beta,nll\n";
  if (!profile) return;
  const int steps = profile->n_steps;
  for (std::size_t s = 0; s < profile->sigmas.size(); ++s) {
    for (std::size_t a = 0; a < profile->alphas.size(); ++a) {
      const auto i = static_cast<Eigen::Index>(s), j = static_cast<Eigen::Index>(a);
      out << label.experiment << ',' << label.ai << ',' << label.set << ",all," << steps << ','
          << format_double(profile->sigmas[s]) << ',' << format_double(profile->alphas[a]) << ','
          << format_double(profile->beta(i, j)) << ',' << format_double(profile->nll(i, j)) << '\n';
    }
  }
}

void write_run_posteriors_table(std::ostream& out, const RunLabel& label, const GridPrior& grid,
                                const std::vector<MethodResults>& results, bool write,
                                bool header) {
  if (header) out << "experiment,ai,set,method,subset,n_steps,cell,sigma,alpha,log_posterior\n";
  if (!write) return;
  const std::vector<FieldParameters>& cells = grid.support();
  for (const MethodResults& method : results) {
    const SubsetMetrics& all = method.subsets[static_cast<std::size_t>(Subset::kAll)];
    const Eigen::VectorXd& log_posterior = all.pooled_log_posterior;
    if (log_posterior.size() != static_cast<Eigen::Index>(cells.size())) continue;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      out << label.experiment << ',' << label.ai << ',' << label.set << ',' << method.method
          << ",all," << all.n_steps << ',' << i << ',' << format_double(cells[i].sigma) << ','
          << format_double(cells[i].alpha) << ','
          << format_double(log_posterior(static_cast<Eigen::Index>(i))) << '\n';
    }
  }
}

}  // namespace abcirl
