// The checkpoint container of a distillation run: a JSON header and named binary blobs (torch
// archives of the tensors and of both optimizers), with a magic, a format version and an FNV-1a
// checksum over everything, written atomically (temporary file + rename). Torch-free.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace ftncfm {
namespace distill {

constexpr uint32_t kDistillCheckpointVersion = 1;

struct DistillCheckpoint {
  std::string header;                        // JSON text (Distiller: iteration, loss, plateau, ...)
  std::map<std::string, std::string> blobs;  // name -> bytes
};

void writeDistillCheckpoint(const std::string& path, const DistillCheckpoint& checkpoint);
// Throws std::runtime_error naming the file when it is missing, not a distill checkpoint, of
// another format version, truncated or corrupt.
DistillCheckpoint readDistillCheckpoint(const std::string& path);

}  // namespace distill
}  // namespace ftncfm
