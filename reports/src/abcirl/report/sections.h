#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/report/claims.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/results.h>

namespace abcirl::report {

// Report sections that live in files of their own (report.cpp calls each once).

/// The first page: a short summary of the findings, the claims table with verdicts, the
/// deviations from the study, and the methods compared at a glance on the out-of-sample
/// scores (summary.cpp).
std::string summary_section(const ResultSet& results, const std::vector<Claim>& claims);

/// Out-of-sample scores per experiment with paired differences (comparison.cpp).
std::string comparison_section(const ResultSet& results);

/// The kernel-bandwidth study: score against bandwidth per experiment (bandwidth.cpp).
std::string bandwidth_section(const ResultSet& results, const std::vector<Figure>& figures);

/// Fig. 10: out-of-sample log score against kernel bandwidth, one panel per experiment;
/// std::nullopt without a bandwidth study in the results (bandwidth.cpp).
std::optional<Figure> bandwidth_figure(const ResultSet& results);

/// The bandwidth of a kernel relative to the study's (exponential: 10 / gamma; the Gaussian
/// kernels: the multiple c) and its family ("exponential", "gaussian", "gaussian-variance");
/// std::nullopt for other methods.
std::optional<std::pair<std::string, double>> relative_bandwidth(const std::string& method);

}  // namespace abcirl::report
