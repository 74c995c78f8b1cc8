#pragma once

#include <span>
#include <vector>

#include <abcirl/controllers/fields.h>
#include <abcirl/likelihood/reference_posterior.h>

namespace abcirl {

/// reference_posterior()'s Laplace integral over beta set against a brute-force one on the same
/// bins: along each of its rays w = beta (alpha, 1 - alpha) (the same 8 alpha midpoints a bin),
/// the integral over log beta of exp(-NLL) by the trapezoid rule on 15 points one standard
/// deviation of log beta apart (from the Laplace curvature), centred on the exact mode of the
/// ray, every point an exact NLL. Bins whose Laplace log mass lies more than 25 nats below the
/// largest are left to Laplace (their mass is below e^-25 of the largest bin's either way,
/// unless Laplace is wrong by that much); the rest of the grid is integrated afresh.
struct ReferenceCheck {
  double total_variation = 0.0;       ///< between the two bin distributions
  FieldParameters mean_difference{};  ///< Laplace minus brute force, posterior means
  FieldParameters sd_difference{};    ///< Laplace minus brute force, posterior sds
  int bins = 0;                       ///< bins integrated by brute force
  long long evaluations = 0;          ///< exact NLL evaluations
};

/// `laplace` is reference_posterior(trajectory, steps, sigmas, alphas, options).
ReferenceCheck check_reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                         const std::vector<double>& sigmas,
                                         const std::vector<double>& alphas,
                                         const ReferencePosterior& laplace,
                                         const ReferenceOptions& options = {});

}  // namespace abcirl
