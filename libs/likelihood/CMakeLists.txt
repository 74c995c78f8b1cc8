# abcirl::likelihood: the likelihood IRL baseline of Dvijotham & Todorov 2010 (docs/model.md 6): the
# LMDP negative log-likelihood with its derivatives, the pooled maximum-likelihood fit (NLopt
# over sigma, a convex Newton solve in the weights), the run's fits, the LMDP policy and the
# reference posterior. It knows nothing of ABC: the per-step likelihood posterior as an ABC
# scheme is libs/likelihood_scheme. NLopt stays PRIVATE: no public header includes it.
abcirl_add_library(likelihood
  SOURCES src/lmdp_likelihood.cpp src/scan_data.cpp src/long_run_covariance.cpp src/pooled_mle.cpp
          src/ray_beta.cpp src/run_fits.cpp src/lmdp_policy.cpp src/reference_posterior.cpp
          src/apf_reference_posterior.cpp src/reference_check.cpp src/profile_grid.cpp
  PUBLIC abcirl::controllers
  PRIVATE abcirl::numerics NLopt::nlopt)
# The NLL's per-step loops use `omp simd` reductions (src/lmdp_likelihood.cpp): -fopenmp-simd
# lets the compiler vectorise them and links no OpenMP runtime.
target_compile_options(abcirl_likelihood PRIVATE -fopenmp-simd)
