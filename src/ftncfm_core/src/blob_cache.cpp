#include "ftncfm_core/blob_cache.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ftncfm {
namespace {
namespace fs = std::filesystem;

// The reason a write to the cache failed (a full disk, a file-size limit), naming the blob's file.
[[noreturn]] void failCacheWrite(const std::string& path, int error) {
  throw std::runtime_error("cannot write the blob cache file '" + path +
                           "': " + (error != 0 ? std::strerror(error) : "write error"));
}
}  // namespace

BlobInfo describeBlob(const std::string& path) {
  BlobInfo blob;
  blob.path = path;
  blob.checksum = fileChecksum(path);
  std::error_code error;
  blob.bytes = fs::file_size(path, error);
  if (error) throw std::runtime_error("cannot read the size of " + path + ": " + error.message());
  return blob;
}

std::vector<uint8_t> readFilePiece(const std::string& path, uint64_t offset, uint32_t max_bytes,
                                   uint64_t* total_bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("cannot open " + path);
  const auto size = static_cast<uint64_t>(in.tellg());
  if (total_bytes) *total_bytes = size;
  if (offset > size) {
    throw std::out_of_range("offset " + std::to_string(offset) + " beyond the " +
                            std::to_string(size) + " bytes of " + path);
  }
  std::vector<uint8_t> piece(static_cast<size_t>(std::min<uint64_t>(max_bytes, size - offset)));
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(piece.data()), static_cast<std::streamsize>(piece.size()));
  if (!in) throw std::runtime_error("read error in " + path);
  return piece;
}

BlobCache::BlobCache(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw std::invalid_argument("the blob cache directory (work_dir) is empty");
  fs::create_directories(dir_);
}

std::string BlobCache::pathFor(const std::string& checksum) const {
  if (checksum.size() != 16 ||
      checksum.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw std::invalid_argument("blob checksum '" + checksum + "' is not 16 lowercase hex digits");
  }
  return (fs::path(dir_) / (checksum + ".blob")).string();
}

bool BlobCache::has(const std::string& checksum) const { return fs::exists(pathFor(checksum)); }

std::string BlobCache::ensure(const std::string& checksum, uint64_t expected_bytes,
                              const PieceFetcher& fetch) const {
  const std::string path = pathFor(checksum);
  if (fs::exists(path)) return path;
  const std::string tmp = path + ".part" + std::to_string(::getpid());
  try {
    fs::create_directories(dir_);  // someone may have cleared the cache meanwhile
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) failCacheWrite(tmp, errno);
    uint64_t offset = 0;
    uint64_t total = expected_bytes;
    while (offset < total) {
      const auto piece = fetch(offset, &total);
      if (piece.empty() && offset < total) {
        throw std::runtime_error("blob " + checksum + ": empty piece at offset " +
                                 std::to_string(offset) + " of " + std::to_string(total));
      }
      errno = 0;
      out.write(reinterpret_cast<const char*>(piece.data()),
                static_cast<std::streamsize>(piece.size()));
      // Stops at the first failed piece: the rest of a large blob would fail the same way.
      if (!out) failCacheWrite(tmp, errno);
      offset += piece.size();
    }
    errno = 0;
    out.close();
    if (!out) failCacheWrite(tmp, errno);
    if (total != expected_bytes) {
      throw std::runtime_error("blob " + checksum + " has " + std::to_string(total) +
                               " bytes, the assignment said " + std::to_string(expected_bytes));
    }
    const std::string got = fileChecksum(tmp);
    if (got != checksum) {
      throw std::runtime_error("blob " + checksum + " arrived with checksum " + got);
    }
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  return path;
}

}  // namespace ftncfm
