#pragma once

#include <abcirl/abc/kernel.h>

namespace abcirl {

/// log w = -gamma d (report eq. 6; docs/model.md 4). gamma > 0, default 10.
class ExponentialKernel : public Kernel {
 public:
  explicit ExponentialKernel(double gamma = 10.0) : gamma_(gamma) {}
  void log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const override;
  ForecastTemperature temperature(double) const override { return {"gamma", gamma_}; }

 private:
  double gamma_;
};

/// The study's Gaussian kernel read literally (report eq. 5; docs/model.md 4): log w = -d^2 / s
/// with s the population standard deviation of the step's distances (the report calls sigma^2 "the
/// standard deviation"). s = 0 gives a uniform posterior. `bandwidth` c > 0 scales the
/// kernel's width for the bandwidth study: log w = -d^2 / (c s); c = 1 is the study's kernel.
class GaussianKernel : public Kernel {
 public:
  explicit GaussianKernel(double bandwidth = 1.0) : bandwidth_(bandwidth) {}
  void log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const override;
  /// s, the population standard deviation of the distances.
  double step_scale(const Eigen::VectorXd& distances) const override;
  /// s = 0: every weight 0 (no information).
  void log_weights_at_scale(const Eigen::VectorXd& distances, double scale,
                            Eigen::VectorXd& out) const override;
  ForecastTemperature temperature(double scale) const override {
    return scale == 0.0 ? ForecastTemperature{} : ForecastTemperature{"s", scale};
  }

 private:
  double bandwidth_;
};

/// The textbook reading, log w = -d^2 / (2 (c s)^2), as an extra kernel (docs/model.md 4); the
/// bandwidth multiple c > 0 scales the standard deviation (c = 1: the textbook kernel).
class GaussianVarianceKernel : public Kernel {
 public:
  explicit GaussianVarianceKernel(double bandwidth = 1.0) : bandwidth_(bandwidth) {}
  void log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const override;
  /// s, the population standard deviation of the distances.
  double step_scale(const Eigen::VectorXd& distances) const override;
  /// s = 0: every weight 0 (no information).
  void log_weights_at_scale(const Eigen::VectorXd& distances, double scale,
                            Eigen::VectorXd& out) const override;
  ForecastTemperature temperature(double scale) const override {
    return scale == 0.0 ? ForecastTemperature{} : ForecastTemperature{"s", scale};
  }

 private:
  double bandwidth_;
};

/// Population standard deviation of `values` (divides by n).
double population_standard_deviation(const Eigen::VectorXd& values);

}  // namespace abcirl
