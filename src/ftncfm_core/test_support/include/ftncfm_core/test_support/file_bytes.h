// A file's bytes as a string ("" when it cannot be read): what tests compare outputs and logs by.
// Header-only, test use only.
#pragma once

#include <fstream>
#include <iterator>
#include <string>

namespace ftncfm::test {

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace ftncfm::test
