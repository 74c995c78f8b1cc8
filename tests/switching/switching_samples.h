#pragma once

#include <cstdint>

#include <abcirl/controllers/fields.h>
#include <abcirl/switching/chain.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/world/trajectory.h>

namespace abcirl::testing {

/// One controller of the switching model: theta and the LMDP's beta.
struct LmdpController {
  FieldParameters theta;
  double beta;
};

/// The states, goals and obstacles of the first `steps` decisions of `run`, with labels drawn
/// from `chain` and each heading drawn from the LMDP policy (docs/model.md 6) of the labelled
/// controller, both from portable uniforms of std::mt19937_64 seeded with `seed`. The labels go
/// into Transition::controller. Positions stay those of `run` (the fields depend on x_t only).
Trajectory sample_switching(const Trajectory& run, int steps, const LmdpController& primary,
                            const LmdpController& secondary, const ChainParameters& chain,
                            std::uint64_t seed);

/// The shared ABC evidence of every step on the study grid, as the inference loop provides it.
SwitchingEvidence grid_evidence(const Trajectory& trajectory);

/// Transition::controller of every step, true = secondary.
std::vector<bool> true_labels(const Trajectory& trajectory);

}  // namespace abcirl::testing
