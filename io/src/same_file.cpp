#include "rlnav/io/same_file.h"

#include <sys/stat.h>

#include <system_error>

#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

// As many links as the kernel follows (ELOOP beyond), and as ResolveOutputPath.
constexpr int kMaxLinks = 40;

// `path` with a chain of symbolic links at its end followed by hand, so that a dangling link
// leads to the file a write through it would create (stat would only say it does not exist).
fs::path FollowLinks(fs::path path) {
  for (int hops = 0; hops < kMaxLinks; ++hops) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) break;
    std::error_code ec;
    const fs::path target = fs::read_symlink(path, ec);
    if (ec) break;
    path = target.is_absolute() ? target : path.parent_path() / target;
  }
  return path;
}

std::string Describe(const NamedFile& other, const NamedFile& file) {
  std::string text = other.option;
  if (other.path.lexically_normal() != file.path.lexically_normal()) {
    text += " (";
    text += Quote(other.path.string());
    text += ')';
  }
  return text;
}

[[noreturn]] void Conflict(const NamedFile& output, const NamedFile& other, const char* why) {
  throw InputError(
      {}, output.option,
      Quote(output.path.string()) + " is also " + Describe(other, output) + "; " + why);
}

}  // namespace

FileIdentity IdentifyFile(const std::filesystem::path& path) {
  const fs::path followed = FollowLinks(path);
  struct stat st {};
  if (::stat(followed.c_str(), &st) == 0) {
    return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino), {}};
  }
  // Not there yet: the existing part resolved (weakly_canonical follows its links), the rest as
  // text below it.
  std::error_code ec;
  fs::path full = fs::weakly_canonical(fs::absolute(followed, ec), ec);
  if (ec) full = fs::absolute(followed, ec).lexically_normal();
  if (full.filename().empty() && full.has_parent_path()) full = full.parent_path();  // "a/b/"
  fs::path rest = full.filename();
  fs::path dir = full.parent_path();
  while (::stat(dir.c_str(), &st) != 0) {
    if (dir == dir.parent_path()) return {0, 0, full.generic_string()};
    rest = dir.filename() / rest;
    dir = dir.parent_path();
  }
  return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino),
          rest.generic_string()};
}

void RequireDistinctFiles(const std::vector<NamedFile>& inputs,
                          const std::vector<NamedFile>& outputs) {
  std::vector<FileIdentity> in(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!inputs[i].path.empty()) in[i] = IdentifyFile(inputs[i].path);
  }
  std::vector<FileIdentity> out(outputs.size());
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    const NamedFile& output = outputs[j];
    if (output.path.empty()) continue;
    out[j] = IdentifyFile(output.path);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i].path.empty() || in[i] != out[j]) continue;
      if (!output.replaces.empty() && output.replaces == inputs[i].option) continue;
      Conflict(output, inputs[i], "an output may not replace an input");
    }
    for (std::size_t k = 0; k < j; ++k) {
      if (!outputs[k].path.empty() && out[k] == out[j]) {
        Conflict(output, outputs[k], "two outputs of one command may not be one file");
      }
    }
  }
}

}  // namespace rlnav
