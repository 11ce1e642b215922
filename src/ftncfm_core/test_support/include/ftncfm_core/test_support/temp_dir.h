// A scratch directory per test, unique per process and name, removed with everything in it when the
// object goes out of scope (test fixtures shared by every package's tests; not installed).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace ftncfm::test {

// <tmp>/ftncfm_<name>_<pid>, without creating it: for scripts and nodes that make it themselves.
inline std::string scratchDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ftncfm_" + name + "_" + std::to_string(::getpid())))
      .string();
}

// The running gtest's name, so fixtures that make a directory per test never share one.
inline std::string currentTestName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info == nullptr ? "no_test" : info->name();
}

class TempDir {
 public:
  enum Scope { kPerProcess, kPerTest };
  // <tmp>/ftncfm_<name>[_<test name>]_<pid>, emptied and created.
  explicit TempDir(const std::string& name, Scope scope = kPerProcess)
      : path_(scratchDir(scope == kPerTest ? name + "_" + currentTestName() : name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace ftncfm::test
