// BlobCache: a worker's copy of the coordinator's files. Issue 15: a write that fails (a full
// disk, a file-size limit) stops the download at once and names the file and the reason, and
// leaves nothing in the cache.
#include "ftncfm_core/blob_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "ftncfm_core/job_files.h"
#include "ftncfm_core/test_support/file_size_limit.h"
#include "ftncfm_core/test_support/temp_dir.h"

namespace ftncfm {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kPiece = 4096;

// A blob of `bytes` bytes held in memory, served piece by piece, and its checksum.
struct MemoryBlob {
  std::vector<uint8_t> bytes;
  std::string checksum;
  int calls = 0;

  explicit MemoryBlob(size_t size) : bytes(size) {
    for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<uint8_t>((i * 131) ^ (i >> 7));
    checksum = hex64(fnv1a64(bytes.data(), bytes.size()));  // what fileChecksum gives its file
  }
  BlobCache::PieceFetcher fetcher() {
    return [this](uint64_t offset, uint64_t* total) {
      ++calls;
      *total = bytes.size();
      const size_t end = std::min<size_t>(bytes.size(), offset + kPiece);
      return std::vector<uint8_t>(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                                  bytes.begin() + static_cast<std::ptrdiff_t>(end));
    };
  }
};

size_t filesIn(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(BlobCache, AWriteFailureStopsTheDownloadAndNamesTheFile) {
  test::TempDir dir("blob_cache", test::TempDir::kPerTest);
  MemoryBlob blob(64 * kPiece);
  const BlobCache cache(dir.file("cache"));
  std::string error;
  {
    reportFileSizeLimitAsError();  // as the worker node does (BlobCache itself does not)
    test::FileSizeLimit limit(2 * kPiece);
    ASSERT_TRUE(limit.ok());
    try {
      cache.ensure(blob.checksum, blob.bytes.size(), blob.fetcher());
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  const std::string expected = "cannot write the blob cache file '" + cache.pathFor(blob.checksum) +
                               ".part" + std::to_string(::getpid()) + "': File too large";
  EXPECT_EQ(error, expected);
  // Stopped within a buffer's worth of the limit, not after fetching all 64 pieces.
  EXPECT_LE(blob.calls, 4);
  EXPECT_FALSE(cache.has(blob.checksum));
  EXPECT_EQ(filesIn(dir.file("cache")), 0u) << "a partial file stayed in the cache";
  // Without the limit the same blob arrives whole.
  EXPECT_EQ(fileChecksum(cache.ensure(blob.checksum, blob.bytes.size(), blob.fetcher())),
            blob.checksum);
}

}  // namespace
}  // namespace ftncfm
