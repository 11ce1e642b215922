#include "ftncfm_core/checksum.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace ftncfm {

uint64_t fnv1a64(const uint8_t* data, size_t n, uint64_t basis) {
  uint64_t hash = basis;
  for (size_t i = 0; i < n; ++i) {
    hash ^= data[i];
    hash *= kFnv1a64Prime;
  }
  return hash;
}

std::string hex64(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string fileChecksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path + " to checksum it");
  std::vector<char> buffer(1 << 20);
  uint64_t hash = kFnv1a64OffsetBasis;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = fnv1a64(std::string_view(buffer.data(), static_cast<size_t>(in.gcount())), hash);
  }
  if (in.bad()) throw std::runtime_error("read error in " + path);
  return hex64(hash);
}

}  // namespace ftncfm
