#include <algorithm>
#include <cassert>
#include <cmath>

#include <abcirl/abc/lattice_likelihood.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {

LatticeLikelihood::LatticeLikelihood(const Trajectory& trajectory, const Kernel& kernel,
                                     const UniformPrior& box, FieldEvaluation field_evaluation)
    : trajectory_(trajectory),
      kernel_(kernel),
      field_evaluation_(field_evaluation),
      alpha_low_(box.alpha_low()),
      alpha_high_(box.alpha_high()),
      log_sigma_low_(std::log(box.sigma_low())) {
  const int intervals = kLatticeBaseIntervals << kLatticeFinestLevel;
  finest_spacing_ = (std::log(box.sigma_high()) - log_sigma_low_) / intervals;
  for (int k = 0; k <= intervals; ++k) {
    lattice_.push_back(std::exp(log_sigma_low_ + k * finest_spacing_));
  }
  runs_.resize(lattice_.size());
  const auto steps = static_cast<std::size_t>(trajectory.size());
  reference_.resize(steps);
  log_weights_.resize(steps);
}

double LatticeLikelihood::spacing(int level) const {
  return finest_spacing_ * (1 << (kLatticeFinestLevel - level));
}

int LatticeLikelihood::point(double sigma, int level) const {
  assert(level >= 0 && level <= kLatticeFinestLevel);
  const int stride = 1 << (kLatticeFinestLevel - level);
  const double k = std::round((std::log(sigma) - log_sigma_low_) / spacing(level));
  const double last = static_cast<double>((lattice_.size() - 1) / static_cast<std::size_t>(stride));
  return static_cast<int>(std::clamp(k, 0.0, last)) * stride;
}

void LatticeLikelihood::set_reference(int step, const Eigen::VectorXd& distances) {
  reference_[static_cast<std::size_t>(step)] = distances;
}

void LatticeLikelihood::weigh_step(int step) {
  std::vector<double>& weights = log_weights_[static_cast<std::size_t>(step)];
  if (!weights.empty()) return;
  const Transition& transition = trajectory_.transitions[static_cast<std::size_t>(step)];
  const Eigen::VectorXd& reference = reference_[static_cast<std::size_t>(step)];
  const Eigen::Index last = reference.size();
  distances_.resize(last + 1);
  distances_.head(last) = reference;
  weights.resize(kHeadingCount);
  for (int h = 1; h <= kHeadingCount; ++h) {
    distances_(last) = predicted_distance(transition, h);
    kernel_.log_weights(distances_, weights_);
    weights[static_cast<std::size_t>(h - 1)] = weights_(last);
  }
}

LatticeLikelihood::Run LatticeLikelihood::store(const std::vector<HeadingPiece>& pieces) {
  const auto count = static_cast<std::uint32_t>(pieces.size());
  assert(count <= kBlockSize);
  if (blocks_.empty() || used_ + count > kBlockSize) {
    blocks_.push_back(std::unique_ptr<Block>(new Block));  // uninitialised: no zeroing
    used_ = 0;
  }
  Block& block = *blocks_.back();
  const Run run{static_cast<std::uint32_t>((blocks_.size() - 1) << kBlockBits) | used_, count};
  for (const HeadingPiece& piece : pieces) {
    block.alpha_end[used_] = piece.alpha_end;
    block.heading[used_] = static_cast<std::int16_t>(piece.heading);
    ++used_;
  }
  pieces_ += count;
  return run;
}

void LatticeLikelihood::extend(std::span<const int> points, int steps) {
  assert(steps <= trajectory_.size());
  std::vector<int> distinct(points.begin(), points.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  int from = steps;
  for (const int p : distinct) from = std::min(from, steps_at(p));
  std::vector<int> lacking;
  std::vector<double> sigmas;
  BoundaryFields fields;
  for (int t = from; t < steps; ++t) {
    throw_if_interrupted();
    lacking.clear();
    sigmas.clear();
    for (const int p : distinct) {
      if (steps_at(p) == t) {
        lacking.push_back(p);
        sigmas.push_back(sigma(p));
      }
    }
    if (lacking.empty()) continue;
    weigh_step(t);
    const auto u = static_cast<std::size_t>(t);
    const Transition& transition = trajectory_.transitions[u];
    const BoundaryFieldEvaluator evaluator(sigmas, field_evaluation_);
    evaluator.evaluate(transition.position, trajectory_.obstacles[u], transition.goal, fields);
    field_columns_ += static_cast<long long>(lacking.size());
    for (std::size_t c = 0; c < lacking.size(); ++c) {
      envelope_.compute(fields.repulsive.col(static_cast<Eigen::Index>(c)), fields.attractive,
                        alpha_low_, alpha_high_, scratch_);
      runs_[static_cast<std::size_t>(lacking[c])].push_back(store(scratch_));
    }
  }
}

int LatticeLikelihood::steps_at(int point) const {
  return static_cast<int>(runs_[static_cast<std::size_t>(point)].size());
}

int LatticeLikelihood::heading_of(Run run, double alpha) const {
  const Block& block = *blocks_[run.start >> kBlockBits];
  const std::uint32_t offset = run.start & (kBlockSize - 1);
  // The first piece that ends beyond alpha; the last piece also takes alpha_high itself.
  const double* begin = block.alpha_end.data() + offset;
  const double* found = std::upper_bound(begin, begin + (run.count - 1), alpha);
  return block.heading[offset + static_cast<std::uint32_t>(found - begin)];
}

double LatticeLikelihood::log_likelihood(int point, double alpha, int steps) const {
  const std::vector<Run>& runs = runs_[static_cast<std::size_t>(point)];
  assert(steps <= static_cast<int>(runs.size()));
  double total = 0.0;
  for (int t = 0; t < steps; ++t) {
    const int h = heading_of(runs[static_cast<std::size_t>(t)], alpha);
    total += log_weights_[static_cast<std::size_t>(t)][static_cast<std::size_t>(h - 1)];
  }
  return total;
}

double LatticeLikelihood::step_log_weight(int point, double alpha, int step) const {
  return log_weights_[static_cast<std::size_t>(step)]
                     [static_cast<std::size_t>(heading(point, alpha, step) - 1)];
}

int LatticeLikelihood::heading(int point, double alpha, int step) const {
  return heading_of(runs_[static_cast<std::size_t>(point)][static_cast<std::size_t>(step)], alpha);
}

}  // namespace abcirl
