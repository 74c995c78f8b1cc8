#include <abcirl/experiments/pooled_mle.h>

namespace abcirl {

std::vector<EstimateRow> pooled_mle_rows(const Trajectory&, std::vector<TimingRow>&) { return {}; }

}  // namespace abcirl
