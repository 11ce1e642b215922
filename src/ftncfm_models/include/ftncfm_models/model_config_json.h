// ModelConfig as JSON: the form checkpoints store it in, also what exporters of a model (the
// Python port of the influence bench) write, so every consumer sees the same field names.
#pragma once

#include <nlohmann/json.hpp>

#include "ftncfm_models/model_config.h"

namespace ftncfm::models {

// Every field under its member name; cnn_strides as configured (empty = the default rule).
nlohmann::json configJson(const ModelConfig& config);

}  // namespace ftncfm::models
