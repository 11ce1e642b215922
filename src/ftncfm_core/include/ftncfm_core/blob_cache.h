// Files moved between coordinator and workers over ROS (FetchBlob), so workers need no shared file
// system: a blob is a whole file named by its checksum, served in pieces and cached by checksum.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftncfm_core/checksum.h"  // fileChecksum names every blob

namespace ftncfm {

// A file served as a blob: where it is, its checksum (the blob's name) and size.
struct BlobInfo {
  std::string path;
  std::string checksum;  // fileChecksum
  uint64_t bytes = 0;
};

// The BlobInfo of a file (reads it whole for the checksum); throws naming the file.
BlobInfo describeBlob(const std::string& path);

// Bytes [offset, offset + max_bytes) of a file (fewer at its end); throws naming the file.
std::vector<uint8_t> readFilePiece(const std::string& path, uint64_t offset, uint32_t max_bytes,
                                   uint64_t* total_bytes);

// A worker's blob cache in its own directory: <dir>/<checksum>.blob.
class BlobCache {
 public:
  explicit BlobCache(std::string dir);

  std::string pathFor(const std::string& checksum) const;
  bool has(const std::string& checksum) const;

  // Fetches piece by piece through `fetch` (offset -> bytes, total size), writes to a temporary
  // file, verifies size and checksum, then renames into place; returns the cached path. A cached
  // blob is used as is (it was verified when it was written).
  using PieceFetcher = std::function<std::vector<uint8_t>(uint64_t offset, uint64_t* total)>;
  std::string ensure(const std::string& checksum, uint64_t expected_bytes,
                     const PieceFetcher& fetch) const;

 private:
  std::string dir_;
};

}  // namespace ftncfm
