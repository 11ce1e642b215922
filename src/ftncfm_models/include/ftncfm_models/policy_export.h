// The policy network, its weights and encoded inputs as plain files, for the Python port of its
// forward (bench/policy_net.py): influence_bench runs the same batched scoring in Debian's
// python3-torch on the same model and data, and a test proves the two forwards agree.
// Torch-free interface.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

// Writes into dir (created if missing), all little-endian raw arrays in row-major order:
//   model.json    config (every ModelConfig field), parameters [{name, shape}] in registration
//                 order (= the layout of a flat parameter vector such as s_val), samples N
//   params.f32    the parameters, concatenated in that order
//   images.f32 (N,3,H,W), tokens.i64 (N,T), padding.u8 (N,T), state.f32 (N,S), targets.f32 (N,A):
//                 BatchEncoder's encoding of data.samples[indices] (targets = normalized actions)
//   outputs.f32 (N,A)  the C++ forward (eval mode) on them, for the parity check
// Throws std::runtime_error naming the file that could not be written.
void exportPolicyForPython(PolicyModel& model, const Dataset& data,
                           const std::vector<size_t>& indices, const std::string& dir);

// A flat float vector (e.g. s_val) or double scores beside the export.
void writeRawFloats(const std::string& path, const std::vector<float>& values);
void writeRawDoubles(const std::string& path, const std::vector<double>& values);

}  // namespace ftncfm::models
