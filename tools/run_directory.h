// The output directory of `rlnav run`, `eval` and `train` while the command writes into it: refused
// if it holds an earlier run (unless the command replaces or resumes it), locked against a second
// command writing into it at the same time, cleaned of the temporaries of killed writers, and
// removed again if the command fails before writing anything.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/io/same_file.h"

namespace rlnav::tools {

/// The default run directory of `run` and `eval`: runs/<name>-<YYYYmmdd-HHMMSS> (local time),
/// with `kind` ("eval") after the name when given: runs/<name>-eval-<time>.
std::filesystem::path DatedRunDirectory(const std::string& name, std::string_view kind = {});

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

class RunDirectory {
 public:
  /// What a directory that already holds files is to the command.
  enum class Existing {
    kRefuse,   ///< an error naming `force_flag` (the default)
    kReplace,  ///< --force: the command's outputs in it are removed, nothing else is touched
    kReuse,    ///< train --resume: kept as it is
  };

  /// Opens `dir` for a command whose output option is `option` ("--out"). `outputs` are the names
  /// the command writes directly in it (removed by kReplace; a name ending in '*' is a prefix),
  /// `subdirs` the directories it creates in it. Throws UsageError (exit 2) for an empty path, a
  /// path that is not a directory, a directory holding files (anything but empty directories)
  /// under kRefuse, and a directory that
  /// another process holds (an exclusive flock on the directory, held until destruction). The
  /// temporaries of writers that were killed (RemoveStaleTemporaries) are removed from it and its
  /// subdirectories first.
  RunDirectory(std::filesystem::path dir, std::string option, Existing existing,
               std::initializer_list<std::string_view> outputs,
               std::initializer_list<std::string_view> subdirs = {});
  /// Releases the lock. Unless Keep() was called, a directory this object created is removed
  /// again if it holds nothing but the (empty) subdirectories it made.
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  /// Marks the directory as holding results: it stays whatever happens next.
  void Keep() { keep_ = true; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_;  // directories this object made, outermost first
  int lock_fd_ = -1;
  bool keep_ = false;
};

}  // namespace rlnav::tools
