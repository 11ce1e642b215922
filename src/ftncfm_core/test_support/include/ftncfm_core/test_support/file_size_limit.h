// The soft file-size limit (RLIMIT_FSIZE) of this test process for one scope, for the "disk full
// on an output" faults of issue 15. It does not touch SIGXFSZ: code under test that writes must
// ignore the signal itself (reportFileSizeLimitAsError), or the test process is killed, which is
// the failure such a test exists to catch.
#pragma once

#include <sys/resource.h>

namespace ftncfm::test {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &limited) == 0;
  }
  ~FileSizeLimit() { ::setrlimit(RLIMIT_FSIZE, &saved_); }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  bool ok_ = false;
};

}  // namespace ftncfm::test
