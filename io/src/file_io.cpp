#include "rlnav/io/file_io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstring>
#include <system_error>
#include <utility>
#include <vector>

#include "rlnav/io/input_error.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void ThrowErrno(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

fs::path DirectoryOf(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "an unusual file";
}

// Closes the descriptor and removes the temporary unless released (after the rename succeeded).
class TempFile {
 public:
  TempFile(int fd, fs::path path) : fd_(fd), path_(std::move(path)) {}
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  int fd() const { return fd_; }
  const fs::path& path() const { return path_; }
  int Close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void Release() { released_ = true; }

 private:
  int fd_;
  fs::path path_;
  bool released_ = false;
};

// Makes a rename in `dir` durable; not every file system supports fsync on a directory.
void SyncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// Flushes, closes and renames `file` onto `target` (already resolved); `shown` names the output
// in messages as the caller gave it.
void Commit(TempFile& file, const fs::path& target, const fs::path& shown) {
  if (::fsync(file.fd()) != 0) ThrowErrno(errno, "cannot write " + shown.string());
  if (file.Close() != 0) ThrowErrno(errno, "cannot write " + shown.string());
  if (::rename(file.path().c_str(), target.c_str()) != 0) {
    ThrowErrno(errno, "cannot rename " + file.path().string() + " to " + target.string());
  }
  file.Release();
  SyncDirectory(DirectoryOf(target));
}

// The process id and counter of a TemporarySibling name, or false for any other name.
bool ParseTemporaryName(const std::string& name, long* pid) {
  if (name.size() < 2 || name.front() != '.') return false;
  std::string_view rest(name);
  std::size_t tmp = rest.rfind(".tmp");
  if (tmp == std::string_view::npos) return false;
  const std::string_view suffix = rest.substr(tmp + 4);
  if (!suffix.empty() && (suffix.front() != '.' || suffix.find('.', 1) != std::string_view::npos ||
                          suffix.size() < 2)) {
    return false;
  }
  rest = rest.substr(0, tmp);  // ".<file name>.<pid>.<n>"
  long fields[2] = {0, 0};
  for (long& field : fields) {
    const std::size_t dot = rest.rfind('.');
    if (dot == std::string_view::npos || dot + 1 == rest.size()) return false;
    const std::string_view digits = rest.substr(dot + 1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), field);
    if (ec != std::errc() || end != digits.data() + digits.size() || field < 0) return false;
    rest = rest.substr(0, dot);
  }
  if (rest.size() < 2) return false;  // "." and a file name
  *pid = fields[1];
  return *pid > 0;
}

bool ProcessRuns(long pid) {
  if (pid == static_cast<long>(::getpid())) return true;
  if (pid > INT_MAX) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

[[noreturn]] void FailToRead(const fs::path& path, const std::string& detail) {
  throw InputError({path.string()}, "", detail);
}

[[noreturn]] void FailTooLarge(const fs::path& path, std::uintmax_t bytes,
                               const FileSizeLimit& limit) {
  FailToRead(path, std::to_string(bytes) + " bytes, more than the " + FormatByteCount(limit.bytes) +
                       " " + std::string(limit.kind) + " may have");
}

}  // namespace

std::string FormatByteCount(std::uintmax_t bytes) {
  constexpr std::pair<std::uintmax_t, const char*> kUnits[] = {
      {std::uintmax_t{1} << 30, "GiB"}, {std::uintmax_t{1} << 20, "MiB"}, {1024, "KiB"}};
  for (const auto& [unit, name] : kUnits) {
    if (bytes >= unit && bytes % unit == 0) return std::to_string(bytes / unit) + " " + name;
  }
  return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
}

std::string ReadTextFile(const fs::path& path, const FileSizeLimit& limit) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer (it is refused below); reads of a
  // regular file ignore the flag.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) FailToRead(path, std::string("cannot read file: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    FailToRead(path, std::string("cannot read file: ") + std::strerror(errno));
  }
  // A device or a FIFO has no size to check and may never end (/dev/zero, /dev/urandom).
  if (S_ISDIR(st.st_mode)) FailToRead(path, "cannot read file: is a directory");
  if (!S_ISREG(st.st_mode)) {
    FailToRead(
        path, std::string("cannot read file: is ") + FileKind(st.st_mode) + ", not a regular file");
  }
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > limit.bytes) FailTooLarge(path, size, limit);
  // Read until the end, at most one byte past the limit, so that a file that grows while it is
  // read is stopped too (st_size is only where the reading starts; /proc files report 0).
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(size));
  std::vector<char> chunk(std::size_t{1} << 16);
  for (;;) {
    // bytes.size() <= limit.bytes here; one byte more than the room shows a file past the limit.
    const std::uintmax_t room = limit.bytes - bytes.size();
    const std::size_t want =
        room < chunk.size() ? static_cast<std::size_t>(room) + 1 : chunk.size();
    const ssize_t n = ::read(fd, chunk.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) FailToRead(path, std::string("cannot read file: ") + std::strerror(errno));
    if (n == 0) break;
    bytes.append(chunk.data(), static_cast<std::size_t>(n));
    if (bytes.size() > limit.bytes) FailTooLarge(path, bytes.size(), limit);
  }
  return bytes;
}

fs::path ResolveOutputPath(const fs::path& path) {
  if (path.empty()) throw InputError({}, "", "expected an output file name, got an empty path");
  fs::path p = path;
  for (int links = 0; links <= 40; ++links) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return p;  // a new file (or a dangling link's target)
      ThrowErrno(errno, "cannot write " + path.string());
    }
    if (S_ISREG(st.st_mode)) return p;
    if (!S_ISLNK(st.st_mode)) {
      std::string detail = "is ";
      detail += FileKind(st.st_mode);
      if (p != path) detail += " (the target of the link, " + p.string() + ")";
      detail += ", not a regular file; refusing to replace it";
      throw InputError({path.string()}, "", detail);
    }
    std::string target(static_cast<std::size_t>(PATH_MAX), '\0');
    const ssize_t n = ::readlink(p.c_str(), target.data(), target.size());
    if (n < 0) ThrowErrno(errno, "cannot read the link " + p.string());
    target.resize(static_cast<std::size_t>(n));
    // /dev/stdout and /dev/fd/N lead to /proc/self/fd/N: an open file of this process (a
    // terminal, a pipe, or a shell redirection's file, which a rename would unlink under it).
    if (target.starts_with("/proc/")) {
      throw InputError({path.string()}, "",
                       "is a link to an open file descriptor (" + target +
                           "), not a regular file; refusing to replace it (name a file instead)");
    }
    const fs::path next(target);
    p = next.is_absolute() ? next : DirectoryOf(p) / next;
  }
  throw InputError({path.string()}, "", "too many levels of symbolic links");
}

fs::path TemporarySibling(const fs::path& path, std::string_view suffix) {
  // A process-wide counter and the pid make the name unique among concurrent writers.
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += path.filename().string();
  name += '.';
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter.fetch_add(1));
  name += ".tmp";
  name += suffix;
  return DirectoryOf(path) / name;
}

void WriteFileAtomically(const fs::path& path, std::string_view contents) {
  const fs::path target = ResolveOutputPath(path);
  // The temporary lives beside the target so that rename(2) is atomic; O_EXCL guarantees that
  // no other writer's file is reused.
  int fd = -1;
  fs::path temp;
  for (int attempt = 0; fd < 0; ++attempt) {
    temp = TemporarySibling(target);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) {
      ThrowErrno(errno, "cannot write " + path.string() + ": cannot create " + temp.string());
    }
  }
  TempFile file(fd, temp);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && ::fchmod(file.fd(), st.st_mode & 07777) != 0) {
    ThrowErrno(errno, "cannot write " + path.string() + ": cannot set the permissions");
  }
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(file.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowErrno(errno, "cannot write " + path.string());
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  Commit(file, target, path);
}

void CommitTemporaryFile(const fs::path& temp, const fs::path& path) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    ThrowErrno(error, "cannot write " + path.string() + ": cannot reopen " + temp.string());
  }
  TempFile file(fd, temp);
  Commit(file, ResolveOutputPath(path), path);
}

int RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return 0;
  int removed = 0;
  for (const fs::directory_entry& entry : it) {
    long pid = 0;
    if (!ParseTemporaryName(entry.path().filename().string(), &pid)) continue;
    if (entry.is_symlink(ec) || ProcessRuns(pid)) continue;
    if (entry.is_regular_file(ec)) {
      if (fs::remove(entry.path(), ec)) ++removed;
    } else if (entry.is_directory(ec)) {  // a record directory written whole, then renamed
      if (fs::remove_all(entry.path(), ec) > 0 && !ec) ++removed;
    }
  }
  return removed;
}

}  // namespace rlnav
