#pragma once

// Internal helpers for atomic output: write to a temporary sibling, then rename.

#include <filesystem>

namespace rlnav::render::internal {

/// Throws std::invalid_argument unless `path` names a file in an existing directory.
void RequireWritableTarget(const std::filesystem::path& path);

/// A fresh temporary name in the directory of `path`, keeping its extension (OpenCV's video
/// writer picks the container from it).
std::filesystem::path TempSibling(const std::filesystem::path& path);

}  // namespace rlnav::render::internal
