#include "checkpoint_file.h"

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/job_files.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace ftncfm::models {
namespace {

constexpr char kMagic[8] = {'F', 'T', 'N', 'C', 'F', 'M', 'C', 'K'};

template <typename T>
void putInt(std::string& out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

void putBytes32(std::string& out, const std::string& bytes) {
  putInt<uint32_t>(out, static_cast<uint32_t>(bytes.size()));
  out += bytes;
}

void putBytes64(std::string& out, const std::string& bytes) {
  putInt<uint64_t>(out, bytes.size());
  out += bytes;
}

// Sequential reader that reports truncation with the file's name.
class Reader {
 public:
  Reader(const std::string& path, const std::string& bytes, size_t end)
      : path_(path), bytes_(bytes), end_(end) {}
  template <typename T>
  T getInt() {
    need(sizeof(T));
    T value = 0;
    for (size_t i = 0; i < sizeof(T); ++i) {
      value |= static_cast<T>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    }
    pos_ += sizeof(T);
    return value;
  }
  std::string getBytes(uint64_t size) {
    need(size);
    std::string result = bytes_.substr(pos_, size);
    pos_ += size;
    return result;
  }
  size_t position() const { return pos_; }

 private:
  void need(uint64_t size) const {
    if (size > end_ - pos_) {
      throw std::runtime_error("checkpoint '" + path_ +
                               "' is malformed (a field runs past the end)");
    }
  }
  const std::string& path_;
  const std::string& bytes_;
  size_t end_;
  size_t pos_ = sizeof(kMagic);
};

}  // namespace

void writeCheckpointFile(const std::string& path, const CheckpointFile& file) {
  std::string out(kMagic, sizeof(kMagic));
  putInt<uint32_t>(out, file.version);
  putBytes32(out, file.kind);
  putBytes64(out, file.header);
  putInt<uint32_t>(out, static_cast<uint32_t>(file.blobs.size()));
  for (const auto& [name, data] : file.blobs) {
    putBytes32(out, name);
    putBytes64(out, data);
  }
  putInt<uint64_t>(out, fnv1a64(out));

  writeFileAtomically(path, out);  // names the file and the reason (a full disk) on failure
}

CheckpointFile readCheckpointFile(const std::string& path, const std::string& expected_kind,
                                  uint32_t expected_version) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error("cannot open checkpoint '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(stream)),
                          std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw std::runtime_error("'" + path + "' is not an ftncfm checkpoint (bad magic)");
  }
  if (bytes.size() < sizeof(kMagic) + 4 + 8) {
    throw std::runtime_error("checkpoint '" + path + "' is truncated");
  }
  const size_t body = bytes.size() - 8;
  Reader reader(path, bytes, body);
  CheckpointFile file;
  file.version = reader.getInt<uint32_t>();
  if (file.version != expected_version) {
    throw std::runtime_error("checkpoint '" + path + "' has format version " +
                             std::to_string(file.version) + "; this build reads version " +
                             std::to_string(expected_version));
  }
  uint64_t stored = 0;
  for (size_t i = 0; i < 8; ++i) {
    stored |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[body + i])) << (8 * i);
  }
  if (stored != fnv1a64(bytes.substr(0, body))) {
    throw std::runtime_error("checkpoint '" + path +
                             "' is corrupt or truncated (checksum mismatch)");
  }
  file.kind = reader.getBytes(reader.getInt<uint32_t>());
  if (file.kind != expected_kind) {
    throw std::runtime_error("checkpoint '" + path + "' holds a " + file.kind + ", expected a " +
                             expected_kind);
  }
  file.header = reader.getBytes(reader.getInt<uint64_t>());
  const uint32_t blobs = reader.getInt<uint32_t>();
  for (uint32_t b = 0; b < blobs; ++b) {
    std::string name = reader.getBytes(reader.getInt<uint32_t>());
    file.blobs[name] = reader.getBytes(reader.getInt<uint64_t>());
  }
  if (reader.position() != body) {
    throw std::runtime_error("checkpoint '" + path + "' is malformed (trailing bytes)");
  }
  return file;
}

}  // namespace ftncfm::models
