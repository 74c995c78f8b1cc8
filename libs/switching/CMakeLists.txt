# abcirl::switching: who is in control. A hidden controller c_t in {primary, secondary} with an
# engaged-steps or HMM dwell, LMDP or ABC-kernel emissions, forward-backward, Viterbi and EM
# without labels (docs/switching.md). Depends on abc (its per-step evidence, StepEvidence) and
# likelihood (the LMDP NLL), not on the likelihood scheme; only experiments/ depends on it.
abcirl_add_library(switching
  SOURCES src/chain.cpp src/semi_markov.cpp src/takeover_rule.cpp src/kernel_stage.cpp
          src/fixed_rule_em.cpp src/learned_rule_em.cpp src/weighted_lmdp.cpp src/switching_fit.cpp
          src/attribution.cpp
  PUBLIC abcirl::abc abcirl::likelihood
  PRIVATE abcirl::numerics NLopt::nlopt)
# The LMDP stage's per-step loops use `omp simd` (src/weighted_lmdp.cpp), as the likelihood's.
target_compile_options(abcirl_switching PRIVATE -fopenmp-simd)
