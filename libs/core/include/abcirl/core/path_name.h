#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace abcirl {

/// Longest name accepted by path_name_problem(), in bytes: a file name may hold 255 bytes, and
/// a temporary adds ".partial-<host>-<pid>" (core/atomic_file.h) to it.
inline constexpr std::size_t kMaxPathNameBytes = 100;

/// Why `name` cannot become one component of an output path, or nullopt when it can. Every
/// name that abcirl turns into a file or folder name (a config's `name`, `infer --name`, a
/// trajectory's name) goes through this one check, so that no name can point outside its
/// results folder ("." or ".."), hide itself (a leading '.'), look like a flag (a leading
/// '-') or a temporary (".partial-"), or break a CSV row (',' or a newline). Accepted: 1 to
/// kMaxPathNameBytes of ASCII letters, digits, '_', '-' and '.', starting with a letter, a digit
/// or '_'.
std::optional<std::string> path_name_problem(std::string_view name);

/// Throws InputError "where: 'key' = 'name': <what path_name_problem says>" unless
/// `name` is a valid path name.
void require_path_name(std::string_view name, const std::string& where, const std::string& key);

}  // namespace abcirl
