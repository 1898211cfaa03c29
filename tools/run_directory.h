// What every command that writes files checks first: its output paths (resolved, temporaries of
// killed writers removed) and that no output replaces an input. The run directory itself is the
// run layer's (rlnav/run/run_directory.h).
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/io/same_file.h"
#include "rlnav/run/run_directory.h"

namespace rlnav::tools {

/// What every command that writes an output file does first: resolves `path` as
/// ResolveOutputPath does (a symbolic link's target; a FIFO, a device or /dev/stdout is refused
/// before the work, not after it) and removes the temporaries that killed writers left in the
/// target's directory (RemoveStaleTemporaries; files of live processes and anything else are left
/// alone). Returns the resolved path.
std::filesystem::path PrepareOutputFile(const std::filesystem::path& path);

/// What every command that reads and writes files checks before its work: no output is one of its
/// inputs or another of its outputs (rlnav::RequireDistinctFiles: paths compared by the file they
/// reach). Throws UsageError (exit 2) "--out: 'A.csv' is also --actions; an output may not replace
/// an input".
void CheckDistinctFiles(const std::vector<NamedFile>& inputs,
                        const std::vector<NamedFile>& outputs);

/// The run directory rules (rlnav/run/run_directory.h), shared with the Python doors.
using rlnav::DatedRunDirectory;
using rlnav::RunDirectory;

}  // namespace rlnav::tools
