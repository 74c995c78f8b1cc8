#pragma once

#include <optional>
#include <span>
#include <vector>

namespace abcirl {

/// Order statistics of a sample (the report prints them: "median [Q1, Q3]" with the
/// number of values (every table reports medians and interquartile ranges over runs).
struct Summary {
  int count = 0;
  double median = 0.0;
  double lower_quartile = 0.0;
  double upper_quartile = 0.0;
  double mean = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
};

/// The p-quantile (0 <= p <= 1) by linear interpolation between order statistics (R's
/// default, type 7: h = (n - 1) p). Throws std::invalid_argument for an empty sample or p
/// outside [0, 1].
double quantile(std::span<const double> values, double p);

/// The middle value, or the mean of the two middle values for an even count (quantile(values,
/// 0.5) up to the last bit). Throws std::invalid_argument for an empty sample.
double median(std::span<const double> values);

/// median(values), or std::nullopt for an empty sample.
std::optional<double> median_or_none(std::span<const double> values);

/// Arithmetic mean; throws std::invalid_argument for an empty sample.
double mean(std::span<const double> values);

/// Median, quartiles, mean and range; std::nullopt for an empty sample (a table cell "n/a").
std::optional<Summary> summarize(std::span<const double> values);

/// Pearson's correlation coefficient of paired samples (x_i, y_i). std::nullopt when there
/// are fewer than 3 pairs or either sample has no spread (the coefficient does not exist);
/// throws std::invalid_argument when the sizes differ.
std::optional<double> pearson_correlation(std::span<const double> x, std::span<const double> y);

/// Number of values strictly greater than `threshold`.
int count_above(std::span<const double> values, double threshold);

}  // namespace abcirl
