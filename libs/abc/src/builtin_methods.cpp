#include <limits>
#include <mutex>

#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/fitted_exponential_scheme.h>
#include <abcirl/abc/grid_scheme.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/abc/smc_scheme.h>
#include <abcirl/abc/smc_subsample_scheme.h>
#include <abcirl/abc/windowed_scheme.h>

namespace abcirl {

namespace {

// The parameters the "smc" scheme reads from its spec (SmcOptions' defaults where absent).
std::unique_ptr<Scheme> make_smc_scheme(const Spec& spec, const std::string& kernel) {
  SmcOptions options;
  options.particles = spec.integer("particles", options.particles, 2, kMaxSmcParticles);
  options.spacing = spec.number("spacing", options.spacing, 0.0, 100.0, true);
  options.moves = spec.integer("moves", options.moves, 0, 1000);
  options.shown = spec.integer("shown", options.shown, 1, 100000);
  options.ess_fraction = spec.number("ess", options.ess_fraction, 0.0, 0.99, true);
  options.seed = static_cast<std::uint64_t>(spec.integer("seed", 1, 0, 2147483647));
  return std::make_unique<SmcScheme>(KernelRegistry::instance().create(kernel, spec.what()),
                                     options);
}

// The parameters the "smc-subsample" scheme reads from its spec.
std::unique_ptr<Scheme> make_smc_subsample_scheme(const Spec& spec, const std::string& kernel) {
  SmcSubsampleOptions options;
  options.particles = spec.integer("particles", options.particles, 2, kMaxSmcSubsampleParticles);
  options.data_steps = spec.integer("steps", options.data_steps, 1, 1000000);
  options.moves = spec.integer("moves", options.moves, 0, 1000);
  options.shown = spec.integer("shown", options.shown, 1, 100000);
  options.ess_fraction = spec.number("ess", options.ess_fraction, 0.0, 0.99, true);
  options.seed = static_cast<std::uint64_t>(spec.integer("seed", 1, 0, 2147483647));
  return std::make_unique<SmcSubsampleScheme>(
      KernelRegistry::instance().create(kernel, spec.what()), options);
}

void register_builtin_kernels(KernelRegistry& kernels) {
  kernels.add("exponential", "log w = -gamma d (report eq. 6); gamma > 0, default 10",
              [](const Spec& spec) {
                return std::make_unique<ExponentialKernel>(
                    spec.number("gamma", 10.0, 0.0, std::numeric_limits<double>::max(), true));
              });
  // The bandwidth multiple c of the Gaussian kernels serves the bandwidth study; c = 1 is
  // the kernel as docs/model.md 4 defines it. It enters the label only when given, so the
  // study's kernels keep their labels "gaussian" and "gaussian-variance";
  // "gaussian:bandwidth=1" is the same kernel under a longer label.
  const auto bandwidth = [](const Spec& spec) {
    return spec.optional_number("bandwidth", 1.0, 0.0, 1e6, true);
  };
  kernels.add(
      "gaussian",
      "log w = -d^2 / (c s), s = sd of the step's distances (report eq. 5); "
      "bandwidth c > 0, default 1",
      [bandwidth](const Spec& spec) { return std::make_unique<GaussianKernel>(bandwidth(spec)); });
  kernels.add("gaussian-variance",
              "log w = -d^2 / (2 (c s)^2), the textbook Gaussian; bandwidth c > 0, default 1",
              [bandwidth](const Spec& spec) {
                return std::make_unique<GaussianVarianceKernel>(bandwidth(spec));
              });
}

void register_builtin_schemes(SchemeRegistry& schemes) {
  schemes.add(
      "grid", "the study's per-step grid ABC (docs/model.md 4)", "grid", true,
      [](const Spec& spec, const std::string& kernel) {
        return std::make_unique<GridScheme>(KernelRegistry::instance().create(kernel, spec.what()));
      });
  // A variant of the study's scheme: the default list pairs it with the study's kernels only,
  // so a newly registered kernel joins that list once, as "grid/<kernel>" (docs/extending.md).
  schemes.add("windowed", "grid ABC over the last w steps; w = 1 is 'grid'", "windowed:w=5", true,
              [](const Spec& spec, const std::string& kernel) {
                const int window = spec.integer("w", 5, 1, 100000);
                return std::make_unique<WindowedScheme>(
                    KernelRegistry::instance().create(kernel, spec.what()), window);
              },
              {"exponential", "gaussian", "gaussian-variance"});
  schemes.add("fitted-exponential",
              "grid ABC, exponential kernel with gamma fitted by maximum likelihood on the "
              "steps before each checkpoint (first, first*growth, ...)",
              "fitted-exponential", false, [](const Spec& spec, const std::string&) {
                return std::make_unique<FittedExponentialScheme>(
                    spec.integer("first", 50, 1, 1000000), spec.integer("growth", 4, 2, 1000));
              });
  // The whole run as data (docs/model.md 4); its cost is the sigma lattice's fields, so the
  // default list runs it with the study's kernel only.
  schemes.add("smc", "ABC-SMC over continuous (sigma, alpha), every step of the run as data", "smc",
              true, make_smc_scheme, {"exponential"});
  // The earlier sampler on D evenly spaced steps scaled by T / D: a different posterior from
  // the whole run's, kept under a label that says so and out of the default list.
  schemes.add("smc-subsample",
              "ABC-SMC over continuous (sigma, alpha) on D evenly spaced steps scaled by T / D "
              "(not the whole run's posterior)",
              "", true, make_smc_subsample_scheme, {"exponential"});
}

}  // namespace

// One line a kernel or scheme (docs/extending.md). The order here is the order of methods in
// the default method list and therefore in every table of the report.
void register_builtin_methods() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_builtin_kernels(KernelRegistry::instance());
    register_builtin_schemes(SchemeRegistry::instance());
  });
}

}  // namespace abcirl
