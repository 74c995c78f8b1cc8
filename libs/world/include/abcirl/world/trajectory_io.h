#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include <abcirl/world/trajectory.h>

namespace abcirl {

/// The two files of a trajectory (docs/formats.md): the transitions table, and the obstacles
/// either as an initial state ("index,x,y,heading", positions before step 0, which docs/model.md 1
/// motion turns into every later position) or per step ("t,index,x,y", positions at each
/// decision, for recorded data where the motion is unknown).
struct TrajectoryFiles {
  std::filesystem::path transitions;
  std::filesystem::path obstacles;
};

/// Tolerances of the reader's checks.
struct TrajectoryChecks {
  double step_length_tolerance = 1e-6;  ///< | |x' - x| - 0.13 | must not exceed this
  double position_tolerance = 1e-6;     ///< x_{t+1} = x'_t and x' = x + 0.13 u(h), within this
  /// An initial-state obstacles file is expanded to every step's positions in memory (16 bytes
  /// each): obstacles x steps above this is refused before anything is allocated, rather than
  /// failing later for want of memory. The default, 1e8 (1.6 GB), is 400 times the study's
  /// largest run (120 x 2000).
  long long max_track_positions = 100'000'000;
};

/// Largest |coordinate| of a position or goal that read_transitions() accepts: the study's
/// plane is a disc of radius 50 (docs/model.md 1), and far beyond it the fields' squared
/// distances overflow.
inline constexpr double kMaxCoordinate = 1e6;

/// Header of the transitions table.
inline const std::vector<std::string> kTransitionColumns = {
    "t", "x", "y", "heading", "next_x", "next_y", "goal_x", "goal_y", "controller"};

void write_transitions(std::ostream& out, const Trajectory& trajectory);
void write_initial_obstacles(std::ostream& out, const ObstacleSet& obstacles);
void write_obstacles_per_step(std::ostream& out, const Trajectory& trajectory);

/// Writes both files atomically, each zstd-compressed when its name ends in ".zst"
/// (docs/formats.md, "Compressed tables"); obstacles as the initial state when the trajectory
/// has one.
/// `comment` (may be empty) goes, line by line behind '#', at the top of both files.
void write_trajectory(const Trajectory& trajectory, const TrajectoryFiles& files,
                      const std::string& comment);

/// Reads and validates a trajectory. Throws InputError naming file:line:column and the bad
/// value for: a missing or empty file, a wrong header or field count (a truncated file), a
/// non-number, t not 0, 1, 2, ... in order, a heading outside 1..360, a step whose length is
/// not 0.13, x' inconsistent with the heading, x_{t+1} != x'_t, a controller other than
/// primary/secondary, obstacles missing for a step or listed out of order, and an initial state
/// whose expansion would exceed checks.max_track_positions.
Trajectory read_trajectory(const TrajectoryFiles& files, const ObstacleOptions& motion = {},
                           const TrajectoryChecks& checks = {});

/// The part of read_trajectory() that reads the transitions table. The `controller` column
/// may be absent, or `unknown` in every row (recorded data that does not say who was in
/// control): then every Transition::controller is kPrimary and `controllers_known`, when
/// given, is set false (docs/formats.md).
std::vector<Transition> read_transitions(const std::filesystem::path& path,
                                         const TrajectoryChecks& checks = {},
                                         bool* controllers_known = nullptr);

/// Reads an initial-state obstacles table ("index,x,y,heading").
ObstacleSet read_initial_obstacles(const std::filesystem::path& path);

}  // namespace abcirl
