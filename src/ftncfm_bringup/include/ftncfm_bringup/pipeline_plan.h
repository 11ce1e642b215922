// The whole FT-NCFM pipeline as data: what it is run with (PipelineOptions, the parameters of
// config/pipeline.yaml) and where every stage's output goes under the output folder
// (PipelineLayout). ROS-free: pipeline_node fills the options from its parameters and drives the
// stage nodes' actions in the order of pipelineStages().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm::bringup {

struct PipelineOptions {
  // Input: bag files and folders; empty = record the embedded demonstration set first.
  std::vector<std::string> bags;
  std::vector<std::string> record_tasks;  // recording: [] = every benchmark task
  uint32_t record_episodes_per_task = 6;  // recording: the `demo` set of ftncfm_record
  uint32_t record_seed = 0;
  // Topics of the bags ("" / [] = the ingest node's parameters).
  std::string image_topic, action_topic, instruction_topic;
  std::vector<std::string> joint_state_topics;

  std::string output_dir = "data/pipeline";
  uint64_t seed = 42;  // guide, influence, counterexamples, distillation and training

  // Guide model: guide_fraction x guide_standard_steps training steps.
  uint32_t guide_standard_steps = 16000;
  double guide_fraction = 0.10;
  double elite_fraction = 0.05;  // what the coordinator was started with (part of stage 1's key)
  double beta = 1.0;             // stage 2 tanh sharpness
  std::string method = "ftncfm";  // ftncfm | uniform_ncfm | random_weights | random | topk
  std::string weight_field = "refined_weight";
  double ratio = 0.05;            // |D_synth| / |D_real| in samples
  uint32_t distill_iterations = 0;  // 0 = the distill node's parameter

  // Downstream training (train_node's recipe); 0 = the node's convergence rule and cap.
  uint32_t downstream_max_steps = 0;
  uint32_t downstream_budget_steps = 0;
  bool random_subset = true;       // train and evaluate a random subset of the same ratio
  bool full_data = true;           // the full-data row
  std::string full_checkpoint;     // "" = train the full-data policy here; else use this one
  uint32_t full_max_steps = 0;     // 0 = the node's cap
  uint32_t full_budget_steps = 0;

  // Closed-loop evaluation with the library evaluator.
  bool evaluate = true;
  std::vector<std::string> evaluation_tasks;  // [] = every benchmark task
  uint32_t evaluation_episodes = 5;           // per task
  uint64_t evaluation_seed_base = 1000000000;  // the development range (docs/results.md)
  uint32_t evaluation_max_steps = 0;           // > 0 caps every episode

  // Throws std::invalid_argument naming the option on a bad value.
  void validate() const;
};

struct PipelineLayout {
  explicit PipelineLayout(const std::string& output_dir);
  std::string root;
  std::string demos;          // recorded bags (when no bags are given)
  std::string dataset;        // the data set cache of the input bags
  std::string guide;          // guide checkpoint
  std::string influence;      // stage-1 records
  std::string refined;        // stage-2 records (refined weights)
  std::string coreset_dir;    // coreset.bag + manifest.json
  std::string coreset_bag, coreset_manifest;
  std::string coreset_dataset;  // the coreset bag ingested
  std::string random_dir, random_bag, random_dataset;  // the random subset, the same way
  std::string coreset_policy, random_policy, full_policy;
  std::string evaluation_dir;  // one resumable JSONL per policy
  std::string results_json, results_table;
  std::string records_dir;     // the stage records (<stage>.json)
  std::string record(const std::string& stage) const;
};

// The stages in the order they run; those switched off by the options are left out.
std::vector<std::string> pipelineStages(const PipelineOptions& options);

}  // namespace ftncfm::bringup
