#pragma once

#include <span>
#include <vector>

#include <abcirl/controllers/fields.h>
#include <abcirl/likelihood/reference_posterior.h>

namespace abcirl {

/// reference_posterior()'s Laplace integral over beta set against a brute-force one: on the
/// bins that hold all but 1e-4 of the reference's mass (the heaviest 200 at most), along each bin's
/// central ray w = beta (alpha, 1 - alpha), Laplace's closed form (laplace_ray_log_integral) beside
/// the integral over log beta of exp(-NLL) by the trapezoid rule on 11 points 1.2 standard
/// deviations of log beta apart, centred on the ray's exact mode, every point an exact NLL. Both
/// are spread over sigma by the reference's rule (sigma_row_masses), so the two bin
/// distributions differ by the integral over beta alone. (One ray a bin, where the reference
/// takes 8, keeps the check to a few thousand NLL evaluations a run.)
struct ReferenceCheck {
  double total_variation = 0.0;       ///< between the two bin distributions
  FieldParameters mean_difference{};  ///< Laplace minus brute force, posterior means
  FieldParameters sd_difference{};    ///< Laplace minus brute force, posterior sds
  int bins = 0;                       ///< bins integrated by brute force
  long long evaluations = 0;          ///< exact NLL evaluations
  Eigen::MatrixXd brute_force;        ///< the brute-force bin distribution
};

/// `laplace` is reference_posterior(trajectory, steps, sigmas, alphas, options); it chooses
/// the bins.
ReferenceCheck check_reference_posterior(const Trajectory& trajectory, std::span<const int> steps,
                                         const std::vector<double>& sigmas,
                                         const std::vector<double>& alphas,
                                         const ReferencePosterior& laplace,
                                         const ReferenceOptions& options = {});

}  // namespace abcirl
