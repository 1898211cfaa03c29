#include "rlnav/run/run_directory.h"

#include <ctime>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"

namespace rlnav {

std::filesystem::path DatedRunDirectory(const std::string& name, std::string_view kind) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  std::string dir = name + "-";
  if (!kind.empty()) dir += std::string(kind) + "-";
  return std::filesystem::path("runs") / (dir + stamp);
}

namespace {

namespace fs = std::filesystem;

// A pattern with a '*' at its end matches by prefix, one with a '*' at its start by suffix.
bool Matches(const std::string& name, std::string_view pattern) {
  if (!pattern.empty() && pattern.back() == '*') {
    return name.starts_with(pattern.substr(0, pattern.size() - 1));
  }
  if (!pattern.empty() && pattern.front() == '*') return name.ends_with(pattern.substr(1));
  return name == pattern;
}

// True if `dir` holds anything but (empty) directories: an earlier run's outputs.
bool HoldsFiles(const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir, ec)) {
    if (!e.is_directory(ec) || e.is_symlink(ec)) return true;
  }
  return false;
}

}  // namespace

RunDirectory::RunDirectory(fs::path dir, std::string option, Existing existing,
                           const std::vector<std::string>& outputs,
                           const std::vector<std::string>& subdirs, std::string replace_hint)
    : dir_(std::move(dir)) {
  if (dir_.empty())
    throw std::invalid_argument(option + ": expected a directory, got an empty path");
  std::error_code ec;
  const fs::file_status status = fs::status(dir_, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw std::invalid_argument(option + ": " + Quote(dir_.string()) +
                                " exists and is not a directory");
  }
  // The directories that do not exist yet, outermost first, so that a failure can remove them.
  for (fs::path p = dir_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir_, ec);
  if (ec) {
    Release();  // the levels it did make
    throw std::invalid_argument(option + ": cannot create " + Quote(dir_.string()) + ": " +
                                ec.message());
  }

  // An flock on the directory itself: no lock file to leave behind, released when the process
  // ends however it ends.
  lock_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) {
    const int error = errno;
    Release();
    throw std::invalid_argument(option + ": cannot open " + Quote(dir_.string()) + ": " +
                                std::strerror(error));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    Release();
    if (error == EWOULDBLOCK) {
      throw std::invalid_argument(option + ": " + Quote(dir_.string()) +
                                  " is in use: another rlnav process is writing into it");
    }
    throw std::invalid_argument(option + ": cannot lock " + Quote(dir_.string()) + ": " +
                                std::strerror(error));
  }

  // From here on a failure (a refused run, a file system error) releases the lock and removes
  // the directories this object made, as the destructor would: the constructor's caller never
  // gets an object to destroy, and a long-lived process (Python) would keep both.
  try {
    // Temporaries of writers that were killed (SIGKILL, power loss), here and one level down
    // (episode records, run/episodes/epNNN).
    // The directories are listed first: removing a temporary record directory while iterating
    // would pull it from under the iterator.
    std::vector<fs::path> dirs{dir_};
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir_, ec)) {
      if (e.is_directory(ec) && !e.is_symlink(ec)) dirs.push_back(e.path());
    }
    for (const fs::path& d : dirs) {
      if (fs::is_directory(d, ec)) RemoveStaleTemporaries(d);
    }

    if (HoldsFiles(dir_)) {
      if (existing == Existing::kRefuse) {
        const std::string holder = Quote(dir_.string());
        throw ExistingRunError(option + ": " + holder +
                               " already holds files; choose another "
                               "directory or " +
                               replace_hint);
      }
      if (existing == Existing::kReplace) {
        for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {
          const std::string name = e.path().filename().string();
          for (const std::string& pattern : outputs) {
            if (Matches(name, pattern)) {
              fs::remove_all(e.path());
              break;
            }
          }
        }
      }
    }
    for (const std::string& sub : subdirs) {
      if (!fs::exists(dir_ / sub, ec)) {
        fs::create_directories(dir_ / sub);
        created_.push_back(dir_ / sub);
      }
    }
  } catch (...) {
    Release();
    throw;
  }
}

RunDirectory::~RunDirectory() {
  Release();
}

void RunDirectory::Release() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  if (keep_) return;
  // fs::remove removes only empty directories: anything written stays.
  std::error_code ec;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it)
    fs::remove(*it, ec);
  created_.clear();
}

}  // namespace rlnav
