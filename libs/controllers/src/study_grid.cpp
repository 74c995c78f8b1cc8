#include <abcirl/controllers/study_grid.h>

namespace abcirl {

// Written as k/10 + 0.05 in decimal so each value is the double nearest 0.05, 0.15, ...

std::vector<double> study_grid_sigmas() {
  return {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35};
}

std::vector<double> study_grid_alphas() {
  return {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95};
}

}  // namespace abcirl
