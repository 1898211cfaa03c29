// The output directory of a run (`rlnav run`, `eval` and `train`, `rlnav.distributed.evaluate`
// and `train_apex`) while it writes into it: refused if it holds an earlier run (unless the run
// replaces or resumes it), locked against a second process writing into it at the same time,
// cleaned of the temporaries of killed writers, and removed again if the run fails before writing
// anything. One rule for every door: the command line and the Python binding use it alike.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rlnav {

/// A run directory that holds an earlier run (Python: FileExistsError).
class ExistingRunError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The default run directory of `run` and `eval`: runs/<name>-<YYYYmmdd-HHMMSS> (local time),
/// with `kind` ("eval") after the name when given: runs/<name>-eval-<time>.
std::filesystem::path DatedRunDirectory(const std::string& name, std::string_view kind = {});

class RunDirectory {
 public:
  /// What a directory that already holds files is to the command.
  enum class Existing {
    kRefuse,   ///< an ExistingRunError with `replace_hint` (the default)
    kReplace,  ///< --force: the run's outputs in it are removed, nothing else is touched
    kReuse,    ///< train --resume: kept as it is
  };

  /// Opens `dir` for a run whose output option is `option` ("--out", "out"). `outputs` are the
  /// names the run writes directly in it (removed by kReplace; a name ending in '*' is a prefix,
  /// one starting with '*' a suffix), `subdirs` the directories it creates in it, `replace_hint`
  /// how the door replaces an earlier run ("pass --force to replace the run in it"). Throws
  /// std::invalid_argument "<option>: ..." for an empty path, a path that is not a directory and
  /// a directory that another process holds (an exclusive flock on the directory, held until
  /// destruction), and ExistingRunError for a directory holding files (anything but empty
  /// directories) under kRefuse. The temporaries of writers that were killed
  /// (RemoveStaleTemporaries) are removed from it and its subdirectories first.
  RunDirectory(std::filesystem::path dir, std::string option, Existing existing,
               const std::vector<std::string>& outputs,
               const std::vector<std::string>& subdirs = {},
               std::string replace_hint = "pass --force to replace the run in it");
  /// Releases the lock. Unless Keep() was called, a directory this object created is removed
  /// again if it holds nothing but the (empty) subdirectories it made.
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  /// Marks the directory as holding results: it stays whatever happens next.
  void Keep() { keep_ = true; }

 private:
  /// Closes the lock and, unless kept, removes the (empty) directories this object made.
  void Release();

  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_;  // directories this object made, outermost first
  int lock_fd_ = -1;
  bool keep_ = false;
};

}  // namespace rlnav
