// Whether two paths name one file, so that a command can refuse an output that would replace one
// of its inputs or another of its outputs (`rollout --actions A.csv --out A.csv`) before it does
// its work. Paths are compared by what they lead to, not by their text: symbolic links are
// followed, and hard links, "a/../b" and bind mounts name the file they reach.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rlnav {

/// What a path leads to. For a path that exists (symbolic links followed): its device and inode.
/// For one that does not exist yet (an output about to be created; a dangling link's target): the
/// device and inode of its nearest existing ancestor directory, resolved, and the rest of the path
/// below it ("run/checkpoint.rlckpt" when neither `run` nor the file exists yet).
struct FileIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  std::string rest;  ///< empty for a path that exists

  bool operator==(const FileIdentity&) const = default;
};

/// The identity of `path` (relative paths against the working directory). Never throws for a
/// path that cannot be resolved (a link loop, a component that is not a directory): such a path
/// is identified by its absolute, lexically normal text below the root.
FileIdentity IdentifyFile(const std::filesystem::path& path);

/// One file a command reads or writes, with the option that names it.
struct NamedFile {
  NamedFile(std::string option, std::filesystem::path path, std::string replaces = {})
      : option(std::move(option)), path(std::move(path)), replaces(std::move(replaces)) {}

  /// The option as the user wrote it ("--actions", "--out"), or what names a file the command
  /// derives ("--out's checkpoint.rlckpt", "record 'ep0'").
  std::string option;
  std::filesystem::path path;  ///< as given; empty: not used in this run (skipped)
  /// Outputs only: the option of the input this output is meant to rewrite (`train --resume
  /// DIR/checkpoint.rlckpt` continues the run in DIR and writes that checkpoint again); empty for
  /// none.
  std::string replaces;
};

/// Throws InputError (key: the output's option) if an output is the same file (IdentifyFile) as
/// an input or as an earlier output:
///   "--out: 'A.csv' is also --actions; an output may not replace an input"
///   "--model: 'run/summary.json' is also --out's summary.json; two outputs of one command may not
///   be one file"
/// The other file's path is added in parentheses when its text differs. Inputs may name one file
/// several times (nothing is destroyed by reading twice). Reads no file and writes nothing.
void RequireDistinctFiles(const std::vector<NamedFile>& inputs,
                          const std::vector<NamedFile>& outputs);

}  // namespace rlnav
