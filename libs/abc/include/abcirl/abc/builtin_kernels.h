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

/// A kernel whose width is c s: a bandwidth multiple c > 0 of s, the population standard
/// deviation of the step's distances (docs/model.md 4). s = 0 gives a uniform posterior (every
/// weight 0: every cell predicts the same, no information). The Gaussian kernels differ only in
/// how the width enters the log weight (log_weights_at_width()).
class StepScaledKernel : public Kernel {
 public:
  explicit StepScaledKernel(double bandwidth) : bandwidth_(bandwidth) {}
  void log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const override;
  /// s, the population standard deviation of the distances.
  double step_scale(const Eigen::VectorXd& distances) const override;
  void log_weights_at_scale(const Eigen::VectorXd& distances, double scale,
                            Eigen::VectorXd& out) const override;
  ForecastTemperature temperature(double scale) const override {
    return scale == 0.0 ? ForecastTemperature{} : ForecastTemperature{"s", scale};
  }

 protected:
  /// log w of `distances` at width c s > 0.
  virtual void log_weights_at_width(const Eigen::VectorXd& distances, double width,
                                    Eigen::VectorXd& out) const = 0;

 private:
  double bandwidth_;
};

/// The study's Gaussian kernel read literally (report eq. 5; docs/model.md 4): log w = -d^2 / s
/// with s the population standard deviation of the step's distances (the report calls sigma^2 "the
/// standard deviation"). `bandwidth` c > 0 scales the kernel's width for the bandwidth study:
/// log w = -d^2 / (c s); c = 1 is the study's kernel.
class GaussianKernel : public StepScaledKernel {
 public:
  explicit GaussianKernel(double bandwidth = 1.0) : StepScaledKernel(bandwidth) {}

 protected:
  void log_weights_at_width(const Eigen::VectorXd& distances, double width,
                            Eigen::VectorXd& out) const override;
};

/// The textbook reading, log w = -d^2 / (2 (c s)^2), as an extra kernel (docs/model.md 4); the
/// bandwidth multiple c > 0 scales the standard deviation (c = 1: the textbook kernel).
class GaussianVarianceKernel : public StepScaledKernel {
 public:
  explicit GaussianVarianceKernel(double bandwidth = 1.0) : StepScaledKernel(bandwidth) {}

 protected:
  void log_weights_at_width(const Eigen::VectorXd& distances, double width,
                            Eigen::VectorXd& out) const override;
};

/// Population standard deviation of `values` (divides by n).
double population_standard_deviation(const Eigen::VectorXd& values);

}  // namespace abcirl
