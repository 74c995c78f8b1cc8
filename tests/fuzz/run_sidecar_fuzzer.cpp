// libFuzzer target for the run sidecar (run.json) as `abcirl merge` and reuse read it
// (docs/formats.md, "Results of an experiment"): a results folder can come from anywhere (a
// copy, another machine, a damaged disk). The contract: any run.json either merges (its keys
// present and every checksum it records matching the files) or is refused with
// abcirl::InputError. Anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "run_sidecar_harness.h"
#include <abcirl/core/error.h>
#include <abcirl/core/temporary_folder.h>
#include <abcirl/experiments/batch.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Under TMPDIR, which scripts/fuzz.sh points at memory (/dev/shm).
  static const abcirl::TemporaryFolder folder("abcirl-fuzz-sidecar");
  const std::filesystem::path source = folder.path() / "source";
  const std::filesystem::path out = folder.path() / "merged";
  std::filesystem::remove_all(source);
  std::filesystem::remove_all(out);
  abcirl::fuzz::write_run_folder(source, std::string(reinterpret_cast<const char*>(data), size));
  try {
    abcirl::merge_results({source}, out);
  } catch (const abcirl::InputError&) {
    // The documented refusal.
  } catch (const std::exception& error) {
    std::fprintf(stderr, "merge escaped with a non-input error: %s\n", error.what());
    std::abort();
  }
  return 0;
}
