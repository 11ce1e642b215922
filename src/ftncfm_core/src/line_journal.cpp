#include "ftncfm_core/line_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ftncfm {

LineJournal::LineJournal(const std::string& what, const std::string& path, const std::string& key,
                         const LineReader& restore)
    : what_(what), path_(path) {
  if (path_.empty()) return;
  std::string kept = key + "\n";
  {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string bytes = text.str();
    size_t begin = 0;
    bool key_matches = false;
    for (size_t end = bytes.find('\n'); end != std::string::npos; end = bytes.find('\n', begin)) {
      // Only lines ended by '\n' are whole: a kill mid-write leaves the last one without it.
      const std::string line = bytes.substr(begin, end - begin);
      begin = end + 1;
      if (!key_matches) {
        key_matches = line == key;
        if (!key_matches) break;
        continue;
      }
      if (!restore(line)) break;
      kept += line + "\n";
      ++restored_;
    }
    replaced_other_ = !bytes.empty() && !key_matches;
  }
  std::error_code error;
  const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot write the " + what_ + " '" + path_ +
                             "': " + std::strerror(errno));
  }
  writeAll(kept);
}

LineJournal::~LineJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void LineJournal::writeAll(const std::string& text) {
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw std::runtime_error("cannot write the " + what_ + " '" + path_ +
                               "': " + (n < 0 ? std::strerror(errno) : "nothing written"));
    }
    written += static_cast<size_t>(n);
  }
}

void LineJournal::append(const std::string& line) {
  if (path_.empty()) return;
  writeAll(line + "\n");
  ++appended_;
}

void LineJournal::remove() {
  if (path_.empty()) return;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace ftncfm
