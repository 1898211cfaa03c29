#pragma once

// Internal helper for output paths; the atomic writing itself is rlnav/io/file_io.h's.

#include <filesystem>

namespace rlnav::render::internal {

/// Throws std::invalid_argument unless `path` names a file in an existing directory.
void RequireWritableTarget(const std::filesystem::path& path);

}  // namespace rlnav::render::internal
