#pragma once

// Assembly: the experiment-level tables and sidecar of a results folder from its run folders.
// Private to the experiments library; merge_results (batch.h) is built on it.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace abcirl {

/// Concatenates the tables of `runs` (folders under out/runs/) under one header, and writes
/// the batch sidecar from `first_run`'s sidecar, with the checksums of the tables but
/// timings.csv ("files") and of each run's run.json ("run_sidecars"). Every file is staged before
/// any is replaced, so a failure leaves the previous tables and sidecar as they were.
/// Then the held-out tables (held_out.csv, and held_out_closed_loop.csv when the config asks
/// for the closed-loop check, computed on `threads` threads: the bytes do not depend on it).
void assemble(const std::filesystem::path& out, const nlohmann::json& first_run,
              const std::vector<std::string>& runs, int threads = 1);

/// True when out's tables and sidecar are exactly the bytes assemble() would write now, so
/// that a rerun of a complete, unchanged result writes nothing and needs no write access.
bool assembly_is_current(const std::filesystem::path& out, const nlohmann::json& first_run,
                         const std::vector<std::string>& runs);

}  // namespace abcirl
