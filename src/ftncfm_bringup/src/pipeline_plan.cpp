#include "ftncfm_bringup/pipeline_plan.h"

#include <stdexcept>

namespace ftncfm::bringup {

void PipelineOptions::validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("pipeline option " + what);
  };
  if (!(ratio > 0.0 && ratio <= 1.0)) fail("ratio must be in (0, 1], got " + std::to_string(ratio));
  if (!(guide_fraction > 0.0 && guide_fraction <= 1.0)) fail("guide_fraction must be in (0, 1]");
  if (guide_standard_steps == 0) fail("guide_standard_steps must be > 0");
  if (!(elite_fraction > 0.0 && elite_fraction <= 1.0)) fail("elite_fraction must be in (0, 1]");
  if (beta < 0.0) fail("beta must be >= 0");
  if (method != "ftncfm" && method != "uniform_ncfm" && method != "random_weights" &&
      method != "random" && method != "topk") {
    fail("method must be ftncfm, uniform_ncfm, random_weights, random or topk, got '" + method +
         "'");
  }
  if (weight_field != "base_score" && weight_field != "refined_weight") {
    fail("weight_field must be base_score or refined_weight, got '" + weight_field + "'");
  }
  if (output_dir.empty()) fail("output_dir is empty");
  if (bags.empty() && record_episodes_per_task == 0) {
    fail("record_episodes_per_task must be > 0 when no bags are given");
  }
  if (evaluate && evaluation_episodes == 0) fail("evaluation_episodes must be > 0");
}

PipelineLayout::PipelineLayout(const std::string& output_dir) : root(output_dir) {
  const std::string r = root + "/";
  demos = r + "demos";
  dataset = r + "dataset.ftds";
  guide = r + "guide.ckpt";
  influence = r + "influence.json";
  refined = r + "refined.json";
  coreset_dir = r + "coreset";
  coreset_bag = coreset_dir + "/coreset.bag";
  coreset_manifest = coreset_dir + "/manifest.json";
  coreset_dataset = r + "coreset.ftds";
  random_dir = r + "random_subset";
  random_bag = random_dir + "/coreset.bag";
  random_dataset = r + "random_subset.ftds";
  coreset_policy = r + "policies/coreset.ckpt";
  random_policy = r + "policies/random_subset.ckpt";
  full_policy = r + "policies/full_data.ckpt";
  evaluation_dir = r + "evaluation";
  results_json = r + "results.json";
  results_table = r + "results.md";
  records_dir = r + "stages";
}

std::string PipelineLayout::record(const std::string& stage) const {
  return records_dir + "/" + stage + ".json";
}

std::vector<std::string> pipelineStages(const PipelineOptions& options) {
  std::vector<std::string> stages;
  if (options.bags.empty()) stages.push_back("record");
  for (const char* stage : {"ingest", "guide", "influence", "counterexamples", "distill",
                            "coreset_ingest", "train_coreset"}) {
    stages.push_back(stage);
  }
  if (options.random_subset) {
    for (const char* stage : {"random_subset", "random_ingest", "train_random"}) {
      stages.push_back(stage);
    }
  }
  if (options.full_data && options.full_checkpoint.empty()) stages.push_back("train_full");
  if (options.evaluate) stages.push_back("evaluate");
  return stages;
}

}  // namespace ftncfm::bringup
