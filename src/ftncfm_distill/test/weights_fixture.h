// A stage-1 influence results file for the distill tests, in the layout of
// ftncfm_influence/influence_results.cpp (docs/influence.md, "Results file"): only the fields
// stage 3 reads are meaningful, the rest are placeholders.
#pragma once

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "ftncfm_core/dataset.h"

namespace ftncfm::distill::test {

// One record per training sample with base_score = score(position in train_indices, sample) and
// refined_weight = 2 * base_score.
inline void writeWeightsFile(const std::string& path, const Dataset& data,
                             const std::string& dataset_id,
                             const std::function<double(size_t, const Sample&)>& score) {
  nlohmann::json records = nlohmann::json::array();
  for (size_t k = 0; k < data.train_indices.size(); ++k) {
    const size_t index = data.train_indices[k];
    const Sample& s = data.samples[index];
    const double w = score(k, s);
    records.push_back({{"id", s.id.str()},
                       {"task", s.task},
                       {"sample_index", index},
                       {"base_score", w},
                       {"elite", false},
                       {"score_i", 0.0},
                       {"score_contrast", 0.0},
                       {"counterexample_template", ""},
                       {"refined_weight", 2.0 * w},
                       {"sampling_probability", 0.0},
                       {"worker_id", "test"}});
  }
  const nlohmann::json doc = {{"format", "ftncfm_influence_results"},
                              {"version", 1},
                              {"dataset_id", dataset_id},
                              {"model_id", "0"},
                              {"dataset_path", ""},
                              {"model_path", ""},
                              {"chunk_size", 256},
                              {"chunks_per_shard", 1},
                              {"elite_fraction", 0.05},
                              {"lissa", nlohmann::json::object()},
                              {"seconds", 0.0},
                              {"tasks", nlohmann::json::array()},
                              {"shards", nlohmann::json::array()},
                              {"records", records}};
  std::ofstream(path) << doc.dump(1);
}

// A score that varies by sample and takes both signs.
inline double testScore(size_t position, const Sample& s) {
  return static_cast<double>((position * 7) % 11) - 3.0 + 0.01 * s.id.step;
}

}  // namespace ftncfm::distill::test
