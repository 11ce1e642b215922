#include "ftncfm_core/job_files.h"

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace ftncfm {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& what, const std::string& path, const std::string& why) {
  throw std::invalid_argument(what + " '" + path + "' cannot be written (" + why + ")");
}

// `dir` or, when it does not exist, its nearest existing ancestor must be a writable folder.
void requireWritableAncestor(const std::string& what, const std::string& path, fs::path dir) {
  std::error_code error;
  while (!dir.empty() && !fs::exists(dir, error) && dir != dir.parent_path()) {
    dir = dir.parent_path();
  }
  if (!fs::is_directory(dir, error)) refuse(what, path, dir.string() + " is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) {
    refuse(what, path, dir.string() + " is not writable: " + std::strerror(errno));
  }
}

[[noreturn]] void failWrite(const std::string& path, const std::string& reason) {
  throw std::runtime_error("cannot write '" + path + "': " + reason);
}

}  // namespace

void requireInputFile(const std::string& what, const std::string& path) {
  if (path.empty()) throw std::invalid_argument(what + " is not given");
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw std::invalid_argument(what + " '" + path + "' does not exist or is not a file");
  }
}

void requireWritableFile(const std::string& what, const std::string& path) {
  if (path.empty()) throw std::invalid_argument(what + " is not given");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (fs::is_directory(status)) refuse(what, path, "it is a folder");
  // A device such as /dev/full would be replaced by the rename, not written.
  if (fs::exists(status) && !fs::is_regular_file(status)) refuse(what, path, "not a regular file");
  requireWritableAncestor(what, path, fs::absolute(path, error).parent_path());
}

void requireWritableFolder(const std::string& what, const std::string& path) {
  if (path.empty()) throw std::invalid_argument(what + " is not given");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (fs::exists(status) && !fs::is_directory(status)) refuse(what, path, "it is not a folder");
  requireWritableAncestor(what, path, fs::absolute(path, error));
}

void removeStaleTemporaries(const std::string& path, const std::string& marker) {
  const fs::path target(path);
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + marker;
  std::error_code error;
  for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  const fs::path target(path);
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) failWrite(path, error.message());
  removeStaleTemporaries(path, ".tmp");
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) failWrite(path, std::strerror(errno));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = n < 0 ? std::strerror(errno) : "nothing written";
      ::close(fd);
      ::unlink(temporary.c_str());
      failWrite(path, reason);
    }
    written += static_cast<size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  std::string reason = synced ? "" : std::strerror(errno);
  if (::close(fd) != 0 && synced) reason = std::strerror(errno);
  if (!reason.empty()) {
    ::unlink(temporary.c_str());
    failWrite(path, reason);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    failWrite(path, reason);
  }
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

void reportFileSizeLimitAsError() { std::signal(SIGXFSZ, SIG_IGN); }

}  // namespace ftncfm
