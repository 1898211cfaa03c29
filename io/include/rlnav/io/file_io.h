// Whole-file input and atomic output shared by the loaders, the writers of every module and the
// command-line tools.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

namespace rlnav {

/// The most bytes ReadTextFile reads of a file, and what such a file is called in the message.
/// Each reader of a user's file passes its format's limit (kYamlFileSizeLimit in
/// rlnav/scenarios/yaml_node.h, kCsvFileSizeLimit in rlnav/io/csv.h, kJsonFileSizeLimit in
/// rlnav/io/json.h), so that a huge or endless input is a clear error instead of the machine's
/// memory. The default is no limit (the checksummed binary formats, checked against their headers).
struct FileSizeLimit {
  std::uintmax_t bytes = std::numeric_limits<std::uintmax_t>::max();  ///< the most a file may have
  std::string_view kind = "a file";  ///< e.g. "a YAML file" ("... the 1 MiB a YAML file may have")
};

/// "1 MiB", "4 KiB", "1 GiB" for an exact multiple of a binary unit, else "<n> bytes": how limits
/// are written in messages.
std::string FormatByteCount(std::uintmax_t bytes);

/// Returns the bytes of the regular file (or link to one) at `path`, at most `limit.bytes` of them.
/// Throws InputError "<path>: cannot read file: <reason>" if it does not exist, cannot be read, is
/// a directory ("is a directory"), or is not a regular file ("is a character device, not a regular
/// file": /dev/zero, a FIFO, a socket; refused before anything is read, and without waiting for a
/// FIFO's writer), and InputError "<path>: 9437184 bytes, more than the 1 MiB a YAML file may
/// have" if it is larger than the limit, or grows beyond it while it is read.
std::string ReadTextFile(const std::filesystem::path& path, const FileSizeLimit& limit = {});

/// Where an atomic write of `path` goes: `path` itself if it does not exist or is a regular file;
/// for a symbolic link (or a chain of them, at most 40) the file it finally names, so that the
/// write replaces the link's target and keeps the link. Throws InputError ("<path>: is a FIFO,
/// not a regular file; refusing to replace it") for a directory, FIFO, socket or device node, for a
/// link into /proc (/dev/stdout, /dev/fd/N: a file this process has open) and for a link loop.
std::filesystem::path ResolveOutputPath(const std::filesystem::path& path);

/// A fresh name beside `path` for a temporary that will be renamed onto it:
/// ".<file name>.<pid>.<n>.tmp<suffix>" (`suffix` is for writers that pick a format by the
/// extension, e.g. ".avi"). RemoveStaleTemporaries recognises these names.
std::filesystem::path TemporarySibling(const std::filesystem::path& path,
                                       std::string_view suffix = "");

/// Writes `contents` to `path` so that readers see either the old file or the complete new one:
/// the bytes go to a fresh temporary file (TemporarySibling) in the directory of
/// ResolveOutputPath(path), every write is checked, the file is flushed to disk and renamed over
/// the target, and the directory is flushed. A replaced file keeps its permission bits. Throws
/// InputError as ResolveOutputPath, and std::system_error naming the path and the reason ("No
/// space left on device") on failure, leaving no temporary behind and the old file untouched.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

/// Completes a temporary a third-party writer filled (a video encoder): flushes `temp` to disk,
/// renames it onto ResolveOutputPath(path) and flushes the directory. `temp` must be in the
/// target's directory (TemporarySibling of the resolved path). Throws as WriteFileAtomically and
/// removes `temp` on failure.
void CommitTemporaryFile(const std::filesystem::path& temp, const std::filesystem::path& path);

/// Removes the temporaries (TemporarySibling names: files, and directories written whole before
/// a rename) in `dir` whose writer process no longer runs (killed before it could rename or remove
/// them), and returns how many it removed. Temporaries
/// of live processes are left alone; a missing directory removes nothing.
int RemoveStaleTemporaries(const std::filesystem::path& dir);

}  // namespace rlnav
