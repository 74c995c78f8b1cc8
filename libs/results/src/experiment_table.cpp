#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/path_name.h>
#include <abcirl/results/experiment_table.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {

namespace fs = std::filesystem;

namespace {

std::string csv_text(const CsvTable& table) {
  std::string text;
  const auto add_line = [&text](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) text += ',';
      text += fields[i];
    }
    text += '\n';
  };
  add_line(table.header());
  std::vector<std::string> fields;
  for (const CsvRow& row : table.rows()) {
    fields.clear();
    for (std::size_t i = 0; i < row.size(); ++i) fields.push_back(row.text(i));
    add_line(fields);
  }
  return text;
}

}  // namespace

std::string experiment_table_text(const fs::path& folder, const std::string& name,
                                  const std::optional<std::string>& run) {
  require_path_name(name, "abcirl table", "table");
  const std::string file = name + ".csv";
  if (run) {
    require_path_name(*run, "abcirl table", "--run");
    return read_verified(folder / "runs" / *run / file);
  }
  if (fs::exists(stored_file(folder / file))) return read_verified(folder / file);
  if (!stores_run_tables(folder, file)) {
    throw InputError(stored_file(folder / file).string() + ": not found, nor a '" + file +
                     "' in its run folders: expected a table of docs/formats.md (r2, scores, "
                     "held_out, ...)");
  }
  return csv_text(read_run_tables(folder, file));
}

}  // namespace abcirl
