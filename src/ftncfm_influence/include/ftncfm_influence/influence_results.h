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
// the elites) and worker_id; the Stage 2 and weighting fields stay 0 / "" until contrast_node
// refines the elites (score_i, score_contrast, delta, the template, refined_weight and p).
struct InfluenceRow {
  SampleId id;
  std::string task;
  uint32_t sample_index = 0;  // index into the data set's samples
  double base_score = 0.0;
  bool elite = false;
  double score_i = 0.0;
  double score_contrast = 0.0;          // the mean over the elite's counterexamples
  double delta = 0.0;                   // (score_i - score_contrast) / sigma
  std::string counterexample_template;  // "" when not refined; "language:<group>" for a swap
  std::string counterexample_description;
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

// What Stage 2 did to the records (absent from a stage-1 file: refined = false).
struct ContrastSummary {
  bool refined = false;
  double beta = 0.0;
  bool normalize_delta = true;
  double sigma = 0.0;  // the RMS of (Score_i - Score_c) over the refined elites
  double gamma = 0.0;  // uniform floor of the per-task probabilities
  uint32_t counterexamples_per_elite = 0;
  std::vector<std::string> templates;  // the requested order ([] = the parse's order)
  uint32_t elites = 0;
  uint32_t scene_counterexamples = 0;
  uint32_t language_counterexamples = 0;
  uint32_t unrefined_elites = 0;  // no valid counterexample: weight stays Score_base
  double fraction_original_more_helpful = 0.0;
  uint64_t seed = 0;
  double seconds = 0.0;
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
  std::string scoring_method = "exact";  // how Score_base was computed (scoring_options.h)
  bool batch_tasks = false;              // every task's s_val solved at once (shared seed)
  LissaParams lissa;
  double seconds = 0.0;
  ContrastSummary contrast;
};

// Writes atomically (ftncfm_core's writeFileAtomically: a temporary beside `path`, fsync, rename):
// a failure or a crash leaves the previous file at `path` as it was (or none), never a part.
// Creates missing parent directories. Throws std::runtime_error "cannot write '<path>': <reason>"
// (a full disk, a file-size limit).
void writeInfluenceResults(const InfluenceResults& results, const std::string& path);
// The LiSSA settings as the results file records them (a JSON object's text).
std::string lissaParamsText(const LissaParams& lissa);
// Throws std::runtime_error naming the file and the missing field.
InfluenceResults readInfluenceResults(const std::string& path);

}  // namespace ftncfm::influence
