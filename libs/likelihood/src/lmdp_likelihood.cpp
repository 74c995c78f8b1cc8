#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "weight_solver.h"
#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/numerics/fast_exp.h>
#include <abcirl/numerics/isa_dispatch.h>
#include <abcirl/numerics/lane_sum.h>

namespace abcirl {
namespace {

// The per-step kernels below are the NLL's hot loops: 360 boundary states per step, a few
// passes each, written as plain loops with `omp simd` (compiled with -fopenmp-simd, no OpenMP
// runtime) so that the compiler vectorises them, the exp included (fast_exp.h). Sums go
// through 8 lane partials added in a fixed order (lane_sum.h), so they do not depend on the vector
// width; fast_exp's FMAs still make the last bits depend on the target (fast_exp.h).

// The log-sum-exps below skip blocks of boundary states that cannot move the sum. A state
// whose exponent lies more than 60 ln 2 below the largest weighs less than 2^-60 of it, so all
// of them together move the sum (which is at least 1) by less than 360 * 2^-60 = 3e-16, below
// the rounding of adding 360 terms. At the betas the fits reach (hundreds to thousands) most
// states are that far down, and they sit in arcs of neighbouring headings (the fields are
// smooth in b), so whole blocks of 8 drop out: at the AI 1 optimum (beta 6760) 19% of the
// states are kept (docs/performance.md). A block with one state above the threshold is
// computed whole, exactly as without skipping.
constexpr double kNegligibleExponent = 60.0 * std::numbers::ln2;
constexpr int kBlockSize = 8;
constexpr int kBlockCount = kHeadingCount / kBlockSize;
static_assert(kHeadingCount % kBlockSize == 0);

// One step's exponents -(w_r r[b] + w_g g[b]), their largest value and the first state that
// attains it, and the blocks (first state / kBlockSize, in increasing order) with at least one
// exponent above top - 60 ln 2; the block of the largest exponent is always among them.
struct StepExponents {
  alignas(64) std::array<double, kHeadingCount> value;
  double top = 0.0;
  int top_state = 0;
  std::array<int, kBlockCount> kept;
  int kept_count = 0;
};

// `find_top_state`: also find StepExponents::top_state (only the moments need it).
template <bool find_top_state = false>
ABCIRL_KERNEL_BODY void form_exponents(const double* __restrict repulsive,
                                       const double* __restrict attractive,
                                       const LmdpWeights& weights, StepExponents& exponents) {
  const double w_r = weights(0);
  const double w_g = weights(1);
  double* __restrict value = exponents.value.data();
  // The exponents as lmdp_exponent() forms them, and their maximum in one pass, the maximum kept
  // per lane (vertical, a plain select so that it vectorises) and reduced once at the end: a
  // maximum is exact in any order.
  alignas(64) std::array<double, kBlockSize> lane_top;
#pragma omp simd
  for (int lane = 0; lane < kBlockSize; ++lane) {
    value[lane] = -(w_r * repulsive[lane] + w_g * attractive[lane]);
    lane_top[static_cast<std::size_t>(lane)] = value[lane];
  }
  for (int first = kBlockSize; first < kHeadingCount; first += kBlockSize) {
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const double v = -(w_r * repulsive[first + lane] + w_g * attractive[first + lane]);
      value[first + lane] = v;
      const auto l = static_cast<std::size_t>(lane);
      lane_top[l] = v > lane_top[l] ? v : lane_top[l];
    }
  }
  double top = lane_top[0];
  for (const double candidate : lane_top) top = std::max(top, candidate);
  exponents.top = top;
  // Which blocks hold a state above the threshold: one byte per state from a vectorised
  // comparison, then one 8-byte word per block (no per-block horizontal maximum).
  const double threshold = top - kNegligibleExponent;
  alignas(64) std::array<unsigned char, kHeadingCount> above;
#pragma omp simd
  for (int b = 0; b < kHeadingCount; ++b) {
    above[static_cast<std::size_t>(b)] = value[b] > threshold ? 1 : 0;
  }
  // Branch-free: an index that is not kept is overwritten by the next one.
  exponents.kept_count = 0;
  for (int k = 0; k < kBlockCount; ++k) {
    std::uint64_t word = 0;
    std::memcpy(&word, above.data() + k * kBlockSize, sizeof word);
    exponents.kept[static_cast<std::size_t>(exponents.kept_count)] = k;
    exponents.kept_count += word != 0 ? 1 : 0;
  }
  if constexpr (!find_top_state) return;
  // The first state attaining the maximum (it lies in a kept block).
  exponents.top_state = 0;
  for (int n = 0; n < exponents.kept_count; ++n) {
    const int first = exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
    int found = -1;
    for (int lane = 0; lane < kBlockSize && found < 0; ++lane) {
      if (value[first + lane] == top) found = first + lane;
    }
    if (found >= 0) {
      exponents.top_state = found;
      break;
    }
  }
}

// exp(value[b] - top) for one lane, exponents at or below top - 708 clamped there (their
// weight 3e-308 cannot move a sum that is at least 1).
ABCIRL_KERNEL_BODY double shifted_exp(double value, double top) {
  return fast_math::fast_exp(std::max(value - top, fast_math::kFastExpFloor));
}

// In the kept blocks, value[b] <- exp(value[b] - top); returns their sum. Other blocks are left
// as they are.
inline double exponentiate(StepExponents& exponents) {
  alignas(64) std::array<double, kBlockSize> partial{};
  const double top = exponents.top;
  for (int n = 0; n < exponents.kept_count; ++n) {
    double* __restrict block =
        exponents.value.data() + exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const double weight = shifted_exp(block[lane], top);
      block[lane] = weight;
      partial[static_cast<std::size_t>(lane)] += weight;
    }
  }
  return lane_sum(partial);
}

// The same sum without storing the weights.
inline double sum_exponentials(const StepExponents& exponents) {
  alignas(64) std::array<double, kBlockSize> partial{};
  const double top = exponents.top;
  for (int n = 0; n < exponents.kept_count; ++n) {
    const double* __restrict block =
        exponents.value.data() + exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      partial[static_cast<std::size_t>(lane)] += shifted_exp(block[lane], top);
    }
  }
  return lane_sum(partial);
}

// NLL_t = log sum_b exp(-(w . c_b)) for one step's offsets c_b (c = 0 at the observed state, so
// the largest exponent is >= 0 and the sum is >= 1).
double step_nll(const double* repulsive, const double* attractive, const LmdpWeights& weights) {
  StepExponents exponents;
  form_exponents(repulsive, attractive, weights, exponents);
  return exponents.top + std::log(sum_exponentials(exponents));
}

// Adds one step's NLL, gradient -E[c] and Hessian Cov[c] (upper triangle) to `result`, over the
// kept blocks, and returns the step's own NLL and gradient. One pass forms the weights and
// every moment about the policy's mode c* (the state of the largest exponent): Cov = E[(c -
// c*)(c - c*)'] - m m' with m = E[c - c*]. Centred at the mode, the moments stay precise when
// the policy is concentrated away from the observed state (m is then small against the
// spread it is subtracted from), where moments about the observed state would cancel.
ABCIRL_KERNEL_BODY void accumulate_step(const double* __restrict repulsive,
                                        const double* __restrict attractive,
                                        const LmdpWeights& weights, NllEvaluation& result,
                                        double& step_nll_out, Eigen::Vector2d& step_gradient_out) {
  StepExponents exponents;
  form_exponents</*find_top_state=*/true>(repulsive, attractive, weights, exponents);
  const double top = exponents.top;
  const double mode_repulsive = repulsive[exponents.top_state];
  const double mode_attractive = attractive[exponents.top_state];
  alignas(64) std::array<double, kBlockSize> s0{};
  alignas(64) std::array<double, kBlockSize> sr{};
  alignas(64) std::array<double, kBlockSize> sg{};
  alignas(64) std::array<double, kBlockSize> rr{};
  alignas(64) std::array<double, kBlockSize> rg{};
  alignas(64) std::array<double, kBlockSize> gg{};
  const double* __restrict value = exponents.value.data();
  for (int n = 0; n < exponents.kept_count; ++n) {
    const int first = exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const int b = first + lane;
      const auto l = static_cast<std::size_t>(lane);
      const double weight = shifted_exp(value[b], top);
      const double dr = repulsive[b] - mode_repulsive;
      const double dg = attractive[b] - mode_attractive;
      const double weighted_r = weight * dr;
      const double weighted_g = weight * dg;
      s0[l] += weight;
      sr[l] += weighted_r;
      sg[l] += weighted_g;
      // Fused where the target has FMA (as in fast_exp.h): one rounding and one instruction
      // fewer per moment.
      rr[l] = fast_math::multiply_add(weighted_r, dr, rr[l]);
      rg[l] = fast_math::multiply_add(weighted_r, dg, rg[l]);
      gg[l] = fast_math::multiply_add(weighted_g, dg, gg[l]);
    }
  }
  const double total = lane_sum(s0);
  const double shift_repulsive = lane_sum(sr) / total;
  const double shift_attractive = lane_sum(sg) / total;
  step_nll_out = top + std::log(total);
  step_gradient_out =
      Eigen::Vector2d(-(mode_repulsive + shift_repulsive), -(mode_attractive + shift_attractive));
  result.nll += step_nll_out;
  result.gradient += step_gradient_out;
  result.hessian(0, 0) += lane_sum(rr) / total - shift_repulsive * shift_repulsive;
  result.hessian(0, 1) += lane_sum(rg) / total - shift_repulsive * shift_attractive;
  result.hessian(1, 1) += lane_sum(gg) / total - shift_attractive * shift_attractive;
}

// LikelihoodData::evaluate's loop over the columns (offsets 360 doubles a column), in the
// build's instruction set and in AVX-512 where the CPU runs it: the same bits
// (isa_dispatch.h), the double kernels' lanes 8 wide instead of 4.
ABCIRL_KERNEL_BODY void evaluate_columns_body(const double* repulsive, const double* attractive,
                                              std::span<const int> columns,
                                              const LmdpWeights& weights, NllEvaluation& result) {
  double step_value = 0.0;
  Eigen::Vector2d step_gradient;
  for (const int j : columns) {
    const auto offset = static_cast<std::ptrdiff_t>(j) * kHeadingCount;
    accumulate_step(repulsive + offset, attractive + offset, weights, result, step_value,
                    step_gradient);
  }
}

void evaluate_columns_baseline(const double* repulsive, const double* attractive,
                               std::span<const int> columns, const LmdpWeights& weights,
                               NllEvaluation& result) {
  evaluate_columns_body(repulsive, attractive, columns, weights, result);
}

ABCIRL_TARGET_AVX512 void evaluate_columns_avx512(const double* repulsive, const double* attractive,
                                                  std::span<const int> columns,
                                                  const LmdpWeights& weights,
                                                  NllEvaluation& result) {
  evaluate_columns_body(repulsive, attractive, columns, weights, result);
}

void check_fields(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                  const Eigen::Ref<const Eigen::VectorXd>& attractive) {
  if (repulsive.size() != kHeadingCount || attractive.size() != kHeadingCount) {
    throw std::invalid_argument("LMDP policy: fields must have 360 boundary states");
  }
}

}  // namespace

void lmdp_log_policy(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                     const Eigen::Ref<const Eigen::VectorXd>& attractive,
                     const LmdpWeights& weights, Eigen::VectorXd& log_policy) {
  check_fields(repulsive, attractive);
  StepExponents exponents;
  form_exponents(repulsive.data(), attractive.data(), weights, exponents);
  log_policy.resize(kHeadingCount);
  for (int b = 0; b < kHeadingCount; ++b) log_policy(b) = exponents.value[b] - exponents.top;
  log_policy.array() -= std::log(exponentiate(exponents));
}

LmdpNormaliser lmdp_normaliser(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                               const Eigen::Ref<const Eigen::VectorXd>& attractive,
                               const LmdpWeights& weights) {
  check_fields(repulsive, attractive);
  StepExponents exponents;
  form_exponents(repulsive.data(), attractive.data(), weights, exponents);
  return {exponents.top, std::log(sum_exponentials(exponents))};
}

LmdpNormaliser lmdp_add_policy(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                               const Eigen::Ref<const Eigen::VectorXd>& attractive,
                               const LmdpWeights& weights, double scale, double* accumulator) {
  check_fields(repulsive, attractive);
  StepExponents exponents;
  form_exponents(repulsive.data(), attractive.data(), weights, exponents);
  const double sum = exponentiate(exponents);  // the kept blocks now hold their weights
  const double factor = scale / sum;
  for (int n = 0; n < exponents.kept_count; ++n) {
    const int first = exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      accumulator[first + lane] += factor * exponents.value[static_cast<std::size_t>(first + lane)];
    }
  }
  return {exponents.top, std::log(sum)};
}

double lmdp_log_probability(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                            const Eigen::Ref<const Eigen::VectorXd>& attractive,
                            const LmdpWeights& weights, int heading) {
  if (heading < 1 || heading > kHeadingCount) {
    throw std::invalid_argument("LMDP policy: heading " + std::to_string(heading) +
                                " outside 1..360");
  }
  const LmdpNormaliser normaliser = lmdp_normaliser(repulsive, attractive, weights);
  const auto b = static_cast<Eigen::Index>(heading - 1);
  return (lmdp_exponent(repulsive(b), attractive(b), weights) - normaliser.top) -
         normaliser.log_sum;
}

void check_fit_steps(std::size_t steps, const char* what) {
  if (steps > static_cast<std::size_t>(kMaxFitSteps)) {
    throw InputError(describe_bad_value(
        what, "steps", std::to_string(steps),
        "at most " + std::to_string(kMaxFitSteps) +
            " (the likelihood fit's limit, which bounds its memory; docs/performance.md)"));
  }
}

namespace {

// The weights exp(-beta (u(b) - lowest)) of one decision's values, in the blocks of 8 states
// that hold one whose value lies within 60 ln 2 / beta of the least (a state just beyond that
// weighs 2^-60 of the least one's, so the bound needs no exactness and is one compare): the
// weights into `weight` and the blocks into `kept` (others untouched), and their sum through
// 8 lane partials in block order. Every log probability and policy of values is formed from
// these, so a forecast's mixture and a step's log likelihood share the same normaliser bits.
struct ValueWeights {
  alignas(64) std::array<double, kHeadingCount> weight;
  std::array<int, kBlockCount> kept;
  int kept_count = 0;
  double sum = 0.0;
};

ABCIRL_KERNEL_BODY void form_value_weights(const double* __restrict values, double lowest,
                                           double beta, ValueWeights& out) {
  const double reach = lowest + kNegligibleExponent / beta;
  alignas(64) std::array<unsigned char, kHeadingCount> near;
#pragma omp simd
  for (int b = 0; b < kHeadingCount; ++b) {
    near[static_cast<std::size_t>(b)] = values[b] <= reach ? 1 : 0;
  }
  alignas(64) std::array<double, kBlockSize> partial{};
  out.kept_count = 0;
  for (int k = 0; k < kBlockCount; ++k) {
    std::uint64_t word = 0;
    std::memcpy(&word, near.data() + k * kBlockSize, sizeof word);
    if (word == 0) continue;
    out.kept[static_cast<std::size_t>(out.kept_count++)] = k;
    const double* __restrict block = values + k * kBlockSize;
    double* __restrict weight = out.weight.data() + k * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      weight[lane] =
          fast_math::fast_exp(std::max(-beta * (block[lane] - lowest), fast_math::kFastExpFloor));
      partial[static_cast<std::size_t>(lane)] += weight[lane];
    }
  }
  out.sum = lane_sum(partial);
}

// The policies of values, in the build's instruction set and in AVX-512 where the CPU runs
// it: the same bits (isa_dispatch.h). The forecast and the per-step posterior of the
// likelihood scheme call them for every cell at every step.
ABCIRL_KERNEL_BODY double log_sum_of_values_body(const double* values, double lowest, double beta) {
  ValueWeights weights;
  form_value_weights(values, lowest, beta, weights);
  return std::log(weights.sum);
}

ABCIRL_KERNEL_BODY double add_policy_of_values_body(const double* values, double lowest,
                                                    double beta, double scale,
                                                    double* accumulator) {
  ValueWeights weights;
  form_value_weights(values, lowest, beta, weights);
  const double factor = scale / weights.sum;
  for (int n = 0; n < weights.kept_count; ++n) {
    const int first = weights.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      accumulator[first + lane] += factor * weights.weight[static_cast<std::size_t>(first + lane)];
    }
  }
  return std::log(weights.sum);
}

double log_sum_of_values_baseline(const double* values, double lowest, double beta) {
  return log_sum_of_values_body(values, lowest, beta);
}

ABCIRL_TARGET_AVX512 double log_sum_of_values_avx512(const double* values, double lowest,
                                                     double beta) {
  return log_sum_of_values_body(values, lowest, beta);
}

double add_policy_of_values_baseline(const double* values, double lowest, double beta, double scale,
                                     double* accumulator) {
  return add_policy_of_values_body(values, lowest, beta, scale, accumulator);
}

ABCIRL_TARGET_AVX512 double add_policy_of_values_avx512(const double* values, double lowest,
                                                        double beta, double scale,
                                                        double* accumulator) {
  return add_policy_of_values_body(values, lowest, beta, scale, accumulator);
}

}  // namespace

double lmdp_log_sum_of_values(const double* values, double lowest, double beta) {
  return cpu_runs_avx512_variant() ? log_sum_of_values_avx512(values, lowest, beta)
                                   : log_sum_of_values_baseline(values, lowest, beta);
}

double lmdp_log_probability_of_values(const double* values, double lowest, double beta,
                                      int heading) {
  return lmdp_log_probability_of_values(values, lowest, beta, heading,
                                        lmdp_log_sum_of_values(values, lowest, beta));
}

double lmdp_add_policy_of_values(const double* values, double lowest, double beta, double scale,
                                 double* accumulator) {
  return cpu_runs_avx512_variant()
             ? add_policy_of_values_avx512(values, lowest, beta, scale, accumulator)
             : add_policy_of_values_baseline(values, lowest, beta, scale, accumulator);
}

LikelihoodData::LikelihoodData(const Trajectory& trajectory, std::span<const int> steps,
                               FieldEvaluation field_evaluation, double cutoff_exponent)
    : trajectory_(&trajectory),
      steps_(steps.begin(), steps.end()),
      field_evaluation_(field_evaluation),
      cutoff_exponent_(cutoff_exponent),
      sigma_(std::numeric_limits<double>::quiet_NaN()) {
  check_fit_steps(steps_.size(), "likelihood data");
  if (trajectory.obstacles.size() != trajectory.transitions.size()) {
    throw InputError(describe_bad_value(
        "likelihood data", "trajectory.obstacles",
        std::to_string(trajectory.obstacles.size()) + " entries",
        "one per transition (" + std::to_string(trajectory.transitions.size()) + ")"));
  }
  // Only the attractive field: an evaluator without sigmas computes g and nothing else.
  const BoundaryFieldEvaluator goal_distance({}, FieldEvaluation::kReference);
  BoundaryFields fields;
  headings_.reserve(steps_.size());
  attractive_.resize(kHeadingCount, static_cast<Eigen::Index>(steps_.size()));
  for (std::size_t j = 0; j < steps_.size(); ++j) {
    const int index = steps_[j];
    if (index < 0 || index >= trajectory.size()) {
      throw InputError(describe_bad_value("likelihood data", "step index", std::to_string(index),
                                          "0.." + std::to_string(trajectory.size() - 1)));
    }
    const Transition& step = trajectory.transitions[static_cast<std::size_t>(index)];
    if (step.heading < 1 || step.heading > kHeadingCount) {
      throw InputError(describe_bad_value("likelihood data, step " + std::to_string(index),
                                          "heading", std::to_string(step.heading), "1..360"));
    }
    headings_.push_back(step.heading);
    goal_distance.evaluate(step.position, trajectory.obstacles[static_cast<std::size_t>(index)],
                           step.goal, fields);
    attractive_.col(static_cast<Eigen::Index>(j)) =
        fields.attractive.array() - fields.attractive(step.heading - 1);
  }
}

long long LikelihoodData::set_sigma(double sigma) { return set_sigma(sigma, all_columns()); }

long long LikelihoodData::set_sigma(double sigma, std::span<const int> columns) {
  const BoundaryFieldEvaluator evaluator({sigma}, field_evaluation_, cutoff_exponent_);
  BoundaryFields fields;
  long long terms = 0;
  // Allocated once, at the first sigma: a fit evaluates dozens, and reallocating 360 x n
  // doubles each time costs page faults, not arithmetic.
  repulsive_.resize(kHeadingCount, static_cast<Eigen::Index>(steps_.size()));
  for (const int j : columns) {
    const auto index = static_cast<std::size_t>(steps_[static_cast<std::size_t>(j)]);
    const Transition& step = trajectory_->transitions[index];
    terms += evaluator.evaluate_repulsive(step.position, trajectory_->obstacles[index], fields);
    repulsive_.col(j) = fields.repulsive.col(0).array() -
                        fields.repulsive(headings_[static_cast<std::size_t>(j)] - 1, 0);
  }
  sigma_ = sigma;
  return terms;
}

std::vector<int> LikelihoodData::all_columns() const {
  std::vector<int> columns(steps_.size());
  for (std::size_t j = 0; j < columns.size(); ++j) columns[j] = static_cast<int>(j);
  return columns;
}

double LikelihoodData::nll(const LmdpWeights& weights) const { return nll(weights, all_columns()); }

NllEvaluation LikelihoodData::evaluate(const LmdpWeights& weights) const {
  return evaluate(weights, all_columns());
}

double LikelihoodData::nll(const LmdpWeights& weights, std::span<const int> columns) const {
  if (std::isnan(sigma_)) throw std::logic_error("LikelihoodData::nll before set_sigma");
  double total = 0.0;
  for (const int j : columns) {
    total += step_nll(repulsive_.col(j).data(), attractive_.col(j).data(), weights);
  }
  return total;
}

NllEvaluation LikelihoodData::evaluate(const LmdpWeights& weights,
                                       std::span<const int> columns) const {
  if (std::isnan(sigma_)) throw std::logic_error("LikelihoodData::evaluate before set_sigma");
  NllEvaluation result;
  if (cpu_runs_avx512_variant()) {
    evaluate_columns_avx512(repulsive_.data(), attractive_.data(), columns, weights, result);
  } else {
    evaluate_columns_baseline(repulsive_.data(), attractive_.data(), columns, weights, result);
  }
  result.hessian(1, 0) = result.hessian(0, 1);
  return result;
}

void LikelihoodData::step_terms(const LmdpWeights& weights, std::span<const int> columns,
                                Eigen::VectorXd& nll, Eigen::Matrix2Xd* gradient) const {
  if (std::isnan(sigma_)) throw std::logic_error("LikelihoodData::step_terms before set_sigma");
  const auto count = static_cast<Eigen::Index>(columns.size());
  nll.resize(count);
  if (gradient != nullptr) gradient->resize(2, count);
  NllEvaluation ignored;
  Eigen::Vector2d step_gradient;
  for (Eigen::Index k = 0; k < count; ++k) {
    const int j = columns[static_cast<std::size_t>(k)];
    if (gradient != nullptr) {
      accumulate_step(repulsive_.col(j).data(), attractive_.col(j).data(), weights, ignored, nll(k),
                      step_gradient);
      gradient->col(k) = step_gradient;
    } else {
      nll(k) = step_nll(repulsive_.col(j).data(), attractive_.col(j).data(), weights);
    }
  }
}

LmdpWeights project_weights(const LmdpWeights& weights, const WeightBounds& bounds) {
  const double beta = weights.sum();
  const double alpha = beta > 0.0 && std::isfinite(beta) ? weights(0) / beta : 0.5;
  return lmdp_weights(
      std::clamp(alpha, bounds.alpha_min, bounds.alpha_max),
      std::clamp(std::isfinite(beta) ? beta : bounds.beta_max, bounds.beta_min, bounds.beta_max));
}

WeightFit fit_weights(const LikelihoodData& data, const WeightBounds& bounds,
                      const LmdpWeights& start, const WeightSolverOptions& options) {
  return fit_weights(data, data.all_columns(), bounds, start, options);
}

WeightFit fit_weights(const LikelihoodData& data, std::span<const int> columns,
                      const WeightBounds& bounds, const LmdpWeights& start,
                      const WeightSolverOptions& options) {
  return solve_weights(data, columns, bounds, start, options);
}

}  // namespace abcirl
