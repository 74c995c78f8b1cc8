#pragma once

// The run folder that the run-sidecar fuzzer (run_sidecar_fuzzer.cpp) and the corpus replay
// (tests/core/fuzz_corpus_test.cpp) give `abcirl merge`: fixed tables, and the input as its
// run.json. The seeds in tests/data/fuzz/run_sidecar/ record these tables' checksums.

#include <filesystem>
#include <string>
#include <string_view>

#include <abcirl/core/atomic_file.h>
#include <abcirl/experiments/batch.h>

namespace abcirl::fuzz {

/// The text of every table of the fixed run: one header and one row each.
inline std::string fixed_table(const std::string& name) {
  if (name == "timings")
    return "experiment,ai,set,method,phase,seconds,evaluations\nf,1,1,n/a,read,0.5,0\n";
  return "experiment,ai,set\nf,1,1\n";
}

/// Writes <source>/runs/ai1-set01/ with the fixed tables and `sidecar` as its run.json.
inline void write_run_folder(const std::filesystem::path& source, std::string_view sidecar) {
  const std::filesystem::path run = source / "runs" / "ai1-set01";
  for (const std::string& table : batch_tables()) {
    write_file_atomically(run / (table + ".csv"), fixed_table(table));
  }
  write_file_atomically(run / "run.json", sidecar);
}

}  // namespace abcirl::fuzz
