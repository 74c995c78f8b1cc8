#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include <abcirl/controllers/fields.h>
#include <abcirl/world/trajectory.h>

namespace abcirl::testing {

/// AI 1, Experiment 1, obstacle set 1 (docs/model.md 3 and 6): the APF controller (sigma 0.55,
/// alpha 0.72) alone, simulated once and shared by the tests.
const Trajectory& ai1_run();

/// u = (draw >> 11) * 2^-53, the portable uniform of docs/model.md 1.
double portable_uniform(std::mt19937_64& generator);

/// A heading drawn from a normalised log policy (row h - 1 = heading h) by inverting its CDF at
/// one portable_uniform draw.
int draw_heading(const Eigen::VectorXd& log_policy, std::mt19937_64& generator);

/// The first `count` steps of ai1_run().
Trajectory first_steps(int count);

/// `count` step indices spread evenly over 0 .. total - 1.
std::vector<int> spread_steps(int count, int total);

/// A trajectory of the decisions `steps` of `run` (same positions, goals and obstacles) whose
/// headings are drawn from the LMDP's own policy pi(b | x) of docs/model.md 6 at (theta, beta), by
/// inverting its CDF at portable_uniform draws of std::mt19937_64 seeded with `seed`.
Trajectory resample_headings(const Trajectory& run, const std::vector<int>& steps,
                             const FieldParameters& theta, double beta, std::uint64_t seed);

}  // namespace abcirl::testing
