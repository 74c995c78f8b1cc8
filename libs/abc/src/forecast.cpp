#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include <abcirl/abc/exponential.h>
#include <abcirl/abc/forecast.h>
#include <abcirl/numerics/fast_exp.h>
#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

// A linear mixture of kernel profiles is accurate to a few ulp relative wherever it is well
// above the smallest normal doubles (its terms are positive; masses and profile values below
// exp(-708) are clamped there, adding at most 1e-305 to a heading); below 2^-960 (1e-289) its
// logs come from the exact log-space sum instead.
constexpr double kKernelMixtureExactBelow = 0x1p-960;

// exp(x) for x <= 0, clamped at exp(-708) = 3.3e-308 (fast_exp's domain): the weights of a
// linear mixture, where a value that small cannot move a probability that matters.
inline double clamped_exp(double x) {
  return fast_math::fast_exp(std::max(x, fast_math::kFastExpFloor));
}

// std::exp(x), taking 0 without the call for x below -746, where std::exp returns exactly 0
// (the smallest subnormal is exp(-744.4)): the same bits, without libm's slow underflow path,
// which forecasts with hundreds of negligible headings would take at every step.
inline double exp_or_zero(double x) { return x < -746.0 ? 0.0 : std::exp(x); }

double log_sum_of_exps(std::span<const double> values) {
  double top = kMinusInfinity;
  for (const double v : values) top = std::max(top, v);
  if (top == kMinusInfinity) return top;
  double sum = 0.0;
  for (const double v : values) sum += exp_or_zero(v - top);
  return top + std::log(sum);
}

// masses[a] += mass_n * profile(a - centre_n) over the distinct headings, in their order: the
// kernel methods' mixture, in the build's instruction set and in AVX-512 where the CPU runs it
// (the same bits, isa_dispatch.h).
ABCIRL_KERNEL_BODY void spread_masses_body(const int* distinct, int distinct_count,
                                           const double* by_heading, const double* circular,
                                           double* masses) {
  for (int n = 0; n < distinct_count; ++n) {
    const int centre = distinct[n] - 1;
    const double mass = by_heading[centre];
    // circular[a - centre + 360] is the profile at offset (a - centre) mod 360.
    const double* shifted = circular + (kHeadingCount - centre);
    for (int a = 0; a < kHeadingCount; ++a) masses[a] += mass * shifted[a];
  }
}

void spread_masses_baseline(const int* distinct, int distinct_count, const double* by_heading,
                            const double* circular, double* masses) {
  spread_masses_body(distinct, distinct_count, by_heading, circular, masses);
}

ABCIRL_TARGET_AVX512 void spread_masses_avx512(const int* distinct, int distinct_count,
                                               const double* by_heading, const double* circular,
                                               double* masses) {
  spread_masses_body(distinct, distinct_count, by_heading, circular, masses);
}

int circular_offset(int a, int b) {
  const int d = std::abs(a - b) % kHeadingCount;
  return std::min(d, kHeadingCount - d);
}

}  // namespace

std::vector<int> ForecastEvidence::simulate(std::span<const FieldParameters> particles) const {
  return simulator->simulate(position, goal, *obstacles, particles);
}

ForecastEvidence forecast_evidence(const StepEvidence& evidence) {
  ForecastEvidence view;
  view.index = evidence.index;
  view.position = evidence.transition->position;
  view.goal = evidence.transition->goal;
  view.obstacles = evidence.obstacles;
  view.fields = &evidence.fields;
  view.sigma_column = &evidence.sigma_column;
  view.headings = &evidence.headings;
  view.cell_values = &evidence.cell_values;
  view.simulator = evidence.simulator;
  return view;
}

double boundary_offset_distance(int offset) {
  return 2.0 * kStepLength * std::sin(static_cast<double>(offset) * std::numbers::pi / 360.0);
}

const Eigen::VectorXd& boundary_offset_distances() {
  static const Eigen::VectorXd distances = [] {
    Eigen::VectorXd d(kMaxHeadingOffset + 1);
    for (int offset = 0; offset <= kMaxHeadingOffset; ++offset) {
      d(offset) = boundary_offset_distance(offset);
    }
    return d;
  }();
  return distances;
}

HeadingForecast::HeadingForecast() { set_uniform(); }

void HeadingForecast::set_uniform() {
  probability_.fill(1.0 / kHeadingCount);
  log_probability_.fill(-std::log(static_cast<double>(kHeadingCount)));
  has_logs_ = true;
  tail_ = nullptr;
  temperature_ = {};
}

void HeadingForecast::set_log_masses(const std::array<double, kHeadingCount>& log_masses) {
  const double log_total = log_sum_of_exps(log_masses);
  assert(std::isfinite(log_total));
  for (std::size_t k = 0; k < log_masses.size(); ++k) {
    log_probability_[k] = log_masses[k] - log_total;
    probability_[k] = exp_or_zero(log_probability_[k]);
  }
  has_logs_ = true;
  tail_ = nullptr;
  temperature_ = {};
}

void HeadingForecast::set_masses(const std::array<double, kHeadingCount>& masses,
                                 const ForecastTail* tail, double exact_below) {
  double total = 0.0;
  for (const double m : masses) total += m;
  assert(total > 0.0);
  const double inverse = 1.0 / total;
  for (std::size_t k = 0; k < masses.size(); ++k) probability_[k] = masses[k] * inverse;
  log_total_ = std::log(total);
  has_logs_ = false;
  tail_ = tail;
  exact_below_ = exact_below;
  temperature_ = {};
}

double HeadingForecast::log_probability(int heading) const {
  const auto k = static_cast<std::size_t>(heading - 1);
  if (has_logs_) return log_probability_[k];
  if (probability_[k] < exact_below_ && tail_ != nullptr) {
    return tail_->log_mass(heading) - log_total_;
  }
  return std::log(probability_[k]);
}

int HeadingForecast::mode() const {
  // The largest probability first, in 8 lanes (a maximum is exact in any order, so this
  // vectorises), then the first heading that attains it: the smallest of tied headings, as a
  // scan for a strictly larger value finds it. Every score of every forecast asks for the mode.
  constexpr std::size_t kLanes = 8;
  static_assert(kHeadingCount % kLanes == 0);
  std::array<double, kLanes> lane_top{};
  for (std::size_t first = 0; first < probability_.size(); first += kLanes) {
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      const double q = probability_[first + lane];
      lane_top[lane] = q > lane_top[lane] ? q : lane_top[lane];
    }
  }
  double top = lane_top[0];
  for (const double candidate : lane_top) top = std::max(top, candidate);
  std::size_t best = 0;
  while (probability_[best] != top) ++best;
  return static_cast<int>(best) + 1;
}

KernelProfile::KernelProfile() : KernelProfile(Eigen::VectorXd::Zero(kMaxHeadingOffset + 1)) {}

KernelProfile::KernelProfile(const Eigen::VectorXd& offset_log_weights) {
  assert(offset_log_weights.size() == kMaxHeadingOffset + 1);
  const double top = offset_log_weights.maxCoeff();
  assert(std::isfinite(top));
  std::array<double, kMaxHeadingOffset + 1> weight{};
  for (int offset = 0; offset <= kMaxHeadingOffset; ++offset) {
    weight[static_cast<std::size_t>(offset)] = clamped_exp(offset_log_weights(offset) - top);
  }
  double sum = weight[0] + weight[kMaxHeadingOffset];
  for (int offset = 1; offset < kMaxHeadingOffset; ++offset) {
    sum += 2.0 * weight[static_cast<std::size_t>(offset)];
  }
  const double log_normaliser = top + std::log(sum);
  for (int offset = 0; offset <= kMaxHeadingOffset; ++offset) {
    log_probability_[static_cast<std::size_t>(offset)] =
        offset_log_weights(offset) - log_normaliser;
  }
  // Offsets 0..180 then back down to 1 round the circle, the whole repeated once.
  const double inverse = 1.0 / sum;
  for (int d = 0; d <= kMaxHeadingOffset; ++d) {
    circular_[static_cast<std::size_t>(d)] = weight[static_cast<std::size_t>(d)] * inverse;
  }
  for (int d = kMaxHeadingOffset + 1; d < kHeadingCount; ++d) {
    circular_[static_cast<std::size_t>(d)] = circular_[static_cast<std::size_t>(kHeadingCount - d)];
  }
  std::copy(circular_.begin(), circular_.begin() + kHeadingCount,
            circular_.begin() + kHeadingCount);
}

KernelProfile KernelProfile::of(const Kernel& kernel, double scale) {
  Eigen::VectorXd log_weights;
  kernel.log_weights_at_scale(boundary_offset_distances(), scale, log_weights);
  return KernelProfile(log_weights);
}

KernelProfile KernelProfile::exponential(double gamma) {
  Eigen::VectorXd log_weights;
  exponential_log_weights(gamma, boundary_offset_distances(), log_weights);
  return KernelProfile(log_weights);
}

void KernelMixtureForecaster::forecast(const Eigen::VectorXd& log_probability,
                                       std::span<const int> headings, const KernelProfile& profile,
                                       HeadingForecast& out) {
  assert(static_cast<std::size_t>(log_probability.size()) == headings.size());
  log_probability_.assign(log_probability.data(), log_probability.data() + log_probability.size());
  headings_.assign(headings.begin(), headings.end());
  profile_ = &profile;
  // The particles' mass by heading (the predictive of docs/model.md 5), then each distinct
  // heading's mass spread over the circle by the profile.
  std::array<double, kHeadingCount> by_heading{};
  std::array<int, kHeadingCount> distinct{};
  int distinct_count = 0;
  weights_.resize(headings.size());
  for (std::size_t i = 0; i < headings.size(); ++i) weights_[i] = clamped_exp(log_probability_[i]);
  for (std::size_t i = 0; i < headings.size(); ++i) {
    const auto k = static_cast<std::size_t>(headings[i] - 1);
    if (by_heading[k] == 0.0) distinct[static_cast<std::size_t>(distinct_count++)] = headings[i];
    by_heading[k] += weights_[i];
  }
  std::sort(distinct.begin(), distinct.begin() + distinct_count);  // a fixed order of the sums
  std::array<double, kHeadingCount> masses{};
  const std::array<double, 2 * kHeadingCount>& circular = profile.circular();
  if (cpu_runs_avx512_variant()) {
    spread_masses_avx512(distinct.data(), distinct_count, by_heading.data(), circular.data(),
                         masses.data());
  } else {
    spread_masses_baseline(distinct.data(), distinct_count, by_heading.data(), circular.data(),
                           masses.data());
  }
  out.set_masses(masses, this, kKernelMixtureExactBelow);
}

double KernelMixtureForecaster::log_mass(int heading) const {
  std::vector<double> terms(headings_.size());
  for (std::size_t i = 0; i < headings_.size(); ++i) {
    terms[i] =
        log_probability_[i] + profile_->log_probability(circular_offset(heading, headings_[i]));
  }
  return log_sum_of_exps(terms);
}

const KernelProfile& KernelProfileCache::profile(const Kernel& kernel, double scale) {
  if (!filled_ || scale != scale_) {
    profile_ = KernelProfile::of(kernel, scale);
    scale_ = scale;
    filled_ = true;
  }
  return profile_;
}

void KernelForecastState::reset(std::size_t cells) {
  log_probability_ = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(cells),
                                               -std::log(static_cast<double>(cells)));
  scale_ = 0.0;  // no step seen: a Gaussian kernel has no scale yet and forecasts flat
}

void KernelForecastState::record(const Eigen::VectorXd& log_probability, double scale) {
  log_probability_ = log_probability;
  scale_ = scale;
}

void KernelForecastState::forecast(const Kernel& kernel, std::span<const int> headings,
                                   HeadingForecast& out) const {
  forecaster_.forecast(log_probability_, headings, profiles_.profile(kernel, scale_), out);
  out.set_temperature(kernel.temperature(scale_));
}

}  // namespace abcirl
