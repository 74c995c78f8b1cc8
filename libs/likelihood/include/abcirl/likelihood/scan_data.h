#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/likelihood/large_page_allocator.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The first steps of one trajectory at several sigmas, in single precision, as the profile
/// scan of the pooled MLE needs them (docs/model.md 6): for each step t and boundary state b_h,
/// r_sigma(b_h) - r_sigma(b_t) for every sigma of the bank and g(b_h) - g(b_t), rounded to float.
/// Filled step by step from fields computed elsewhere (the ABC evidence's, docs/model.md 4), so
/// that the scan evaluates no field at a sigma the bank holds. The offsets are the ones
/// LikelihoodData forms, rounded once: a bank filled from the evidence and one filled by
/// add_evaluated() hold the same bits (the evaluator's columns do not depend on the other
/// sigmas it evaluates).
class FieldBank {
 public:
  /// `sigmas` positive, finite and distinct (std::invalid_argument otherwise). Storage for
  /// `capacity` steps (>= 0) is reserved at once: a bank grown step by step would move its
  /// 1.4 KB a step and sigma again at every doubling and touch fresh pages each time (for a
  /// 2000-step run at 14 sigmas, about 43 MB), a quarter of the scheme's time. The storage is
  /// in huge pages where the kernel offers them (LargePageAllocator).
  explicit FieldBank(std::vector<double> sigmas, int capacity = 0);

  const std::vector<double>& sigmas() const { return sigmas_; }
  /// Index of `sigma` in sigmas() (exact match), or -1.
  int sigma_index(double sigma) const;
  /// Steps added so far: steps 0 .. size() - 1 of the trajectory, in order.
  int size() const { return steps_; }

  /// Adds the next step from its observed heading (1..360, else InputError) and its fields:
  /// `columns[s]` is the column of fields.repulsive that holds sigmas()[s]. Throws InputError
  /// past kMaxFitSteps.
  void add(int heading, const BoundaryFields& fields, std::span<const int> columns);
  /// Adds step size() of `trajectory` with fields evaluated here (same bits as add() from the
  /// evidence's evaluator).
  void add_evaluated(const Trajectory& trajectory, FieldEvaluation field_evaluation,
                     double cutoff_exponent = kDefaultCutoffExponent);

  /// The 360 offsets of step `step` at sigmas()[sigma_index], and its attractive offsets.
  const float* repulsive(int sigma_index, int step) const {
    return repulsive_[static_cast<std::size_t>(sigma_index)].data() +
           static_cast<std::size_t>(step) * kHeadingCount;
  }
  const float* attractive(int step) const {
    return attractive_.data() + static_cast<std::size_t>(step) * kHeadingCount;
  }

 private:
  std::vector<double> sigmas_;
  int steps_ = 0;
  using Offsets = std::vector<float, LargePageAllocator<float>>;
  std::vector<Offsets> repulsive_;  ///< per sigma: 360 floats a step
  Offsets attractive_;              ///< 360 floats a step
};

/// The profile scan's data set: a set of steps of one trajectory with their offsets at one sigma
/// at a time, in single precision, and the NLL with its derivatives over them (the same
/// quantities as LikelihoodData's). The exponents, their exponentials and each step's moments
/// are formed in single precision in 8 lanes (twice the lanes of double with AVX2); each step's
/// sums go to double before they are added over steps. A scanned profile value thereby lies
/// within a few 1e-4 nats of the double one on 2000 steps (docs/performance.md): enough to
/// rank basins, which the double polish then settles. States more than 40 ln 2 below a step's
/// largest exponent are skipped in blocks of 8 (together below 3.3e-10 of its sum).
class ScanData {
 public:
  /// `steps` (indices into trajectory.transitions) as LikelihoodData takes them. With a `bank`
  /// that holds every one of them (each index < bank->size()), the sigmas of the bank are read
  /// from it; other sigmas, or all of them without a bank, are evaluated by set_sigma.
  ScanData(const Trajectory& trajectory, std::vector<int> steps, const FieldBank* bank,
           FieldEvaluation field_evaluation, double cutoff_exponent = kDefaultCutoffExponent);

  /// Points the data at `sigma`: the bank's offsets when it holds them, else fields evaluated
  /// for every step. Returns the Gaussian terms evaluated (0 from the bank).
  long long set_sigma(double sigma);
  double sigma() const { return sigma_; }
  int size() const { return static_cast<int>(steps_.size()); }
  const std::vector<int>& steps() const { return steps_; }
  /// Whether `sigma` is read from the bank rather than evaluated.
  bool banked(double sigma) const;

  /// NLL and its derivatives in (w_r, w_g) over `columns` (indices into steps()) at the current
  /// sigma, as LikelihoodData::nll and ::evaluate, in single precision per step.
  double nll(const LmdpWeights& weights, std::span<const int> columns) const;
  NllEvaluation evaluate(const LmdpWeights& weights, std::span<const int> columns) const;

  /// The rounding level of nll() relative to |NLL| + steps (single precision per step).
  static constexpr double kRelativeRounding = 1e-7;

 private:
  const Trajectory* trajectory_;
  std::vector<int> steps_;
  const FieldBank* bank_;
  FieldEvaluation field_evaluation_;
  double cutoff_exponent_;
  double sigma_;
  std::vector<float> own_repulsive_;  ///< 360 floats a step, for sigmas outside the bank
  std::vector<float> own_attractive_;
  std::vector<const float*> repulsive_;  ///< per step: its offsets at the current sigma
  std::vector<const float*> attractive_;
};

/// fit_weights() on the scan's single-precision data (the same projected Newton solve).
WeightFit fit_weights(const ScanData& data, std::span<const int> columns,
                      const WeightBounds& bounds, const LmdpWeights& start,
                      const WeightSolverOptions& options = {});

}  // namespace abcirl
