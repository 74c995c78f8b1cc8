#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "weight_solver.h"
#include <abcirl/core/error.h>
#include <abcirl/likelihood/scan_data.h>
#include <abcirl/numerics/fast_exp.h>
#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

// The single-precision counterparts of lmdp_likelihood.cpp's kernels (see there for the
// blocks and the centring at the mode). A block of 8 floats is one AVX2 register. States more
// than 40 ln 2 below the largest exponent weigh less than 2^-40 of it each, 3.3e-10 of the
// step's sum together: far below the float rounding of the sum (6e-8).
constexpr float kNegligibleExponent = 40.0f * std::numbers::ln2_v<float>;
constexpr int kBlockSize = 8;
constexpr int kBlockCount = kHeadingCount / kBlockSize;
static_assert(kHeadingCount % kBlockSize == 0);

struct StepExponents {
  alignas(64) std::array<float, kHeadingCount> value;
  float top = 0.0f;
  int top_state = 0;
  std::array<int, kBlockCount> kept;
  int kept_count = 0;
};

template <bool find_top_state>
ABCIRL_KERNEL_BODY void form_exponents(const float* __restrict repulsive,
                                       const float* __restrict attractive, float w_r, float w_g,
                                       StepExponents& exponents) {
  float* __restrict value = exponents.value.data();
  alignas(64) std::array<float, kBlockSize> lane_top;
  lane_top.fill(-std::numeric_limits<float>::infinity());
  for (int first = 0; first < kHeadingCount; first += kBlockSize) {
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      // -(w_r r + w_g g) with one rounding fewer where the target fuses.
      const float v =
          -fast_math::multiply_add(w_r, repulsive[first + lane], w_g * attractive[first + lane]);
      value[first + lane] = v;
      const auto l = static_cast<std::size_t>(lane);
      lane_top[l] = v > lane_top[l] ? v : lane_top[l];
    }
  }
  float top = lane_top[0];
  for (const float candidate : lane_top) top = std::max(top, candidate);
  exponents.top = top;
  const float threshold = top - kNegligibleExponent;
  alignas(64) std::array<unsigned char, kHeadingCount> above;
#pragma omp simd
  for (int b = 0; b < kHeadingCount; ++b) {
    above[static_cast<std::size_t>(b)] = value[b] > threshold ? 1 : 0;
  }
  exponents.kept_count = 0;
  for (int k = 0; k < kBlockCount; ++k) {
    std::uint64_t word = 0;
    std::memcpy(&word, above.data() + k * kBlockSize, sizeof word);
    exponents.kept[static_cast<std::size_t>(exponents.kept_count)] = k;
    exponents.kept_count += word != 0 ? 1 : 0;
  }
  if constexpr (!find_top_state) return;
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

ABCIRL_KERNEL_BODY float shifted_exp(float value, float top) {
  return fast_math::fast_expf(std::max(value - top, fast_math::kFastExpfFloor));
}

// The 8 lane partials of one step, added in lane order in double.
ABCIRL_KERNEL_BODY double lane_total(const std::array<float, kBlockSize>& partial) {
  double total = 0.0;
  for (const float value : partial) total += static_cast<double>(value);
  return total;
}

double step_nll(const float* repulsive, const float* attractive, float w_r, float w_g) {
  StepExponents exponents;
  form_exponents<false>(repulsive, attractive, w_r, w_g, exponents);
  alignas(64) std::array<float, kBlockSize> partial{};
  const float top = exponents.top;
  for (int n = 0; n < exponents.kept_count; ++n) {
    const float* __restrict block =
        exponents.value.data() + exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      partial[static_cast<std::size_t>(lane)] += shifted_exp(block[lane], top);
    }
  }
  return static_cast<double>(top) + std::log(lane_total(partial));
}

// One step's NLL, gradient and Hessian (upper triangle) added to `result`, the moments about
// the policy's mode as in lmdp_likelihood.cpp.
ABCIRL_KERNEL_BODY void accumulate_step(const float* __restrict repulsive,
                                        const float* __restrict attractive, float w_r, float w_g,
                                        NllEvaluation& result) {
  StepExponents exponents;
  form_exponents<true>(repulsive, attractive, w_r, w_g, exponents);
  const float top = exponents.top;
  const float mode_repulsive = repulsive[exponents.top_state];
  const float mode_attractive = attractive[exponents.top_state];
  alignas(64) std::array<float, kBlockSize> s0{};
  alignas(64) std::array<float, kBlockSize> sr{};
  alignas(64) std::array<float, kBlockSize> sg{};
  alignas(64) std::array<float, kBlockSize> rr{};
  alignas(64) std::array<float, kBlockSize> rg{};
  alignas(64) std::array<float, kBlockSize> gg{};
  const float* __restrict value = exponents.value.data();
  for (int n = 0; n < exponents.kept_count; ++n) {
    const int first = exponents.kept[static_cast<std::size_t>(n)] * kBlockSize;
#pragma omp simd
    for (int lane = 0; lane < kBlockSize; ++lane) {
      const int b = first + lane;
      const auto l = static_cast<std::size_t>(lane);
      const float weight = shifted_exp(value[b], top);
      const float dr = repulsive[b] - mode_repulsive;
      const float dg = attractive[b] - mode_attractive;
      const float weighted_r = weight * dr;
      const float weighted_g = weight * dg;
      s0[l] += weight;
      sr[l] += weighted_r;
      sg[l] += weighted_g;
      rr[l] = fast_math::multiply_add(weighted_r, dr, rr[l]);
      rg[l] = fast_math::multiply_add(weighted_r, dg, rg[l]);
      gg[l] = fast_math::multiply_add(weighted_g, dg, gg[l]);
    }
  }
  const double total = lane_total(s0);
  const double shift_repulsive = lane_total(sr) / total;
  const double shift_attractive = lane_total(sg) / total;
  result.nll += static_cast<double>(top) + std::log(total);
  result.gradient(0) -= static_cast<double>(mode_repulsive) + shift_repulsive;
  result.gradient(1) -= static_cast<double>(mode_attractive) + shift_attractive;
  result.hessian(0, 0) += lane_total(rr) / total - shift_repulsive * shift_repulsive;
  result.hessian(0, 1) += lane_total(rg) / total - shift_repulsive * shift_attractive;
  result.hessian(1, 1) += lane_total(gg) / total - shift_attractive * shift_attractive;
}

// ScanData::evaluate's loop over the columns, in the build's instruction set and in AVX-512
// where the CPU runs it: the same bits (isa_dispatch.h).
ABCIRL_KERNEL_BODY void evaluate_columns_body(const float* const* repulsive,
                                              const float* const* attractive,
                                              std::span<const int> columns, float w_r, float w_g,
                                              NllEvaluation& result) {
  for (const int j : columns) {
    const auto k = static_cast<std::size_t>(j);
    accumulate_step(repulsive[k], attractive[k], w_r, w_g, result);
  }
}

void evaluate_columns_baseline(const float* const* repulsive, const float* const* attractive,
                               std::span<const int> columns, float w_r, float w_g,
                               NllEvaluation& result) {
  evaluate_columns_body(repulsive, attractive, columns, w_r, w_g, result);
}

ABCIRL_TARGET_AVX512 void evaluate_columns_avx512(const float* const* repulsive,
                                                  const float* const* attractive,
                                                  std::span<const int> columns, float w_r,
                                                  float w_g, NllEvaluation& result) {
  evaluate_columns_body(repulsive, attractive, columns, w_r, w_g, result);
}

// offsets[h] = float(column[h] - column[heading - 1]): the offsets of LikelihoodData, rounded.
void store_offsets(const double* column, int heading, float* offsets) {
  const double observed = column[heading - 1];
  for (int h = 0; h < kHeadingCount; ++h) offsets[h] = static_cast<float>(column[h] - observed);
}

void check_heading(int heading, int step) {
  if (heading < 1 || heading > kHeadingCount) {
    throw InputError(describe_bad_value("likelihood data, step " + std::to_string(step), "heading",
                                        std::to_string(heading), "1..360"));
  }
}

}  // namespace

FieldBank::FieldBank(std::vector<double> sigmas, int capacity) : sigmas_(std::move(sigmas)) {
  if (capacity < 0) throw std::invalid_argument("FieldBank: capacity must be >= 0");
  for (std::size_t s = 0; s < sigmas_.size(); ++s) {
    if (!(sigmas_[s] > 0.0) || !std::isfinite(sigmas_[s])) {
      throw std::invalid_argument("FieldBank: sigmas must be positive and finite");
    }
    if (std::find(sigmas_.begin(), sigmas_.begin() + static_cast<std::ptrdiff_t>(s), sigmas_[s]) !=
        sigmas_.begin() + static_cast<std::ptrdiff_t>(s)) {
      throw std::invalid_argument("FieldBank: sigmas must be distinct");
    }
  }
  repulsive_.resize(sigmas_.size());
  const std::size_t values = static_cast<std::size_t>(capacity) * kHeadingCount;
  attractive_.reserve(values);
  for (Offsets& column : repulsive_) column.reserve(values);
}

int FieldBank::sigma_index(double sigma) const {
  const auto found = std::find(sigmas_.begin(), sigmas_.end(), sigma);
  return found == sigmas_.end() ? -1 : static_cast<int>(found - sigmas_.begin());
}

void FieldBank::add(int heading, const BoundaryFields& fields, std::span<const int> columns) {
  check_heading(heading, steps_);
  check_fit_steps(static_cast<std::size_t>(steps_) + 1, "likelihood field bank");
  if (columns.size() != sigmas_.size()) {
    throw std::invalid_argument("FieldBank::add: one column per sigma of the bank");
  }
  const std::size_t offset = static_cast<std::size_t>(steps_) * kHeadingCount;
  attractive_.resize(offset + kHeadingCount);
  store_offsets(fields.attractive.data(), heading, attractive_.data() + offset);
  for (std::size_t s = 0; s < sigmas_.size(); ++s) {
    repulsive_[s].resize(offset + kHeadingCount);
    store_offsets(fields.repulsive.col(columns[s]).data(), heading, repulsive_[s].data() + offset);
  }
  ++steps_;
}

void FieldBank::add_evaluated(const Trajectory& trajectory, FieldEvaluation field_evaluation,
                              double cutoff_exponent) {
  const auto index = static_cast<std::size_t>(steps_);
  if (steps_ >= trajectory.size() || trajectory.obstacles.size() != trajectory.transitions.size()) {
    throw std::invalid_argument("FieldBank::add_evaluated: no step " + std::to_string(steps_) +
                                " with obstacles in the trajectory");
  }
  const BoundaryFieldEvaluator evaluator(sigmas_, field_evaluation, cutoff_exponent);
  BoundaryFields fields;
  const Transition& step = trajectory.transitions[index];
  evaluator.evaluate(step.position, trajectory.obstacles[index], step.goal, fields);
  std::vector<int> columns(sigmas_.size());
  for (std::size_t s = 0; s < columns.size(); ++s) columns[s] = static_cast<int>(s);
  add(step.heading, fields, columns);
}

ScanData::ScanData(const Trajectory& trajectory, std::vector<int> steps, const FieldBank* bank,
                   FieldEvaluation field_evaluation, double cutoff_exponent)
    : trajectory_(&trajectory),
      steps_(std::move(steps)),
      bank_(bank),
      field_evaluation_(field_evaluation),
      cutoff_exponent_(cutoff_exponent),
      sigma_(std::numeric_limits<double>::quiet_NaN()) {
  check_fit_steps(steps_.size(), "likelihood scan");
  if (trajectory.obstacles.size() != trajectory.transitions.size()) {
    throw InputError(describe_bad_value(
        "likelihood data", "trajectory.obstacles",
        std::to_string(trajectory.obstacles.size()) + " entries",
        "one per transition (" + std::to_string(trajectory.transitions.size()) + ")"));
  }
  for (const int index : steps_) {
    if (index < 0 || index >= trajectory.size()) {
      throw InputError(describe_bad_value("likelihood data", "step index", std::to_string(index),
                                          "0.." + std::to_string(trajectory.size() - 1)));
    }
    check_heading(trajectory.transitions[static_cast<std::size_t>(index)].heading, index);
  }
  const bool covered = bank_ != nullptr && std::all_of(steps_.begin(), steps_.end(),
                                                       [&](int k) { return k < bank_->size(); });
  if (!covered) bank_ = nullptr;
  const std::size_t n = steps_.size();
  repulsive_.assign(n, nullptr);
  attractive_.resize(n);
  if (bank_) {
    for (std::size_t j = 0; j < n; ++j) attractive_[j] = bank_->attractive(steps_[j]);
    return;
  }
  const BoundaryFieldEvaluator goal_distance({}, FieldEvaluation::kReference);
  BoundaryFields fields;
  own_attractive_.resize(n * kHeadingCount);
  for (std::size_t j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(steps_[j]);
    const Transition& step = trajectory.transitions[index];
    goal_distance.evaluate(step.position, trajectory.obstacles[index], step.goal, fields);
    store_offsets(fields.attractive.data(), step.heading,
                  own_attractive_.data() + j * kHeadingCount);
    attractive_[j] = own_attractive_.data() + j * kHeadingCount;
  }
}

bool ScanData::banked(double sigma) const {
  return bank_ != nullptr && bank_->sigma_index(sigma) >= 0;
}

long long ScanData::set_sigma(double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("ScanData::set_sigma: sigma must be positive and finite");
  }
  const std::size_t n = steps_.size();
  sigma_ = sigma;
  if (banked(sigma)) {
    const int s = bank_->sigma_index(sigma);
    for (std::size_t j = 0; j < n; ++j) repulsive_[j] = bank_->repulsive(s, steps_[j]);
    return 0;
  }
  const BoundaryFieldEvaluator evaluator({sigma}, field_evaluation_, cutoff_exponent_);
  BoundaryFields fields;
  long long terms = 0;
  own_repulsive_.resize(n * kHeadingCount);
  for (std::size_t j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(steps_[j]);
    const Transition& step = trajectory_->transitions[index];
    terms += evaluator.evaluate_repulsive(step.position, trajectory_->obstacles[index], fields);
    float* offsets = own_repulsive_.data() + j * kHeadingCount;
    store_offsets(fields.repulsive.col(0).data(), step.heading, offsets);
    repulsive_[j] = offsets;
  }
  return terms;
}

double ScanData::nll(const LmdpWeights& weights, std::span<const int> columns) const {
  if (std::isnan(sigma_)) throw std::logic_error("ScanData::nll before set_sigma");
  const auto w_r = static_cast<float>(weights(0));
  const auto w_g = static_cast<float>(weights(1));
  double total = 0.0;
  for (const int j : columns) {
    const auto k = static_cast<std::size_t>(j);
    total += step_nll(repulsive_[k], attractive_[k], w_r, w_g);
  }
  return total;
}

NllEvaluation ScanData::evaluate(const LmdpWeights& weights, std::span<const int> columns) const {
  if (std::isnan(sigma_)) throw std::logic_error("ScanData::evaluate before set_sigma");
  const auto w_r = static_cast<float>(weights(0));
  const auto w_g = static_cast<float>(weights(1));
  NllEvaluation result;
  if (cpu_runs_avx512_variant()) {
    evaluate_columns_avx512(repulsive_.data(), attractive_.data(), columns, w_r, w_g, result);
  } else {
    evaluate_columns_baseline(repulsive_.data(), attractive_.data(), columns, w_r, w_g, result);
  }
  result.hessian(1, 0) = result.hessian(0, 1);
  return result;
}

WeightFit fit_weights(const ScanData& data, std::span<const int> columns,
                      const WeightBounds& bounds, const LmdpWeights& start,
                      const WeightSolverOptions& options) {
  return solve_weights(data, columns, bounds, start, options);
}

}  // namespace abcirl
