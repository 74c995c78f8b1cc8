# abcirl::switching: who is in control. A hidden controller c_t in {primary, secondary} with an
# engaged-steps or HMM dwell, LMDP or ABC-kernel emissions, forward-backward, Viterbi and EM
# without labels (docs/switching.md). Depends on abc (its per-step evidence, StepEvidence) and
# likelihood (the LMDP NLL), not on the likelihood scheme; only experiments/ depends on it.
abcirl_add_library(switching
  SOURCES src/chain.cpp src/weighted_lmdp.cpp src/switching_fit.cpp src/attribution.cpp
  PUBLIC abcirl::abc abcirl::likelihood
  PRIVATE abcirl::numerics)
# The LMDP stage's per-step loops use `omp simd` (src/weighted_lmdp.cpp), as the likelihood's.
target_compile_options(abcirl_switching PRIVATE -fopenmp-simd)
