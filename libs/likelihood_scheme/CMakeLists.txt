# abcirl::likelihood_scheme: the adapter between the likelihood baseline and ABC, the per-step
# likelihood posterior of docs/model.md 6 as the ABC scheme "likelihood" and its registration
# (register_likelihood_methods). The only library that depends on both abc and likelihood for
# the scheme interface; experiments/ links it.
abcirl_add_library(likelihood_scheme
  SOURCES src/likelihood_scheme.cpp
  PUBLIC abcirl::abc abcirl::likelihood
  PRIVATE abcirl::numerics)
