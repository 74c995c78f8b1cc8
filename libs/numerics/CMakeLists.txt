# abcirl::numerics: numeric helpers with no model in them, shared by the libraries above: the
# vectorisable exponentials of the hot loops (fast_exp.h), the choice of their instruction set at
# run time (isa_dispatch.h), log-sum-exp and the normalisation of log weights, the fixed-order sum
# of lane partials, and sample statistics (quantiles, summaries, correlation). Needs Eigen and
# nothing of abcirl.
abcirl_add_library(numerics
  SOURCES src/isa_dispatch.cpp src/log_sum_exp.cpp src/statistics.cpp
  PUBLIC Eigen3::Eigen)
