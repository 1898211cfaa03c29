#include "rlnav/io/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include "rlnav/io/input_error.h"

namespace rlnav {
namespace {

[[noreturn]] void ThrowErrno(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

// Closes the descriptor and removes the temporary unless released (after the rename succeeded).
class TempFile {
 public:
  TempFile(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  int fd() const { return fd_; }
  const std::filesystem::path& path() const { return path_; }
  int Close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void Release() { released_ = true; }

 private:
  int fd_;
  std::filesystem::path path_;
  bool released_ = false;
};

}  // namespace

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError({path.string()}, "", "cannot read file: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path.string()}, "", std::string("cannot read file: ") + std::strerror(errno));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    throw InputError({path.string()}, "", "cannot read file: read error");
  }
  return std::move(buffer).str();
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  // A process-wide counter and the pid make the temporary name unique among concurrent writers;
  // O_EXCL guarantees it. The temporary lives beside the target so that rename(2) is atomic.
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  int fd = -1;
  std::filesystem::path temp;
  for (int attempt = 0; fd < 0; ++attempt) {
    std::string name = ".";
    name += path.filename().string();
    name += '.';
    name += std::to_string(::getpid());
    name += '.';
    name += std::to_string(counter.fetch_add(1));
    name += ".tmp";
    temp = dir / name;
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) {
      ThrowErrno(errno, "cannot write " + path.string() + ": cannot create " + temp.string());
    }
  }
  TempFile file(fd, temp);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(file.fd(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowErrno(errno, "cannot write " + temp.string());
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(file.fd()) != 0) ThrowErrno(errno, "cannot flush " + temp.string());
  if (file.Close() != 0) ThrowErrno(errno, "cannot close " + temp.string());
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    ThrowErrno(errno, "cannot rename " + temp.string() + " to " + path.string());
  }
  file.Release();
}

}  // namespace rlnav
