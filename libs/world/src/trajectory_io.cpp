#include <cmath>
#include <optional>
#include <sstream>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

const std::vector<std::string> kInitialObstacleColumns = {"index", "x", "y", "heading"};
const std::vector<std::string> kPerStepObstacleColumns = {"t", "index", "x", "y"};

void write_comment(std::ostream& out, const std::string& comment) {
  std::istringstream lines(comment);
  std::string line;
  while (std::getline(lines, line)) out << "# " << line << '\n';
}

std::string join(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ",") + name;
  return joined;
}

std::vector<Points> read_per_step_obstacles(const CsvTable& table,
                                            const std::vector<Transition>& transitions) {
  std::vector<Points> track(transitions.size());
  std::vector<std::vector<Vec2>> columns(transitions.size());
  long long current_t = -1;
  long long next_index = 0;
  for (const CsvRow& row : table.rows()) {
    const long long t = row.integer(0);
    const long long index = row.integer(1);
    const Vec2 position(row.number(2), row.number(3));
    // t < 0 must not pass as "the same step": before the first row current_t is -1.
    if (t != current_t || t < 0) {
      if (t != current_t + 1) {
        row.fail(0, "t = " + std::to_string(current_t + 1) +
                        " (rows grouped by t, every transition's t in order)");
      }
      current_t = t;
      next_index = 0;
    }
    if (t >= static_cast<long long>(transitions.size())) {
      row.fail(0, "t < " + std::to_string(transitions.size()) + " (the transitions' count)");
    }
    if (index != next_index) row.fail(1, "index = " + std::to_string(next_index));
    ++next_index;
    columns[static_cast<std::size_t>(t)].push_back(position);
  }
  if (current_t + 1 != static_cast<long long>(transitions.size())) {
    throw InputError(table.source() + ": obstacles end at t = " + std::to_string(current_t) +
                     ": expected positions for every t up to " +
                     std::to_string(transitions.size() - 1));
  }
  for (std::size_t k = 0; k < columns.size(); ++k) {
    track[k].resize(2, static_cast<Eigen::Index>(columns[k].size()));
    for (std::size_t j = 0; j < columns[k].size(); ++j) {
      track[k].col(static_cast<Eigen::Index>(j)) = columns[k][j];
    }
  }
  return track;
}

ObstacleSet initial_obstacles_from(const CsvTable& table) {
  ObstacleSet set;
  set.positions.resize(2, static_cast<Eigen::Index>(table.rows().size()));
  for (std::size_t j = 0; j < table.rows().size(); ++j) {
    const CsvRow& row = table.rows()[j];
    if (row.integer(0) != static_cast<long long>(j)) row.fail(0, "index = " + std::to_string(j));
    set.positions(0, static_cast<Eigen::Index>(j)) = row.number(1);
    set.positions(1, static_cast<Eigen::Index>(j)) = row.number(2);
    const long long heading = row.integer(3);
    if (heading < 1 || heading > kHeadingCount) row.fail(3, "an integer heading in 1..360");
    set.headings.push_back(static_cast<int>(heading));
  }
  if (set.size() == 0) throw InputError(table.source() + ": no obstacles: expected at least one");
  return set;
}

}  // namespace

void write_transitions(std::ostream& out, const Trajectory& trajectory) {
  out << join(kTransitionColumns) << '\n';
  for (const Transition& step : trajectory.transitions) {
    out << step.t << ',' << format_double(step.position.x()) << ','
        << format_double(step.position.y()) << ',' << step.heading << ','
        << format_double(step.next_position.x()) << ',' << format_double(step.next_position.y())
        << ',' << format_double(step.goal.x()) << ',' << format_double(step.goal.y()) << ','
        << (trajectory.controllers_known ? to_string(step.controller) : "unknown") << '\n';
  }
}

void write_initial_obstacles(std::ostream& out, const ObstacleSet& obstacles) {
  out << join(kInitialObstacleColumns) << '\n';
  for (int j = 0; j < obstacles.size(); ++j) {
    out << j << ',' << format_double(obstacles.positions(0, j)) << ','
        << format_double(obstacles.positions(1, j)) << ',' << obstacles.headings[j] << '\n';
  }
}

void write_obstacles_per_step(std::ostream& out, const Trajectory& trajectory) {
  out << join(kPerStepObstacleColumns) << '\n';
  for (int k = 0; k < trajectory.size(); ++k) {
    const Points& positions = trajectory.obstacles[k];
    for (Eigen::Index j = 0; j < positions.cols(); ++j) {
      out << trajectory.transitions[k].t << ',' << j << ',' << format_double(positions(0, j)) << ','
          << format_double(positions(1, j)) << '\n';
    }
  }
}

namespace {

// Writes `write`'s text into `file`, zstd-compressed when the file's name ends in ".zst"
// (docs/formats.md, "Compressed tables").
template <typename Write>
void write_text_of(AtomicFile& file, const Write& write) {
  if (!is_compressed(file.path())) {
    write(file.stream());
    return;
  }
  ZstdOutputStream out(file.stream());
  write(out);
  out.finish();
}

}  // namespace

void write_trajectory(const Trajectory& trajectory, const TrajectoryFiles& files,
                      const std::string& comment) {
  AtomicFile transitions(files.transitions);
  write_text_of(transitions, [&](std::ostream& out) {
    write_comment(out, comment);
    write_transitions(out, trajectory);
  });
  AtomicFile obstacles(files.obstacles);
  write_text_of(obstacles, [&](std::ostream& out) {
    write_comment(out, comment);
    if (trajectory.initial_obstacles) {
      write_initial_obstacles(out, *trajectory.initial_obstacles);
    } else {
      write_obstacles_per_step(out, trajectory);
    }
  });
  obstacles.commit();
  transitions.commit();
}

std::vector<Transition> read_transitions(const std::filesystem::path& path,
                                         const TrajectoryChecks& checks, bool* controllers_known) {
  const CsvTable table = CsvTable::read(path);
  // The controller column is optional: without it nobody says who was in control.
  const std::vector<std::string> unlabelled(kTransitionColumns.begin(),
                                            kTransitionColumns.end() - 1);
  const bool has_controller = table.header() != unlabelled;
  if (has_controller) table.require_header(kTransitionColumns);
  // Known from the first row on: a column mixing "unknown" with roles is refused.
  std::optional<bool> known;
  if (!has_controller) known = false;
  if (table.rows().empty())
    throw InputError(path.string() + ": no transitions: expected at least one row");
  std::vector<Transition> transitions;
  transitions.reserve(table.rows().size());
  for (const CsvRow& row : table.rows()) {
    Transition step;
    const long long t = row.integer(0);
    if (t != static_cast<long long>(transitions.size())) {
      row.fail(0, "t = " + std::to_string(transitions.size()) + " (0, 1, 2, ... in order)");
    }
    step.t = static_cast<int>(t);
    step.position = Vec2(row.number(1), row.number(2));
    const long long heading = row.integer(3);
    if (heading < 1 || heading > kHeadingCount) row.fail(3, "an integer heading in 1..360");
    step.heading = static_cast<int>(heading);
    step.next_position = Vec2(row.number(4), row.number(5));
    step.goal = Vec2(row.number(6), row.number(7));
    for (const std::size_t column : {1UL, 2UL, 4UL, 5UL, 6UL, 7UL}) {
      // Beyond this the fields' squared distances overflow or lose every digit of a step.
      if (std::abs(row.number(column)) > kMaxCoordinate) {
        row.fail(column, "a coordinate within " + format_significant(kMaxCoordinate, 3) +
                             " of the origin (the obstacles move within radius 50 of it)");
      }
    }
    if (has_controller) {
      const std::string& controller = row.text(8);
      const bool unknown = controller == "unknown";
      if (!known) known = !unknown;
      if (unknown && *known) {
        row.fail(8, "'primary' or 'secondary' (as in the rows before; 'unknown' only in all rows)");
      } else if (unknown) {
        step.controller = ControllerRole::kPrimary;
      } else if (!*known) {
        row.fail(8, "'unknown' (as in the rows before)");
      } else if (controller == "primary") {
        step.controller = ControllerRole::kPrimary;
      } else if (controller == "secondary") {
        step.controller = ControllerRole::kSecondary;
      } else {
        row.fail(8, "'primary', 'secondary' or 'unknown'");
      }
    }
    const double length = (step.next_position - step.position).norm();
    if (std::abs(length - kStepLength) > checks.step_length_tolerance) {
      // Finite coordinates can still give an infinite length (1e308 - -1e308), which
      // format_double refuses: it must stay an InputError, not an internal error.
      const std::string shown = std::isfinite(length) ? format_double(length) : "beyond 1e308";
      throw InputError(
          row.where(4) + ": step length " + shown +
          " from (x, y) to (next_x, next_y): expected 0.13 (one move, docs/model.md 1)");
    }
    const Vec2 expected = step.position + kStepLength * heading_vector(step.heading);
    if ((expected - step.next_position).norm() > checks.position_tolerance) {
      throw InputError(row.where(3) + ": 'heading' = " + std::to_string(step.heading) +
                       " does not point from (x, y) to (next_x, next_y): expected the step's "
                       "heading, " +
                       std::to_string(heading_of(step.next_position - step.position)));
    }
    if (!transitions.empty() &&
        (transitions.back().next_position - step.position).norm() > checks.position_tolerance) {
      throw InputError(row.where(1) + ": (x, y) = (" + format_double(step.position.x()) + ", " +
                       format_double(step.position.y()) +
                       "): expected the previous row's (next_x, next_y)");
    }
    transitions.push_back(step);
  }
  if (controllers_known != nullptr) *controllers_known = known.value_or(true);
  return transitions;
}

ObstacleSet read_initial_obstacles(const std::filesystem::path& path) {
  const CsvTable table = CsvTable::read(path);
  table.require_header(kInitialObstacleColumns);
  return initial_obstacles_from(table);
}

Trajectory read_trajectory(const TrajectoryFiles& files, const ObstacleOptions& motion,
                           const TrajectoryChecks& checks) {
  Trajectory trajectory;
  trajectory.transitions =
      read_transitions(files.transitions, checks, &trajectory.controllers_known);
  const CsvTable obstacles = CsvTable::read(files.obstacles);
  if (obstacles.header() == kInitialObstacleColumns) {
    trajectory.initial_obstacles = initial_obstacles_from(obstacles);
    const long long positions =
        static_cast<long long>(trajectory.initial_obstacles->positions.cols()) * trajectory.size();
    if (positions > checks.max_track_positions) {
      throw InputError(
          files.obstacles.string() + ": " +
          std::to_string(trajectory.initial_obstacles->positions.cols()) + " obstacles over " +
          std::to_string(trajectory.size()) + " steps are " + std::to_string(positions) +
          " positions (" + format_significant(16e-9 * static_cast<double>(positions), 2) +
          " GB in memory): expected at most " + std::to_string(checks.max_track_positions) +
          " (raise it with --max-track-positions)");
    }
    trajectory.obstacles = obstacle_track(*trajectory.initial_obstacles, trajectory.size(), motion);
  } else if (obstacles.header() == kPerStepObstacleColumns) {
    trajectory.obstacles = read_per_step_obstacles(obstacles, trajectory.transitions);
  } else {
    throw InputError(files.obstacles.string() + ":" +
                     std::to_string(obstacles.comments().size() + 1) + ": header '" +
                     join(obstacles.header()) + "': expected '" + join(kInitialObstacleColumns) +
                     "' (initial state) or '" + join(kPerStepObstacleColumns) + "' (per step)");
  }
  return trajectory;
}

}  // namespace abcirl
