#include <algorithm>
#include <array>
#include <cassert>

#include <abcirl/abc/heading_envelope.h>
#include <abcirl/world/geometry.h>

namespace abcirl {
namespace {

using Values = std::array<double, kHeadingCount>;

// alpha r + (1 - alpha) g of every heading, rounded as rl_heading rounds them, and their least.
double fill_values(const double* r, const double* g, double alpha, Values& values) {
  const double beta = 1.0 - alpha;
  for (int h = 0; h < kHeadingCount; ++h)
    values[static_cast<std::size_t>(h)] = alpha * r[h] + beta * g[h];
  double lowest = values[0];
  for (const double v : values) lowest = v < lowest ? v : lowest;  // exact in any order
  return lowest;
}

// Among the headings of value `lowest`, the one of smallest slope r - g (the lowest just
// beyond that alpha), then the smallest index.
int lowest_line(const double* r, const double* g, const Values& values, double lowest) {
  int best = -1;
  for (int h = 0; h < kHeadingCount; ++h) {
    if (values[static_cast<std::size_t>(h)] != lowest) continue;
    if (best < 0 || r[h] - g[h] < r[best] - g[best]) best = h;
  }
  return best;
}

}  // namespace

void HeadingEnvelope::compute(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                              const Eigen::VectorXd& attractive, double alpha_low,
                              double alpha_high, std::vector<HeadingPiece>& pieces) {
  assert(repulsive.size() == kHeadingCount && attractive.size() == kHeadingCount);
  const double* r = repulsive.data();
  const double* g = attractive.data();
  pieces.clear();
  alignas(64) Values low;
  alignas(64) Values high;
  const int first = lowest_line(r, g, low, fill_values(r, g, alpha_low, low));
  // No obstacle within reach: every alpha below 1 heads where g is least.
  if ((repulsive.array() == 0.0).all()) {
    pieces.push_back({alpha_high, first + 1});
    return;
  }
  const int last = lowest_line(r, g, high, fill_values(r, g, alpha_high, high));
  const double bound_high = high[static_cast<std::size_t>(first)];
  const double bound_low = low[static_cast<std::size_t>(last)];
  lines_.clear();
  for (int h = 0; h < kHeadingCount; ++h) {
    const auto u = static_cast<std::size_t>(h);
    if (high[u] <= bound_high && low[u] <= bound_low) lines_.push_back({r[h] - g[h], g[h], h});
  }
  // By decreasing slope (the lowest line as alpha grows has ever smaller slope); of equal
  // slopes only the lowest (then the smallest heading) can be on the envelope.
  std::sort(lines_.begin(), lines_.end(), [](const Line& a, const Line& b) {
    if (a.slope != b.slope) return a.slope > b.slope;
    if (a.intercept != b.intercept) return a.intercept < b.intercept;
    return a.h < b.h;
  });
  // Where line b (smaller slope) comes below line a.
  const auto crossing = [](const Line& a, const Line& b) {
    return (b.intercept - a.intercept) / (a.slope - b.slope);
  };
  // A line leaves the chain when the next one crosses the line before it no later than it does.
  chain_.clear();
  for (const Line& line : lines_) {
    if (!chain_.empty() && chain_.back().slope == line.slope) continue;  // a higher parallel
    while (chain_.size() >= 2 && crossing(chain_[chain_.size() - 2], line) <=
                                     crossing(chain_[chain_.size() - 2], chain_.back())) {
      chain_.pop_back();
    }
    chain_.push_back(line);
  }
  std::size_t k = 0;
  while (k + 1 < chain_.size() && crossing(chain_[k], chain_[k + 1]) <= alpha_low) ++k;
  for (; k + 1 < chain_.size(); ++k) {
    const double end = crossing(chain_[k], chain_[k + 1]);
    if (end >= alpha_high) break;
    pieces.push_back({end, chain_[k].h + 1});
  }
  pieces.push_back({alpha_high, chain_[k].h + 1});
}

std::vector<HeadingPiece> rl_headings_over_alpha(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
                                                 const Eigen::VectorXd& attractive,
                                                 double alpha_low, double alpha_high) {
  HeadingEnvelope envelope;
  std::vector<HeadingPiece> pieces;
  envelope.compute(repulsive, attractive, alpha_low, alpha_high, pieces);
  return pieces;
}

}  // namespace abcirl
