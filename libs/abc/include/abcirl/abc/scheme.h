#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/forecast.h>
#include <abcirl/abc/prior.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/abc/spec.h>

namespace abcirl {

/// A posterior over parameters after one step: weighted particles, each with the RL heading it
/// predicts for that step. Grid schemes use the prior's support as particles (on_support), so
/// particle i is cell i; a sampler may carry particles of its own.
struct StepPosterior {
  const std::vector<FieldParameters>* particles = nullptr;
  bool on_support = true;
  Eigen::VectorXd log_probability;  ///< normalised: exp() sums to one
  std::vector<int> headings;        ///< RL heading h*_i of each particle at this step
};

/// What a scheme sees of the run as a whole before its first step.
struct RunContext {
  const Trajectory& trajectory;
  const Prior& prior;  ///< the discrete prior whose support the shared evidence covers
  const StepSimulator& simulator;
  /// The continuous prior of samplers whose particles are not cells (the "smc" scheme);
  /// nullptr: such a scheme uses the hull of the grid prior (GridPrior::hull).
  const Prior* continuous_prior = nullptr;
};

/// A run-level posterior as weighted particles, for schemes whose posterior is not a product of
/// per-step posteriors on the support (a sampler fitted to the whole run).
struct RunPosterior {
  std::vector<FieldParameters> particles;
  Eigen::VectorXd log_weights;         ///< normalised importance weights: exp() sums to one
  double effective_sample_size = 0.0;  ///< 1 / sum w^2
};

/// How simulated outcomes become posteriors. Steps arrive in order, so a scheme may keep state
/// across them (a window, a particle population); begin_run may look at the whole trajectory
/// (a pooled fit). The interface assumes neither a grid prior nor a single step. Before each
/// step a scheme forecasts that step's heading (forecast()), so that every method is scored
/// by its own predictive distribution (docs/model.md 5).
/// A scheme has no label of its own: results are labelled with MethodSpec::label(), derived from
/// the specs it was built from.
class Scheme {
 public:
  virtual ~Scheme() = default;
  virtual void begin_run(const RunContext& context) { (void)context; }
  virtual void step(const StepEvidence& evidence, StepPosterior& posterior) = 0;
  /// After the last step: for run-level work that needs every step's evidence (a pooled fit
  /// that reuses the fields the steps carried). Does nothing by default.
  virtual void end_run() {}
  /// Whether step() reads StepEvidence::cell_values (the simulator then keeps them).
  virtual bool uses_cell_values() const { return false; }
  /// The scheme's forecast of the heading of step evidence.index, made before the step is seen
  /// (docs/model.md 5): from the step's evidence without its observation and the scheme's
  /// posterior after the previous step (the prior at the first). run_inference calls it before
  /// step() at every step. `out` may refer to the scheme's state until its next forecast() or
  /// step(). A scheme that fits something in begin_run must say whether that fit sees later
  /// steps.
  virtual void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const = 0;
  /// Per-run facts worth recording (key, value), written beside the results; empty by default.
  virtual std::vector<std::pair<std::string, std::string>> run_facts() const { return {}; }
  /// The scheme's own run-level posterior, after the last step; nullopt (the default) when its
  /// run-level posterior is the pooling of its per-step posteriors on the support.
  virtual std::optional<RunPosterior> run_posterior() const { return std::nullopt; }
};

/// Builds a scheme from its spec and, for schemes that use one, the kernel's canonical text
/// (empty otherwise), already validated: pass it to KernelRegistry::create(kernel, spec.what()).
using SchemeFactory =
    std::function<std::unique_ptr<Scheme>(const Spec& scheme, const std::string& kernel)>;

/// A method label parsed and validated once (SchemeRegistry::parse): the scheme's spec, the
/// kernel's spec, and the canonical label derived from both, the one name of the method in
/// every table. Schemes are built from it, once per run, without parsing text again; the
/// specs' parameters() are the method's typed description (scheme, kernel, each parameter with
/// its value and default), which the results' sidecars carry (docs/formats.md).
class MethodSpec {
 public:
  const Spec& scheme() const { return scheme_; }
  /// The kernel's spec, as KernelRegistry::parse returned it; nullptr for a scheme without one.
  const Spec* kernel_spec() const { return kernel_spec_ ? &*kernel_spec_ : nullptr; }
  /// The kernel's canonical text, e.g. "exponential:gamma=10"; empty for a scheme without one.
  const std::string& kernel() const { return kernel_; }
  /// "scheme[:k=v...][/kernel[:k=v...]]" with every parameter, defaults included, in key order:
  /// "grid/exponential" and "grid/exponential:gamma=10" have the same label.
  const std::string& label() const { return label_; }

 private:
  friend class SchemeRegistry;
  MethodSpec(Spec scheme, std::optional<Spec> kernel_spec, std::string label)
      : scheme_(std::move(scheme)),
        kernel_spec_(std::move(kernel_spec)),
        kernel_(kernel_spec_ ? kernel_spec_->canonical() : std::string()),
        label_(std::move(label)) {}
  Spec scheme_;
  std::optional<Spec> kernel_spec_;
  std::string kernel_;
  std::string label_;
};

/// The labels of `methods`, in order.
std::vector<std::string> method_labels(const std::vector<MethodSpec>& methods);

/// Schemes by name. A method is "scheme[:k=v...][/kernel[:k=v...]]", for example
/// "grid/exponential:gamma=10", "windowed:w=5/gaussian" or "likelihood".
class SchemeRegistry {
 public:
  /// The process-wide registry. Built-in schemes register through register_builtin_methods()
  /// (libs/abc) and register_likelihood_methods() (libs/likelihood_scheme).
  static SchemeRegistry& instance();

  /// `default_spec` is the spec used in the default method list (e.g. "windowed:w=5"); an empty
  /// one keeps the scheme out of that list (it runs only when a label names it).
  /// `default_kernels`, for a kernel-using scheme: the kernels the default list pairs it with,
  /// in order (a costly scheme takes one, a variant of the study's scheme the study's three);
  /// empty pairs it with every registered kernel, so a newly registered kernel joins the
  /// default list once per such scheme (the built-ins register one: "grid").
  void add(const std::string& name, const std::string& summary, const std::string& default_spec,
           bool uses_kernel, SchemeFactory factory, std::vector<std::string> default_kernels = {});
  /// Parses and validates a method label (building the scheme once, so every parameter is
  /// checked); `what` names its source for messages. InputError for an unknown scheme or
  /// kernel, a missing or unexpected kernel, a bad or unknown parameter.
  MethodSpec parse(const std::string& method, const std::string& what) const;
  /// A fresh scheme for one run.
  std::unique_ptr<Scheme> create(const MethodSpec& method) const;
  /// parse() then create(), for callers that hold a label only (tests, benchmarks).
  std::unique_ptr<Scheme> create(const std::string& method, const std::string& what) const;
  /// The canonical labels of every registered scheme with its default spec, each kernel-using
  /// one with its default kernels (every registered kernel when it names none): the methods
  /// `abcirl infer` without --method, and a config without "methods", run.
  std::vector<std::string> default_methods() const;
  std::vector<std::string> names() const;
  const std::string& summary(const std::string& name) const;
  bool contains(const std::string& name) const;

 private:
  struct Entry {
    std::string summary;
    std::string default_spec;
    bool uses_kernel;
    SchemeFactory factory;
    std::vector<std::string> default_kernels;
  };
  using Entries = std::vector<std::pair<std::string, Entry>>;
  Entries entries_;  // registration order
};

/// Registers the kernels and schemes of libs/abc (src/builtin_methods.cpp). Idempotent.
void register_builtin_methods();

}  // namespace abcirl
