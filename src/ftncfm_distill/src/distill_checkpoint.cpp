#include "ftncfm_distill/distill_checkpoint.h"

#include <cstring>
#include <stdexcept>

#include "ftncfm_distill/atomic_file.h"

namespace ftncfm {
namespace distill {
namespace {

constexpr char kMagic[8] = {'F', 'T', 'N', 'C', 'F', 'M', 'D', 'S'};

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t hash = 14695981039346656037ull;
  for (size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= 1099511628211ull;
  }
  return hash;
}

void putU64(std::string& out, uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

void putBytes(std::string& out, const std::string& bytes) {
  putU64(out, bytes.size());
  out += bytes;
}

class Reader {
 public:
  Reader(const std::string& path, const std::string& bytes, size_t end)
      : path_(path), bytes_(bytes), end_(end) {}
  uint64_t getU64() {
    need(8);
    uint64_t value = 0;
    for (int i = 0; i < 8; ++i) {
      value |= static_cast<uint64_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    }
    pos_ += 8;
    return value;
  }
  std::string getBytes() {
    const uint64_t size = getU64();
    need(size);
    std::string result = bytes_.substr(pos_, size);
    pos_ += size;
    return result;
  }

 private:
  void need(uint64_t size) const {
    if (size > end_ - pos_) {
      throw std::runtime_error("distill checkpoint '" + path_ + "' is malformed");
    }
  }
  const std::string& path_;
  const std::string& bytes_;
  size_t end_;
  size_t pos_ = sizeof(kMagic);
};

}  // namespace

void writeDistillCheckpoint(const std::string& path, const DistillCheckpoint& checkpoint) {
  std::string out(kMagic, sizeof(kMagic));
  putU64(out, kDistillCheckpointVersion);
  putBytes(out, checkpoint.header);
  putU64(out, checkpoint.blobs.size());
  for (const auto& [name, bytes] : checkpoint.blobs) {
    putBytes(out, name);
    putBytes(out, bytes);
  }
  putU64(out, fnv1a64(out.data(), out.size()));
  writeFileAtomically(path, out);
}

DistillCheckpoint readDistillCheckpoint(const std::string& path) {
  const std::string bytes = readFile(path);
  if (bytes.size() < sizeof(kMagic) + 16 ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw std::runtime_error("'" + path + "' is not a distill checkpoint");
  }
  const size_t body = bytes.size() - 8;
  uint64_t stored = 0;
  for (int i = 0; i < 8; ++i) {
    stored |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[body + i])) << (8 * i);
  }
  if (stored != fnv1a64(bytes.data(), body)) {
    throw std::runtime_error("distill checkpoint '" + path + "' is corrupt (checksum mismatch)");
  }
  Reader reader(path, bytes, body);
  const uint64_t version = reader.getU64();
  if (version != kDistillCheckpointVersion) {
    throw std::runtime_error("distill checkpoint '" + path + "' has format version " +
                             std::to_string(version) + "; this build reads version " +
                             std::to_string(kDistillCheckpointVersion));
  }
  DistillCheckpoint checkpoint;
  checkpoint.header = reader.getBytes();
  const uint64_t blobs = reader.getU64();
  for (uint64_t b = 0; b < blobs; ++b) {
    std::string name = reader.getBytes();
    checkpoint.blobs[name] = reader.getBytes();
  }
  return checkpoint;
}

}  // namespace distill
}  // namespace ftncfm
