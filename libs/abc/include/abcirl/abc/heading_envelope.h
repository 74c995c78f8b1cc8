#pragma once

#include <vector>

#include <Eigen/Core>

namespace abcirl {

/// One piece of the RL heading as a function of alpha: the heading on [previous end, end).
struct HeadingPiece {
  double alpha_end;
  int heading;
};

/// The RL controller's heading h*(alpha) = argmin_h alpha r_h + (1 - alpha) g_h (docs/model.md 3)
/// for one column of fields, as pieces covering [alpha_low, alpha_high] in increasing alpha, the
/// last ending at alpha_high (and taking it). Each boundary state's value is a line in alpha, so
/// h* follows the lower envelope of 360 lines: the lines that cannot be lowest anywhere in the
/// interval are discarded (a line lowest somewhere lies below the lowest line at alpha_low at
/// alpha_high, and below the lowest at alpha_high at alpha_low), the rest sorted by slope and
/// chained (the monotone chain of the convex hull trick). Exact up to the rounding of the
/// crossings: rl_heading() and the pieces agree except within rounding of a crossing and at
/// exact ties (tests/abc/lattice_likelihood_test.cpp counts them). Keeps its scratch, so a
/// warmed-up object allocates nothing; not thread-safe.
class HeadingEnvelope {
 public:
  /// Replaces `pieces`. `repulsive` and `attractive` have the 360 rows of BoundaryFields.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha_low, double alpha_high,
               std::vector<HeadingPiece>& pieces);

 private:
  /// The value alpha r + (1 - alpha) g of heading index h as g + alpha slope.
  struct Line {
    double slope;
    double intercept;
    int h;
  };
  std::vector<Line> lines_;
  std::vector<Line> chain_;
};

/// HeadingEnvelope::compute with a scratch of its own.
std::vector<HeadingPiece> rl_headings_over_alpha(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                                                 const Eigen::VectorXd& attractive,
                                                 double alpha_low, double alpha_high);

}  // namespace abcirl
