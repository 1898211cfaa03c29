// Whole-file input and atomic output shared by the loaders and the command-line tools.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace rlnav {

/// Returns the bytes of the file at `path`. Throws InputError ("<path>: cannot read file:
/// <reason>") if it does not exist, is a directory or cannot be read.
std::string ReadTextFile(const std::filesystem::path& path);

/// Writes `contents` to `path` so that readers see either the old file or the complete new one:
/// the bytes go to a fresh temporary file in the same directory, are flushed to disk, and the
/// temporary is renamed over `path`. Throws std::system_error naming the path on failure, leaving
/// no temporary behind.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace rlnav
