// The container every ftncfm model file uses: a kind, a JSON header and named binary blobs,
// closed by a checksum so a truncated or corrupt file is reported as such, not as a torch error.
//
// Layout (integers little-endian): "FTNCFMCK" | u32 version | u32 kind bytes | kind |
//   u64 header bytes | header (JSON text) | u32 blob count | per blob: u32 name bytes | name |
//   u64 data bytes | data | u64 FNV-1a 64 of everything before it.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace ftncfm::models {

struct CheckpointFile {
  std::string kind;  // "policy_model" or "training_state"
  uint32_t version = 0;
  std::string header;  // JSON text
  std::map<std::string, std::string> blobs;
};

// Atomic: writes a temporary beside `path`, then renames. Creates missing parent directories.
void writeCheckpointFile(const std::string& path, const CheckpointFile& file);
// Throws std::runtime_error naming the file and the problem; checks kind and version.
CheckpointFile readCheckpointFile(const std::string& path, const std::string& expected_kind,
                                  uint32_t expected_version);

}  // namespace ftncfm::models
