# abcirl::numerics: numeric helpers with no model in them, shared by the libraries above: the
# vectorisable exponentials of the hot loops (fast_exp.h), log-sum-exp and the normalisation
# of log weights, and the fixed-order sum of lane partials. Needs Eigen and nothing of abcirl.
abcirl_add_library(numerics SOURCES src/log_sum_exp.cpp PUBLIC Eigen3::Eigen)
