# abcirl::abc: priors, kernels, schemes and the per-step inference loop (docs/model.md 4). Kernels and
# schemes are one file each under src/kernels and src/schemes (picked up by the glob below) plus
# one registration line in src/builtin_methods.cpp; see docs/extending.md.
file(GLOB abc_sources CONFIGURE_DEPENDS src/*.cpp src/kernels/*.cpp src/schemes/*.cpp)
abcirl_add_library(abc
  SOURCES ${abc_sources}
  PUBLIC abcirl::controllers
  PRIVATE abcirl::numerics Boost::headers)
