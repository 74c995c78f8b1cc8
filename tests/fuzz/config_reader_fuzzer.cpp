// libFuzzer target for the experiment config reader (experiments/configs/README.md).
// The contract: any text either gives a config whose every value is in its documented range,
// or throws abcirl::InputError. Anything else (a crash, a sanitizer report, a leak, any other
// exception escaping) is a reader bug, which libFuzzer reports as a crash.
//
// An accepted config must also survive what `abcirl run` does with it next: its canonical JSON
// (recorded in every sidecar and hashed into the reuse fingerprint) must parse back to the same
// canonical JSON, or a rerun would not recognise its own results.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <abcirl/core/error.h>
#include <abcirl/experiments/config.h>

namespace {

[[noreturn]] void accepted_bad_config(const std::string& what) {
  std::fprintf(stderr, "config reader accepted a bad config: %s\n", what.c_str());
  std::abort();
}

bool valid_parameters(const abcirl::FieldParameters& theta) {
  return std::isfinite(theta.sigma) && theta.sigma > 0.0 && theta.alpha >= 0.0 &&
         theta.alpha <= 1.0;
}

void check_config(const abcirl::ExperimentConfig& config) {
  if (config.name.empty()) accepted_bad_config("an empty name");
  if (config.ais.empty()) accepted_bad_config("no AIs");
  for (const abcirl::FieldParameters& ai : config.ais) {
    if (!valid_parameters(ai)) accepted_bad_config("an AI's sigma or alpha out of range");
  }
  if (config.obstacle_sets.empty()) accepted_bad_config("no obstacle sets");
  if (config.world.max_transitions < 1) accepted_bad_config("max_transitions < 1");
  if (config.world.obstacles.count < 1) accepted_bad_config("obstacle_count < 1");
  if (config.secondary) {
    const abcirl::SecondaryConfig& secondary = *config.secondary;
    if (!(secondary.alpha >= 0.0 && secondary.alpha <= 1.0)) {
      accepted_bad_config("secondary.alpha out of range");
    }
    if (!std::isfinite(secondary.switching.trigger_distance) ||
        !(secondary.switching.trigger_distance > 0.0)) {
      accepted_bad_config("secondary.trigger_distance out of range");
    }
    if (secondary.switching.engaged_steps < 1) accepted_bad_config("engaged_steps < 1");
  }
  if (config.methods.empty()) accepted_bad_config("no methods");
  if (config.field_evaluation != "fast" && config.field_evaluation != "reference") {
    accepted_bad_config("field_evaluation " + config.field_evaluation);
  }
  for (const int t : config.snapshot_steps) {
    if (t < 0) accepted_bad_config("a negative snapshot step");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const abcirl::ExperimentConfig config = abcirl::parse_experiment_config(text, "fuzz.json");
    check_config(config);
    const std::string canonical = config.canonical_json();
    std::string again;
    try {
      again = abcirl::parse_experiment_config(canonical, "canonical.json").canonical_json();
    } catch (const abcirl::InputError& error) {
      accepted_bad_config(std::string("its canonical JSON is refused: ") + error.what());
    }
    if (again != canonical) accepted_bad_config("its canonical JSON does not round-trip");
  } catch (const abcirl::InputError&) {
    // The documented refusal.
  }
  return 0;
}
