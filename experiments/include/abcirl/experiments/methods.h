#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/abc/scheme.h>
#include <abcirl/results/method_description.h>

namespace abcirl {

/// Registers every built-in kernel and scheme (libs/abc and libs/likelihood_scheme). Commands call
/// this once before reading a config or a --method flag. Idempotent.
void register_all_methods();

/// The indices (first, second) of the first label that equals an earlier one, or nullopt.
/// Callers pass canonical labels (Scheme::spec()), so that "grid/exponential" and
/// "grid/exponential:gamma=10", one method, count as the same.
std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(
    const std::vector<std::string>& labels);

/// The typed descriptions of `methods` that the results' sidecars carry (docs/formats.md), in
/// order, then that of `mle`, the pooled fit, when `pooled_mle`: each scheme and kernel by its
/// registered name with every parameter's value and default, as the registry read them.
std::vector<MethodDescription> describe_methods(const std::vector<MethodSpec>& methods,
                                                bool pooled_mle);

}  // namespace abcirl
