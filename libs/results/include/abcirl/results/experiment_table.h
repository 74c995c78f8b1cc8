#pragma once

// One table of a results folder as CSV text, for tools other than abcirl's (a spreadsheet,
// pandas): `abcirl table` (docs/formats.md, "Results of an experiment").

#include <filesystem>
#include <optional>
#include <string>

namespace abcirl {

/// The CSV text of table `name` ("r2", "held_out") of the results folder `folder`, verified as
/// the report reads it (verified_files.h): with `run`, that run folder's own table; otherwise an
/// experiment-level table when the folder stores one of that name, else the run folders' tables
/// of that name under one header, in run order. Throws InputError naming the parameter and
/// value for a name that is not a plain name, and the file expected for a table not stored.
std::string experiment_table_text(const std::filesystem::path& folder, const std::string& name,
                                  const std::optional<std::string>& run = std::nullopt);

}  // namespace abcirl
