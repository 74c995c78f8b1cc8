#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/abc/inference.h>
#include <abcirl/controllers/rl_controller.h>

// What the particle schemes' tests share: runs of the RL controller, a sink that counts, a fit
// through run_inference, the moments of a run posterior and the seed check.
namespace abcirl::testing {

/// Data from the RL controller itself, the simulator of ABC: the model is right.
inline Trajectory rl_run(FieldParameters truth, int steps, std::uint64_t seed) {
  WorldOptions options;
  options.max_transitions = steps;
  RlController controller(truth);
  return simulate(options, generate_obstacle_set(seed), controller);
}

/// Sums each step's probabilities and notes whether any posterior was on the support.
class NullSink : public PosteriorSink {
 public:
  void consume(std::size_t, const StepEvidence&, const StepPosterior& posterior, int) override {
    ++steps;
    total_probability += posterior.log_probability.array().exp().sum();
    on_support = on_support || posterior.on_support;
  }
  int steps = 0;
  double total_probability = 0.0;
  bool on_support = false;
};

inline std::unique_ptr<Scheme> scheme(const std::string& label) {
  register_builtin_methods();
  return SchemeRegistry::instance().create(label, "test");
}

/// The run posterior of `label` on `run` under the grid's hull.
inline RunPosterior fit(const Trajectory& run, const std::string& label,
                        PosteriorSink* sink = nullptr) {
  std::vector<std::unique_ptr<Scheme>> schemes;
  schemes.push_back(scheme(label));
  NullSink own;
  run_inference(run, GridPrior::study_grid(), schemes, FieldEvaluation::kFast, sink ? *sink : own);
  return *schemes.front()->run_posterior();
}

struct Moments {
  FieldParameters mean{0.0, 0.0};
  FieldParameters sd{0.0, 0.0};
};

/// Weighted means and standard deviations of a run posterior's particles.
inline Moments moments(const RunPosterior& posterior) {
  Moments m;
  const Eigen::VectorXd w = posterior.log_weights.array().exp();
  for (std::size_t i = 0; i < posterior.particles.size(); ++i) {
    m.mean.sigma += w(static_cast<Eigen::Index>(i)) * posterior.particles[i].sigma;
    m.mean.alpha += w(static_cast<Eigen::Index>(i)) * posterior.particles[i].alpha;
  }
  for (std::size_t i = 0; i < posterior.particles.size(); ++i) {
    m.sd.sigma +=
        w(static_cast<Eigen::Index>(i)) * std::pow(posterior.particles[i].sigma - m.mean.sigma, 2);
    m.sd.alpha +=
        w(static_cast<Eigen::Index>(i)) * std::pow(posterior.particles[i].alpha - m.mean.alpha, 2);
  }
  m.sd.sigma = std::sqrt(m.sd.sigma);
  m.sd.alpha = std::sqrt(m.sd.alpha);
  return m;
}

/// The seed contract of a particle scheme: `label` fitted alone and twice at once in two threads
/// gives the same particles and weights to the last bit, and `reseeded` (another seed) differs.
inline void expect_same_bytes_per_seed(const Trajectory& run, const std::string& label,
                                       const std::string& reseeded) {
  const RunPosterior alone = fit(run, label);
  RunPosterior first;
  RunPosterior second;
  std::thread a([&] { first = fit(run, label); });
  std::thread b([&] { second = fit(run, label); });
  a.join();
  b.join();
  for (const RunPosterior* other : {&first, &second}) {
    ASSERT_EQ(other->particles.size(), alone.particles.size());
    for (std::size_t i = 0; i < alone.particles.size(); ++i) {
      EXPECT_EQ(other->particles[i].sigma, alone.particles[i].sigma);
      EXPECT_EQ(other->particles[i].alpha, alone.particles[i].alpha);
    }
    EXPECT_EQ(other->log_weights, alone.log_weights);
  }
  EXPECT_NE(fit(run, reseeded).particles.front().sigma, alone.particles.front().sigma);
}

}  // namespace abcirl::testing
