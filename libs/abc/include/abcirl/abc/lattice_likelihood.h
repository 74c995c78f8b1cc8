#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/heading_envelope.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/abc/prior.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Levels of LatticeLikelihood's nested lattices: level 0 divides the prior's log sigma range
/// into 16 intervals, each level halves them, and the finest (level 8) has 4096.
inline constexpr int kLatticeBaseIntervals = 16;
inline constexpr int kLatticeFinestLevel = 8;

/// The log likelihood the ABC-SMC scheme targets, sum over a run's first steps of the kernel's
/// log weight log K(d_t(theta)) (docs/model.md 4), with sigma read on a lattice and alpha exact.
///
/// The lattices are nested in log sigma: level L has the points
/// log sigma_k = log sigma_low + k spacing(L), spacing(L) = log(sigma_high / sigma_low) /
/// (16 * 2^L), k = 0 .. 16 * 2^L, so a point of level L is also one of every finer level (its
/// index is that of the finest level, kLatticeFinestLevel). A sigma read at level L is its
/// nearest point there, within half a spacing in log sigma. At each point and step the fields
/// are evaluated once, and the heading as a function of alpha is kept as pieces
/// (rl_headings_over_alpha): every alpha of that sigma is then a lookup. Steps are added to a
/// point as they are first needed, so a point that no particle visits late in the run costs
/// nothing there.
///
/// A scale kernel (gaussian) reads the step's grid distances (set_reference) beside d, as the
/// scheme's target defines it; the log weights of the 360 headings are computed once a step.
/// Memory: about 10 bytes a piece, some 60 pieces a lattice point and step (their alpha
/// intervals mostly 1e-3 wide, many narrower near alpha = 1), plus 2.9 kB a step.
class LatticeLikelihood {
 public:
  /// `box` is the prior's box (sigma range of the lattice, alpha range of the pieces). The
  /// trajectory and kernel must outlive this object.
  LatticeLikelihood(const Trajectory& trajectory, const Kernel& kernel, const UniformPrior& box,
                    FieldEvaluation field_evaluation);

  /// The point of level `level` nearest `sigma` in log sigma, clamped into the lattice, as an
  /// index of the finest level.
  int point(double sigma, int level) const;
  double sigma(int point) const { return lattice_[static_cast<std::size_t>(point)]; }
  /// Distance between neighbouring points of `level` in log sigma.
  double spacing(int level) const;
  /// Points of the finest level (every index that point() can return is below it).
  int points() const { return static_cast<int>(lattice_.size()); }

  /// The grid cells' distances at `step` (a scale kernel's reference); needed before the step
  /// is evaluated at any point. Exponential kernels do not read it.
  void set_reference(int step, const Eigen::VectorXd& distances);

  /// Makes steps [0, steps) available at every one of `points`: for each step, one batched
  /// field evaluation of the points that lack it. Polls the interrupt flag every step.
  void extend(std::span<const int> points, int steps);

  /// sum_{t < steps} log K(d_t) at (sigma(point), alpha); the steps must be available.
  double log_likelihood(int point, double alpha, int steps) const;
  /// log K(d_step) at (sigma(point), alpha).
  double step_log_weight(int point, double alpha, int step) const;
  /// The RL heading at (sigma(point), alpha) at `step`.
  int heading(int point, double alpha, int step) const;

  /// Steps available at `point`.
  int steps_at(int point) const;
  /// Field columns (one lattice point at one step) evaluated so far.
  long long field_columns() const { return field_columns_; }
  /// Pieces stored so far, over all points and steps.
  long long pieces() const { return pieces_; }

 private:
  /// Pieces live in blocks that never move once allocated (no copying as the tables grow);
  /// a step's pieces at one point are consecutive within one block.
  static constexpr int kBlockBits = 16;
  static constexpr std::uint32_t kBlockSize = 1u << kBlockBits;
  struct Block {
    std::array<double, kBlockSize> alpha_end;
    std::array<std::int16_t, kBlockSize> heading;
  };
  /// One step's pieces at one point: their first index (block and offset) and count.
  struct Run {
    std::uint32_t start;
    std::uint32_t count;
  };

  /// The heading of `alpha` in `run`.
  int heading_of(Run run, double alpha) const;
  /// Fills step `step`'s log weights of the 360 headings, once.
  void weigh_step(int step);
  /// Appends `pieces` as one run; returns it.
  Run store(const std::vector<HeadingPiece>& pieces);

  const Trajectory& trajectory_;
  const Kernel& kernel_;
  FieldEvaluation field_evaluation_;
  double alpha_low_;
  double alpha_high_;
  double log_sigma_low_;
  double finest_spacing_;
  std::vector<double> lattice_;
  std::vector<std::vector<Run>> runs_;  ///< per lattice point, per step from 0
  std::vector<std::unique_ptr<Block>> blocks_;
  std::uint32_t used_ = 0;  ///< pieces in the last block
  long long pieces_ = 0;
  HeadingEnvelope envelope_;
  std::vector<HeadingPiece> scratch_;
  std::vector<Eigen::VectorXd> reference_;
  /// Per step, the kernel's log weight of each heading (row h - 1), filled when the step is
  /// first evaluated at some point (empty before).
  std::vector<std::vector<double>> log_weights_;
  Eigen::VectorXd distances_;  ///< scratch: reference and one candidate distance
  Eigen::VectorXd weights_;    ///< scratch: the kernel's output
  long long field_columns_ = 0;
};

}  // namespace abcirl
