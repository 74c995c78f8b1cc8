// libFuzzer target for the trajectory reader (docs/formats.md, "What the reader
// refuses"). The reader's contract: any bytes either give a trajectory that satisfies every
// documented check, or throw abcirl::InputError. Anything else (a crash, a sanitizer report, a
// leak, any other exception escaping) is a reader bug, which libFuzzer reports as a crash.
//
// Input layout: bytes before the first NUL are the transitions file and bytes after it the
// obstacles file, read together by read_trajectory() (so the cross-checks between the two files
// run). An input without a NUL is read on its own as a transitions file, as an initial-state
// obstacles file and as a bare CSV table. The CSV reader refuses NUL bytes, so the separator
// never hides a case the files themselves could hold.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <sys/mman.h>
#include <sys/types.h>
#include <unistd.h>

#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/world/trajectory_io.h>

namespace {

namespace fs = std::filesystem;

// An in-memory file (memfd) that the reader opens by path, /proc/self/fd/<n>: the reader's public
// interface takes paths and has no in-memory form for a trajectory. Memory, not disk: on a
// disk-backed /tmp two file writes per input cost ~20x the fuzzing itself. And nothing is left
// on any file system, even when a crash ends the process.
class MemoryFile {
 public:
  explicit MemoryFile(const char* name) : descriptor_(::memfd_create(name, 0)) {
    if (descriptor_ < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    path_ = "/proc/self/fd/" + std::to_string(descriptor_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  const fs::path& path() const { return path_; }

  /// Replaces the whole content by `bytes`.
  void assign(std::string_view bytes) const {
    if (::ftruncate(descriptor_, 0) != 0) {
      std::perror("ftruncate");
      std::abort();
    }
    std::size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::pwrite(descriptor_, bytes.data() + written, bytes.size() - written,
                                 static_cast<off_t>(written));
      if (n <= 0) {
        std::perror("pwrite");
        std::abort();
      }
      written += static_cast<std::size_t>(n);
    }
  }

 private:
  int descriptor_;
  fs::path path_;
};

// A broken invariant of an accepted file: the reader let through what it promises to refuse.
[[noreturn]] void accepted_bad_input(const char* what) {
  std::fprintf(stderr, "trajectory reader accepted a bad file: %s\n", what);
  std::abort();
}

bool finite(const abcirl::Vec2& point) {
  return std::isfinite(point.x()) && std::isfinite(point.y());
}

void check_transitions(const std::vector<abcirl::Transition>& transitions) {
  if (transitions.empty()) accepted_bad_input("no transitions");
  for (std::size_t k = 0; k < transitions.size(); ++k) {
    const abcirl::Transition& step = transitions[k];
    if (step.t != static_cast<int>(k)) accepted_bad_input("t out of order");
    if (step.heading < 1 || step.heading > abcirl::kHeadingCount) accepted_bad_input("heading");
    if (!finite(step.position) || !finite(step.next_position) || !finite(step.goal)) {
      accepted_bad_input("a non-finite number");
    }
    if (std::abs((step.next_position - step.position).norm() - abcirl::kStepLength) > 1e-6) {
      accepted_bad_input("a step whose length is not 0.13");
    }
  }
}

void check_obstacle_set(const abcirl::ObstacleSet& obstacles) {
  if (obstacles.size() == 0) accepted_bad_input("no obstacles");
  if (obstacles.positions.cols() != obstacles.size()) {
    accepted_bad_input("headings and positions differ in count");
  }
  for (const int heading : obstacles.headings) {
    if (heading < 1 || heading > abcirl::kHeadingCount) accepted_bad_input("obstacle heading");
  }
  if (!obstacles.positions.allFinite()) accepted_bad_input("a non-finite obstacle position");
}

// Runs `read`; only InputError may come out of it.
template <typename Read>
void expect_valid_or_input_error(const Read& read) {
  try {
    read();
  } catch (const abcirl::InputError&) {
    // The documented refusal.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  static const MemoryFile transitions_file("fuzz.transitions.csv");
  static const MemoryFile obstacles_file("fuzz.obstacles.csv");
  const fs::path& transitions = transitions_file.path();
  const fs::path& obstacles = obstacles_file.path();
  const std::size_t separator = input.find('\0');
  if (separator != std::string_view::npos) {
    transitions_file.assign(input.substr(0, separator));
    obstacles_file.assign(input.substr(separator + 1));
    expect_valid_or_input_error([&] {
      const abcirl::Trajectory trajectory = abcirl::read_trajectory({transitions, obstacles});
      check_transitions(trajectory.transitions);
      if (trajectory.obstacles.size() != trajectory.transitions.size()) {
        accepted_bad_input("obstacles missing for a step");
      }
      if (trajectory.initial_obstacles) check_obstacle_set(*trajectory.initial_obstacles);
      for (const abcirl::Points& positions : trajectory.obstacles) {
        if (!positions.allFinite()) accepted_bad_input("a non-finite obstacle position");
      }
    });
    return 0;
  }
  transitions_file.assign(input);
  expect_valid_or_input_error([&] { check_transitions(abcirl::read_transitions(transitions)); });
  expect_valid_or_input_error(
      [&] { check_obstacle_set(abcirl::read_initial_obstacles(transitions)); });
  expect_valid_or_input_error([&] {
    const abcirl::CsvTable table = abcirl::CsvTable::parse(input, "fuzz.csv");
    for (const abcirl::CsvRow& row : table.rows()) {
      if (row.size() != table.header().size()) accepted_bad_input("a row of the wrong width");
      for (std::size_t column = 0; column < row.size(); ++column) {
        expect_valid_or_input_error([&] {
          if (!std::isfinite(row.number(column))) accepted_bad_input("a non-finite number");
        });
        expect_valid_or_input_error([&] { (void)row.integer(column); });
      }
    }
  });
  return 0;
}
