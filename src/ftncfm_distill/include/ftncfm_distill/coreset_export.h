// A coreset on disk: the bag (ftncfm_ingest/sample_bag_writer.h: one one-step episode per sample in
// the recorded layout) plus a manifest JSON, from either a distilled
// synthetic set or a selection of real samples. Images are quantized to rgb8 (round(255 x)), so a
// pixel comes back from the bag within 1/255 (half of it, in fact) of the synthetic tensor.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/real_data.h"

namespace ftncfm {
namespace distill {

// One coreset sample as the manifest records it.
struct ManifestEntry {
  std::string id;  // the id ingest gives it: "<bag basename>/<k>/0"
  std::string task;
  std::string instruction;
  // The weight w and probability p of the real sample it stands for: itself for a selection, the
  // nearest real sample for a synthetic one. has_weight is false without a weights file.
  bool has_weight = false;
  double weight = 0.0;
  double probability = 0.0;
  std::string nearest_id;         // nearest real training sample of the task (itself: distance 0)
  double nearest_distance = 0.0;  // Euclidean, between L2-normalized features
  std::string init_id;            // NCFM: the real sample it started from ("" for Gaussian init)
};

struct CoresetManifest {
  std::string method;
  double ratio = 0.0;
  uint64_t seed = 0;
  std::string params_json = "{}";  // DistillParams (paramsJson) for NCFM methods, or {}
  std::string dataset_path, dataset_id;
  std::string model_path, model_id;
  std::string weights_path, weight_field;  // "" when uniform
  double gamma = 0.0;                      // the floor used on the weights
  std::string probability_mapping;         // clip, shift_min or softmax ("" when uniform)
  double temperature = 0.0;                // softmax's (recorded for every mapping)
  std::string status;                      // iteration_cap, plateau or selection
  int64_t iterations = 0;
  double final_loss = 0.0;
  std::vector<std::string> tasks;  // by task_index
  std::vector<int64_t> budgets;    // per task
  int64_t real_samples = 0;        // N: training samples the budgets came from
  std::vector<ManifestEntry> samples;
  std::string bag;  // basename of the bag beside the manifest
};

struct Coreset {
  std::vector<Sample> samples;  // in bag order
  std::vector<ManifestEntry> entries;
};

// [3, H, W] float in [0, 1] -> rgb8 (values clamped to [0, 1], then round(255 x)).
Image quantizeImage(const at::Tensor& chw);

// Synthetic samples task by task; needs the nearest real samples (a finished run, not cancelled).
// Each sample carries the instruction of the real row it started from (else its nearest one).
Coreset coresetFromDistilled(const std::vector<DistilledTask>& tasks, const RealTaskSet& real,
                             const std::string& bag_basename);
// The given rows (per task, into real.tasks[t]) of the real training samples, as recorded.
Coreset coresetFromSelection(const Dataset& data, const RealTaskSet& real,
                             const std::vector<std::vector<int64_t>>& rows,
                             const std::string& bag_basename);

std::string manifestJson(const CoresetManifest& manifest);

// <dir>/<bag_basename>.bag and <dir>/manifest.json: both written in full beside their targets,
// then renamed, the manifest last, so a manifest always describes a whole bag and a failed write
// leaves the previous pair intact. Sets manifest.samples and manifest.bag.
void exportCoreset(const std::string& dir, const std::string& bag_basename, const Coreset& coreset,
                   const std::vector<std::string>& state_names, CoresetManifest manifest);

}  // namespace distill
}  // namespace ftncfm
