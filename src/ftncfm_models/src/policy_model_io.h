// How a PolicyModel is written into a checkpoint container: the JSON header (config, vocabulary,
// normalization, metadata) and the weights blob. Shared by policy and training-state files.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "ftncfm_models/model_config_json.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

// torch's global CPU generator state as bytes, and back (dropout draws from it).
std::string globalGeneratorState();
void setGlobalGeneratorState(const std::string& bytes);

nlohmann::json modelHeader(const PolicyModel& model);
std::string weightsBlob(const PolicyModel& model);
// `path` only names the file in errors.
PolicyModel modelFromHeader(const nlohmann::json& header, const std::string& weights,
                            const std::string& path);

}  // namespace ftncfm::models
