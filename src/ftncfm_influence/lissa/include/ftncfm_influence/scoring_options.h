// How Score_base (the directional derivatives g_i^T u) is computed: plain data, Torch-free, so the
// job, the nodes and the command line share the one struct the scorer takes.
#pragma once

#include <cstdint>
#include <string>

namespace ftncfm::influence {

enum class ScoringMethod {
  // J_i u by the double-backward trick: exact, about a backward and a half per sample.
  kExact,
  // J_i u by forward-mode AD: exact (equal to kExact up to float rounding), one forward pass
  // carrying a tangent, no graph.
  kForward,
  // J_i u = (f(theta + h u) - f(theta - h u)) / 2h: two plain forward passes in the model's dtype;
  // h = relative_step * ||theta|| / ||u||. Approximate: float rounding grows like 1/h, and every
  // ReLU kink the step crosses adds an error that grows with h (docs/influence.md, the step).
  kCentralDifference,
};

const char* scoringMethodName(ScoringMethod method);  // "exact" | "forward" | "central_difference"
ScoringMethod scoringMethodFromName(const std::string& name);  // throws std::invalid_argument

struct ScoringOptions {
  // Samples per batched directional derivative. Chunk c of a list holds positions
  // [c * chunk_size, (c + 1) * chunk_size): a shard that starts on a chunk boundary computes every
  // chunk with the same batch layout as the whole list does, hence bitwise identical scores.
  int64_t chunk_size = 256;
  ScoringMethod method = ScoringMethod::kExact;
  // kCentralDifference only: the step relative to the parameter scale (h ||u|| = this x ||theta||).
  // 1e-4: on the small tanh nets the float error is least near 3e-4 (1 - Pearson ~ 1e-9; 1e-6
  // loses to rounding: 1e-4), on a ReLU policy kinks make larger steps worse.
  double relative_step = 1e-4;
};

// Throws std::invalid_argument naming the bad field.
void validateScoringOptions(const ScoringOptions& options);

}  // namespace ftncfm::influence
