// The outcome of one Stage 1 run: one record per scored sample (the InfluenceRecord fields), the
// per-task LiSSA diagnostics and the shard log, saved as JSON (docs/influence.md, "Results file").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"
#include "ftncfm_influence/influence_engine.h"

namespace ftncfm::influence {

// Stage 1 fills id, task, base_score, elite, refined_weight (= base_score until Stage 2 refines
// the elites) and worker_id; the Stage 2 and weighting fields stay 0 / "".
struct InfluenceRow {
  SampleId id;
  std::string task;
  uint32_t sample_index = 0;  // index into the data set's samples
  double base_score = 0.0;
  bool elite = false;
  double score_i = 0.0;
  double score_contrast = 0.0;
  std::string counterexample_template;
  double refined_weight = 0.0;
  double sampling_probability = 0.0;
  std::string worker_id;
};

struct ShardLog {
  uint32_t id = 0;
  std::string task;
  uint32_t begin = 0;  // positions in the task's list of scored samples
  uint32_t end = 0;
  std::vector<std::string> attempts;  // workers it was given to, in order
  std::string scored_by;              // the worker whose result was used
};

struct InfluenceResults {
  std::string dataset_id;
  std::string model_id;  // FNV-1a 64 of the checkpoint file
  std::string dataset_path;
  std::string model_path;
  std::vector<TaskSolution> tasks;    // s_val itself is not saved (size of the model)
  std::vector<InfluenceRow> records;  // grouped by task (sorted by name), then data set order
  std::vector<ShardLog> shards;
  uint32_t chunk_size = 0;
  uint32_t chunks_per_shard = 0;
  double elite_fraction = 0.0;
  LissaParams lissa;
  double seconds = 0.0;
};

// Writes atomically (temporary file beside `path`, then rename): a failure or a crash leaves no
// file at `path`. Creates missing parent directories.
void writeInfluenceResults(const InfluenceResults& results, const std::string& path);
// Throws std::runtime_error naming the file and the missing field.
InfluenceResults readInfluenceResults(const std::string& path);

}  // namespace ftncfm::influence
