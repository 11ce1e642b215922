#include "ftncfm_core/dataset_cache.h"

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/job_files.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ftncfm {
namespace {

constexpr char kMagic[8] = {'F', 'T', 'N', 'C', 'F', 'M', 'D', 'S'};
constexpr size_t kPrefixBytes = 8 + 4 + 4 + 8 + 8;
constexpr size_t kIoBufferBytes = 1 << 20;

std::runtime_error cacheError(const std::string& path, const std::string& problem) {
  return std::runtime_error("data set cache '" + path + "': " + problem);
}

// Little-endian encoding, independent of the host's byte order.
template <typename T>
void putLittleEndian(uint8_t* out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) out[i] = static_cast<uint8_t>(value >> (8 * i));
}
template <typename T>
T getLittleEndian(const uint8_t* in) {
  T value = 0;
  for (size_t i = 0; i < sizeof(T); ++i) value |= static_cast<T>(in[i]) << (8 * i);
  return value;
}

// Receives the payload bytes; hashes them and optionally writes them to a file.
class PayloadSink {
 public:
  explicit PayloadSink(std::FILE* file = nullptr) : file_(file) {}

  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    hash_ = fnv1a64(p, n, hash_);
    size_ += n;
    if (file_ && n > 0 && std::fwrite(p, 1, n, file_) != n) {
      throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
    }
  }
  template <typename T>
  void integer(T value) {
    uint8_t buf[sizeof(T)];
    putLittleEndian(buf, value);
    bytes(buf, sizeof(T));
  }
  void f32(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    integer(bits);
  }
  void f64(double value) {
    uint64_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    integer(bits);
  }
  void str(const std::string& s) {
    integer(static_cast<uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void floats(const std::vector<float>& v) {
    integer(static_cast<uint32_t>(v.size()));
    for (float x : v) f32(x);
  }
  void strings(const std::vector<std::string>& v) {
    integer(static_cast<uint32_t>(v.size()));
    for (const auto& s : v) str(s);
  }
  void indices(const std::vector<size_t>& v) {
    integer(static_cast<uint64_t>(v.size()));
    for (size_t i : v) integer(static_cast<uint64_t>(i));
  }

  uint64_t hash() const { return hash_; }
  uint64_t size() const { return size_; }

 private:
  std::FILE* file_;
  uint64_t hash_ = kFnv1a64OffsetBasis;
  uint64_t size_ = 0;
};

void checkIndices(const std::vector<size_t>& indices, size_t n, const char* what) {
  for (size_t i : indices) {
    if (i >= n) {
      throw std::invalid_argument(std::string("data set ") + what + " index " + std::to_string(i) +
                                  " is out of range (" + std::to_string(n) + " samples)");
    }
  }
}

void writeSceneState(const SceneState& state, PayloadSink& out) {
  out.integer(static_cast<uint32_t>(state.objects.size()));
  for (const ObjectPose& o : state.objects) {
    out.str(o.name);
    for (double v : o.pos) out.f64(v);
    for (double v : o.quat) out.f64(v);
  }
  out.integer(static_cast<uint32_t>(state.joint_positions.size()));
  for (double v : state.joint_positions) out.f64(v);
}

void writePayload(const Dataset& d, PayloadSink& out) {
  checkIndices(d.train_indices, d.samples.size(), "train");
  checkIndices(d.validation_indices, d.samples.size(), "validation");
  out.integer(static_cast<uint64_t>(d.samples.size()));
  out.strings(d.state_names);
  out.strings(d.action_names);
  out.f64(d.control_rate_hz);
  out.integer(static_cast<uint32_t>(d.scene_specs.size()));
  for (const auto& [key, spec] : d.scene_specs) {
    out.str(key);
    out.str(spec);
  }
  out.indices(d.train_indices);
  out.indices(d.validation_indices);
  for (const Sample& s : d.samples) {
    const Image& im = s.obs.image;
    if (im.width < 0 || im.height < 0 ||
        im.rgb.size() != static_cast<size_t>(im.width) * static_cast<size_t>(im.height) * 3) {
      throw std::invalid_argument("sample " + s.id.str() + ": image is " +
                                  std::to_string(im.width) + "x" + std::to_string(im.height) +
                                  " but holds " + std::to_string(im.rgb.size()) + " bytes");
    }
    out.str(s.id.bag);
    out.integer(s.id.episode);
    out.integer(s.id.step);
    out.str(s.task);
    out.str(s.obs.instruction);
    out.integer(static_cast<uint32_t>(im.width));
    out.integer(static_cast<uint32_t>(im.height));
    out.bytes(im.rgb.data(), im.rgb.size());
    out.floats(s.obs.state);
    out.floats(s.action);
    out.integer(static_cast<uint8_t>(s.rebuildable ? 1 : 0));
    writeSceneState(s.scene_state, out);
  }
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Reads the payload of an opened cache with bounds checks; the checksum was verified before.
class PayloadReader {
 public:
  PayloadReader(std::FILE* file, uint64_t payload_bytes, const std::string& path)
      : file_(file), remaining_(payload_bytes), path_(path) {}

  void bytes(void* data, size_t n, const char* what) {
    if (n > remaining_) malformed(what);
    if (n > 0 && std::fread(data, 1, n, file_) != n) malformed(what);
    remaining_ -= n;
  }
  template <typename T>
  T integer(const char* what) {
    uint8_t buf[sizeof(T)];
    bytes(buf, sizeof(T), what);
    return getLittleEndian<T>(buf);
  }
  float f32(const char* what) {
    const auto bits = integer<uint32_t>(what);
    float value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }
  double f64(const char* what) {
    const auto bits = integer<uint64_t>(what);
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }
  // A count of items that each take at least min_item_bytes must fit in what is left.
  uint64_t count(uint64_t n, size_t min_item_bytes, const char* what) {
    if (min_item_bytes > 0 && n > remaining_ / min_item_bytes) malformed(what);
    return n;
  }
  std::string str(const char* what) {
    const auto n = count(integer<uint32_t>(what), 1, what);
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  std::vector<float> floats(const char* what) {
    const auto n = count(integer<uint32_t>(what), 4, what);
    std::vector<float> v(n);
    for (auto& x : v) x = f32(what);
    return v;
  }
  std::vector<std::string> strings(const char* what) {
    const auto n = count(integer<uint32_t>(what), 4, what);
    std::vector<std::string> v(n);
    for (auto& s : v) s = str(what);
    return v;
  }
  std::vector<size_t> indices(uint64_t num_samples, const char* what) {
    const auto n = count(integer<uint64_t>(what), 8, what);
    std::vector<size_t> v(n);
    for (auto& i : v) {
      const auto value = integer<uint64_t>(what);
      if (value >= num_samples) malformed(what);
      i = static_cast<size_t>(value);
    }
    return v;
  }
  uint64_t remaining() const { return remaining_; }

  [[noreturn]] void malformed(const char* what) const {
    throw cacheError(path_, std::string("malformed payload while reading ") + what +
                                " (checksum matched: written by an incompatible writer?)");
  }

 private:
  std::FILE* file_;
  uint64_t remaining_;
  const std::string& path_;
};

File openForReading(const std::string& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw cacheError(path, std::string("cannot open: ") + std::strerror(errno));
  return file;
}

DatasetCacheInfo readPrefix(std::FILE* file, const std::string& path) {
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (ec) throw cacheError(path, "cannot stat: " + ec.message());
  std::array<uint8_t, kPrefixBytes> prefix{};
  const size_t got = std::fread(prefix.data(), 1, kPrefixBytes, file);
  // Whatever bytes there are must start like the magic; a short file that does is truncated.
  if (std::memcmp(prefix.data(), kMagic, std::min(got, sizeof(kMagic))) != 0) {
    throw cacheError(path, "not a data set cache (wrong magic)");
  }
  if (got < kPrefixBytes) {
    throw cacheError(path, "truncated: " + std::to_string(file_bytes) +
                               " bytes, shorter than the " + std::to_string(kPrefixBytes) +
                               "-byte prefix");
  }
  DatasetCacheInfo info;
  info.format_version = getLittleEndian<uint32_t>(prefix.data() + 8);
  if (info.format_version != kDatasetCacheVersion) {
    throw cacheError(path, "unsupported format version " + std::to_string(info.format_version) +
                               " (this build reads version " +
                               std::to_string(kDatasetCacheVersion) + "): re-run ingest");
  }
  info.payload_bytes = getLittleEndian<uint64_t>(prefix.data() + 16);
  info.checksum = getLittleEndian<uint64_t>(prefix.data() + 24);
  info.id = hex64(info.checksum);
  const uint64_t expected = kPrefixBytes + info.payload_bytes;
  if (file_bytes < expected) {
    throw cacheError(path, "truncated: the header promises " + std::to_string(expected) +
                               " bytes, the file has " + std::to_string(file_bytes));
  }
  if (file_bytes > expected) {
    throw cacheError(path, "corrupt: " + std::to_string(file_bytes - expected) +
                               " unexpected bytes after the payload");
  }
  return info;
}

void verifyChecksum(std::FILE* file, const DatasetCacheInfo& info, const std::string& path) {
  std::vector<uint8_t> buffer(kIoBufferBytes);
  uint64_t hash = kFnv1a64OffsetBasis;
  uint64_t left = info.payload_bytes;
  while (left > 0) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(left, buffer.size()));
    if (std::fread(buffer.data(), 1, n, file) != n) throw cacheError(path, "read failed");
    hash = fnv1a64(buffer.data(), n, hash);
    left -= n;
  }
  if (hash != info.checksum) {
    throw cacheError(path, "checksum mismatch (header " + hex64(info.checksum) + ", content " +
                               hex64(hash) + "): the file is corrupt");
  }
}

Dataset readPayload(PayloadReader& in) {
  Dataset d;
  const auto num_samples = in.count(in.integer<uint64_t>("sample count"), 1, "sample count");
  d.state_names = in.strings("state names");
  d.action_names = in.strings("action names");
  d.control_rate_hz = in.f64("control rate");
  const auto num_specs = in.count(in.integer<uint32_t>("scene spec count"), 8, "scene specs");
  for (uint64_t i = 0; i < num_specs; ++i) {
    std::string key = in.str("scene spec key");
    d.scene_specs[key] = in.str("scene spec");
  }
  d.train_indices = in.indices(num_samples, "train indices");
  d.validation_indices = in.indices(num_samples, "validation indices");
  d.samples.resize(num_samples);
  for (Sample& s : d.samples) {
    s.id.bag = in.str("sample bag");
    s.id.episode = in.integer<uint32_t>("sample episode");
    s.id.step = in.integer<uint32_t>("sample step");
    s.task = in.str("sample task");
    s.obs.instruction = in.str("sample instruction");
    Image& im = s.obs.image;
    const auto width = in.integer<uint32_t>("image width");
    const auto height = in.integer<uint32_t>("image height");
    const uint64_t image_bytes = static_cast<uint64_t>(width) * height * 3;
    if (width > (1u << 16) || height > (1u << 16) || image_bytes > in.remaining()) {
      in.malformed("image size");
    }
    im.width = static_cast<int>(width);
    im.height = static_cast<int>(height);
    im.rgb.resize(image_bytes);
    in.bytes(im.rgb.data(), im.rgb.size(), "image pixels");
    s.obs.state = in.floats("sample state");
    s.action = in.floats("sample action");
    s.rebuildable = in.integer<uint8_t>("sample rebuildable flag") != 0;
    const auto num_objects =
        in.count(in.integer<uint32_t>("scene object count"), 4 + 7 * 8, "scene objects");
    s.scene_state.objects.resize(num_objects);
    for (ObjectPose& o : s.scene_state.objects) {
      o.name = in.str("scene object name");
      for (double& v : o.pos) v = in.f64("scene object position");
      for (double& v : o.quat) v = in.f64("scene object orientation");
    }
    const auto num_joints = in.count(in.integer<uint32_t>("scene joint count"), 8, "scene joints");
    s.scene_state.joint_positions.resize(num_joints);
    for (double& v : s.scene_state.joint_positions) v = in.f64("scene joint position");
  }
  if (in.remaining() != 0) in.malformed("the end of the payload (bytes left over)");
  return d;
}

}  // namespace

std::string saveDatasetCache(const Dataset& dataset, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw cacheError(path, "cannot create its directory: " + ec.message());
  removeStaleTemporaries(path, ".tmp.");  // a killed save's partial file
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  try {
    std::vector<char> buffer(kIoBufferBytes);  // declared first: must outlive the FILE
    File file(std::fopen(temp.c_str(), "wb"));
    if (!file) throw std::runtime_error(std::string("cannot create: ") + std::strerror(errno));
    std::setvbuf(file.get(), buffer.data(), _IOFBF, buffer.size());
    std::array<uint8_t, kPrefixBytes> prefix{};
    std::memcpy(prefix.data(), kMagic, sizeof(kMagic));
    putLittleEndian(prefix.data() + 8, kDatasetCacheVersion);
    // Size and checksum are known only after the payload: written below, then patched in.
    if (std::fwrite(prefix.data(), 1, prefix.size(), file.get()) != prefix.size()) {
      throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
    }
    PayloadSink sink(file.get());
    writePayload(dataset, sink);
    putLittleEndian(prefix.data() + 16, sink.size());
    putLittleEndian(prefix.data() + 24, sink.hash());
    if (std::fseek(file.get(), 0, SEEK_SET) != 0 ||
        std::fwrite(prefix.data(), 1, prefix.size(), file.get()) != prefix.size() ||
        std::fflush(file.get()) != 0 || ::fsync(::fileno(file.get())) != 0) {
      throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
    }
    if (std::fclose(file.release()) != 0) {
      throw std::runtime_error(std::string("close failed: ") + std::strerror(errno));
    }
    fs::rename(temp, target);
    return hex64(sink.hash());
  } catch (const std::exception& e) {
    fs::remove(temp, ec);
    throw cacheError(path, std::string("cannot write: ") + e.what());
  }
}

DatasetCacheInfo readDatasetCacheInfo(const std::string& path) {
  File file = openForReading(path);
  return readPrefix(file.get(), path);
}

Dataset loadDatasetCache(const std::string& path, DatasetCacheInfo* info) {
  File file = openForReading(path);
  const DatasetCacheInfo prefix = readPrefix(file.get(), path);
  // Verify first, so a flipped byte is reported as corruption, not as a confusing parse error.
  verifyChecksum(file.get(), prefix, path);
  if (std::fseek(file.get(), static_cast<long>(kPrefixBytes), SEEK_SET) != 0) {
    throw cacheError(path, "seek failed");
  }
  PayloadReader reader(file.get(), prefix.payload_bytes, path);
  Dataset dataset = readPayload(reader);
  if (info) *info = prefix;
  return dataset;
}

std::string datasetId(const Dataset& dataset) {
  PayloadSink sink;
  writePayload(dataset, sink);
  return hex64(sink.hash());
}

}  // namespace ftncfm
