// A binary cache of an ingested Dataset, so later stages do not re-read the bags.
//
// Layout (all integers little-endian, see docs/ingest.md):
//   "FTNCFMDS" | u32 format version | u32 reserved (0) | u64 payload bytes | u64 FNV-1a 64
//   (standard basis, checksum.h) of the payload | payload = header (counts, names, control rate,
//   scene specs, split) then the samples, images raw.
#pragma once

#include <cstdint>
#include <string>

#include "ftncfm_core/dataset.h"

namespace ftncfm {

// 2: the checksum uses FNV-1a's standard offset basis (version 1 used the legacy one), so every
// data set id changed; version-1 caches are refused and re-ingested.
// 3: each sample carries its SceneState (object poses from /tf, joint positions), so stage 2
// rebuilds any step from the cache alone; version-2 caches are refused and re-ingested.
constexpr uint32_t kDatasetCacheVersion = 3;

// What the fixed-size prefix of a cache file says; read without loading the samples.
struct DatasetCacheInfo {
  uint32_t format_version = 0;
  uint64_t payload_bytes = 0;
  uint64_t checksum = 0;  // FNV-1a 64 over the payload
  std::string id;         // datasetId: the checksum as 16 hex digits
};

// Writes atomically (a temporary file beside `path`, then rename): a failed write leaves no
// file at `path` and no temporary behind. Creates missing parent directories. Returns the id.
std::string saveDatasetCache(const Dataset& dataset, const std::string& path);

// Reads and verifies a cache; throws std::runtime_error naming the file and the problem
// (missing, wrong magic, unsupported version, truncated, checksum mismatch, malformed payload).
Dataset loadDatasetCache(const std::string& path, DatasetCacheInfo* info = nullptr);

// Reads only the prefix (magic, version, size and checksum) and checks the file length.
DatasetCacheInfo readDatasetCacheInfo(const std::string& path);

// The id a cache of this data set has: the payload checksum, 16 lowercase hex digits. Later
// nodes put it in their messages so results can be traced to the exact data.
std::string datasetId(const Dataset& dataset);

}  // namespace ftncfm
