#pragma once

#include <string>

namespace abcirl {

/// Run folder name "ai<k>-set<NN>" of a study run (docs/formats.md, "Results folders").
std::string run_folder_name(int ai, long long set);

/// File-name form of a method label (steps/<slug>.csv): '/' and ':' become '_', '=' becomes '-'.
std::string method_slug(const std::string& method);

/// a < b with digit runs compared as numbers ("experiment2" before "experiment10").
bool natural_less(const std::string& a, const std::string& b);

}  // namespace abcirl
