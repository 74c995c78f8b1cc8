#include <cmath>

#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl {
namespace {

constexpr int kMaxIterations = 200;
constexpr double kRelativeTolerance = 1e-9;

// d NLL / d beta and d^2 NLL / d beta^2 at `beta`: along ray u the chain rule gives u . g and
// u' H u.
std::pair<double, double> derivatives(const LikelihoodData& data,
                                      const std::vector<RayColumns>& rays, double beta) {
  double slope = 0.0;
  double curvature = 0.0;
  for (const RayColumns& ray : rays) {
    if (ray.columns.empty()) continue;
    const Eigen::Vector2d u(ray.alpha, 1.0 - ray.alpha);
    const NllEvaluation e = data.evaluate(beta * u, ray.columns);
    slope += u.dot(e.gradient);
    curvature += u.dot(e.hessian * u);
  }
  return {slope, curvature};
}

}  // namespace

double fit_beta_along_rays(const LikelihoodData& data, const std::vector<RayColumns>& rays,
                           double beta_min, double beta_max) {
  bool any = false;
  for (const RayColumns& ray : rays) any = any || !ray.columns.empty();
  if (!any) return beta_min;
  double low = beta_min;
  double high = beta_max;
  if (derivatives(data, rays, low).first >= 0.0) return low;
  if (derivatives(data, rays, high).first <= 0.0) return high;
  double beta = std::sqrt(low * high);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const auto [slope, curvature] = derivatives(data, rays, beta);
    (slope > 0.0 ? high : low) = beta;
    double next = curvature > 0.0 ? beta - slope / curvature : low;
    if (!(next > low && next < high)) next = std::sqrt(low * high);
    const bool converged = std::abs(next - beta) <= kRelativeTolerance * beta;
    beta = next;
    if (converged) break;
  }
  return beta;
}

}  // namespace abcirl
