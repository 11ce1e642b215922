#include "ftncfm_bringup/pipeline_runner.h"

#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/IngestBagsAction.h>
#include <ftncfm_msgs/RecordDemosAction.h>
#include <ftncfm_msgs/RefineWeightsAction.h>
#include <ftncfm_msgs/ScoreInfluenceAction.h>
#include <ftncfm_msgs/TrainPolicyAction.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ftncfm_bringup/pipeline_evaluation.h"
#include "ftncfm_bringup/results_table.h"
#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_ingest/bag_paths.h"
#include "stage_action.h"

namespace ftncfm::bringup {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// A setting in the table: shortest form (0.2, not 0.20000000000000001).
std::string shortText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Durations on the terminal: tenths of a second (text() is for the records' exact keys).
std::string seconds(double value) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << value << " s";
  return out.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string all;
  for (const auto& item : items) all += (all.empty() ? "" : ",") + item;
  return all;
}

// What a training stage leaves beside its checkpoint for the table (a resumed run has no result
// message to read it from).
struct TrainingSummary {
  size_t train_samples = 0;
  unsigned long long steps = 0;
  double seconds = 0;
  std::string stop_reason;
};

std::string summaryPath(const std::string& checkpoint) { return checkpoint + ".train.json"; }

void writeTrainingSummary(const std::string& checkpoint,
                          const ftncfm_msgs::TrainPolicyResult& result) {
  const Json json = {{"train_samples", result.train_samples},
                     {"steps", result.steps},
                     {"seconds", result.seconds},
                     {"stop_reason", result.stop_reason},
                     {"dataset_id", result.dataset_id}};
  std::ofstream out(summaryPath(checkpoint));
  out << json.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + summaryPath(checkpoint));
}

TrainingSummary readTrainingSummary(const std::string& checkpoint) {
  std::ifstream in(summaryPath(checkpoint));
  if (!in) throw std::runtime_error("no training summary " + summaryPath(checkpoint));
  const Json json = Json::parse(in);
  TrainingSummary summary;
  summary.train_samples = json.at("train_samples").get<size_t>();
  summary.steps = json.at("steps").get<unsigned long long>();
  summary.seconds = json.at("seconds").get<double>();
  summary.stop_reason = json.at("stop_reason").get<std::string>();
  return summary;
}

ftncfm::Progress fromRos(const ftncfm_msgs::Progress& msg, const std::string& stage) {
  ftncfm::Progress progress;
  progress.stage = stage + (msg.stage.empty() || msg.stage == stage ? "" : "/" + msg.stage);
  progress.done = msg.done;
  progress.total = msg.total;
  progress.loss = msg.loss;
  progress.eta_seconds = msg.eta_seconds;
  return progress;
}

}  // namespace

PipelineRunner::PipelineRunner(ros::NodeHandle& private_nh, PipelineOptions options,
                               StageActions actions)
    : nh_(private_nh),
      options_(std::move(options)),
      actions_(std::move(actions)),
      layout_(options_.output_dir),
      status_(nh_, "status", ros::this_node::getName()) {
  options_.validate();
  stages_ = pipelineStages(options_);
  status_.idle("pipeline: " + joined(stages_));
}

void PipelineRunner::announce(const std::string& name, const std::string& message) {
  ROS_INFO("[pipeline %zu/%zu %s] %s", stage_index_ + 1, stages_.size(), name.c_str(),
           message.c_str());
}

void PipelineRunner::stage(const std::string& name, const StageKey& key,
                           const std::function<void()>& work,
                           const std::function<std::vector<std::string>()>& outputs) {
  ftncfm::Progress progress;
  progress.stage = name;
  progress.done = stage_index_;
  progress.total = stages_.size();
  const std::string why = whyNotCurrent(layout_.record(name), key);
  if (why.empty()) {
    announce(name, "output complete and current: skipped");
    status_.running(progress, name + ": current, skipped");
    outcome_.stages_skipped.insert(name);
  } else {
    announce(name, "running (" + why + ")");
    status_.running(progress, name + ": running");
    const auto started = ros::WallTime::now();
    try {
      work();
    } catch (const Cancelled&) {
      status_.cancelled("pipeline cancelled in stage " + name);
      throw;
    } catch (const std::exception& err) {
      status_.failed(err.what());
      throw;
    }
    StageRecord record = recordOutputs(key, outputs());
    record.seconds = (ros::WallTime::now() - started).toSec();
    writeStageRecord(layout_.record(name), record);
    announce(name, "done in " + seconds(record.seconds));
    outcome_.stages_run.insert(name);
  }
  ++stage_index_;
}

PipelineOutcome PipelineRunner::run() {
  const auto started = ros::WallTime::now();
  fs::create_directories(layout_.records_dir);
  fs::create_directories(fs::path(layout_.coreset_policy).parent_path());
  const double timeout = actions_.server_timeout_s;
  const std::string seed = std::to_string(options_.seed);

  // Per-stage progress of the running goal, on ~status and (every 10 s or at a stage change) the
  // terminal.
  ros::WallTime last_log;
  std::string last_inner;
  const auto progressOf = [&](const std::string& name) {
    return [this, name, &last_log, &last_inner](const ftncfm_msgs::Progress& msg) {
      const ftncfm::Progress progress = fromRos(msg, name);
      status_.running(progress, name);
      const ros::WallTime now = ros::WallTime::now();
      if (progress.stage != last_inner || (now - last_log).toSec() > 10.0) {
        announce(name, progress.stage + " " + std::to_string(progress.done) + "/" +
                           std::to_string(progress.total) +
                           (progress.eta_seconds >= 0
                                ? ", eta " + std::to_string(int(progress.eta_seconds)) + " s"
                                : ""));
        last_log = now;
        last_inner = progress.stage;
      }
    };
  };

  // --- record: the embedded demonstration set, when no bags are given ---------------------------
  std::vector<std::string> bag_inputs = options_.bags;
  if (options_.bags.empty()) {
    StageKey key{"record",
                 {},
                 {{"tasks", joined(options_.record_tasks)},
                  {"episodes_per_task", std::to_string(options_.record_episodes_per_task)},
                  {"seed", std::to_string(options_.record_seed)}}};
    stage(
        "record", key,
        [&] {
          fs::remove_all(layout_.demos);  // no bag of an older recording stays beside the new ones
          ftncfm_msgs::RecordDemosGoal goal;
          goal.tasks = options_.record_tasks;
          goal.episodes_per_task = options_.record_episodes_per_task;
          goal.seed = options_.record_seed;
          goal.output_dir = layout_.demos;
          goal.compression = "none";
          goal.image_format = "raw";
          callStageAction<ftncfm_msgs::RecordDemosAction>("record", actions_.record, goal, timeout,
                                                          progressOf("record"));
        },
        [&] { return ingest::expandBagPaths({layout_.demos}); });
    bag_inputs = {layout_.demos};
  }
  const std::vector<std::string> bags = ingest::expandBagPaths(bag_inputs);

  // --- ingest -------------------------------------------------------------------------------------
  // segmentation "" = the ingest node's; a coreset bag holds one marked episode per sample.
  const auto ingestStage = [&](const std::string& name, const std::vector<std::string>& inputs,
                               const std::string& cache, const std::string& segmentation) {
    StageKey key{name, {}, {{"image_topic", options_.image_topic},
                            {"action_topic", options_.action_topic},
                            {"instruction_topic", options_.instruction_topic},
                            {"joint_state_topics", joined(options_.joint_state_topics)},
                            {"segmentation", segmentation}}};
    for (const std::string& bag : inputs) key.inputs["bag " + bag] = fileChecksum(bag);
    stage(
        name, key,
        [&] {
          ftncfm_msgs::IngestBagsGoal goal;
          goal.bag_paths = inputs;
          goal.image_topic = options_.image_topic;
          goal.action_topic = options_.action_topic;
          goal.instruction_topic = options_.instruction_topic;
          goal.joint_state_topics = options_.joint_state_topics;
          goal.segmentation = segmentation;
          goal.cache_path = cache;
          const auto result = callStageAction<ftncfm_msgs::IngestBagsAction>(
              name, actions_.ingest, goal, timeout, progressOf(name));
          announce(name, result.summary);
        },
        [&] { return std::vector<std::string>{cache}; });
    return fileChecksum(cache);
  };
  const std::string dataset_id = ingestStage("ingest", bags, layout_.dataset, "");

  // --- guide model ----------------------------------------------------------------------------------
  const auto train = [&](const std::string& name, const std::string& dataset,
                         const std::string& validation_dataset, const std::string& checkpoint,
                         uint32_t max_steps, uint32_t budget_steps, uint32_t guide_of,
                         double guide_fraction) {
    ftncfm_msgs::TrainPolicyGoal goal;
    goal.dataset_path = dataset;
    goal.validation_dataset_path = validation_dataset;
    goal.checkpoint_path = checkpoint;
    goal.run_name = name;
    goal.seed = options_.seed;
    goal.max_steps = max_steps;
    goal.budget_steps = budget_steps;
    goal.guide_of = guide_of;
    goal.guide_fraction = guide_fraction;
    const auto result = callStageAction<ftncfm_msgs::TrainPolicyAction>(
        name, actions_.train, goal, timeout, progressOf(name));
    writeTrainingSummary(checkpoint, result);
    announce(name, std::to_string(result.steps) + " steps on " +
                       std::to_string(result.train_samples) + " samples in " +
                       seconds(result.seconds) + " (" + result.stop_reason + ")");
  };
  const auto trainingOutputs = [](const std::string& checkpoint) {
    return [checkpoint] { return std::vector<std::string>{checkpoint, summaryPath(checkpoint)}; };
  };
  stage("guide",
        {"guide",
         {{"dataset", dataset_id}},
         {{"seed", seed},
          {"guide_standard_steps", std::to_string(options_.guide_standard_steps)},
          {"guide_fraction", text(options_.guide_fraction)}}},
        [&] {
          train("guide", layout_.dataset, "", layout_.guide, 0, 0, options_.guide_standard_steps,
                options_.guide_fraction);
        },
        trainingOutputs(layout_.guide));
  const std::string guide_id = fileChecksum(layout_.guide);

  // --- stage 1: influence (coordinator + workers) -------------------------------------------------
  stage("influence",
        {"influence",
         {{"dataset", dataset_id}, {"guide", guide_id}},
         {{"seed", seed}, {"elite_fraction", text(options_.elite_fraction)}}},
        [&] {
          ftncfm_msgs::ScoreInfluenceGoal goal;
          goal.dataset_path = layout_.dataset;
          goal.model_path = layout_.guide;
          goal.seed = options_.seed;
          goal.output_path = layout_.influence;
          callStageAction<ftncfm_msgs::ScoreInfluenceAction>("influence", actions_.influence, goal,
                                                             timeout, progressOf("influence"));
        },
        [&] { return std::vector<std::string>{layout_.influence}; });

  // --- stage 2: counterexamples and refined weights -------------------------------------------------
  stage("counterexamples",
        {"counterexamples",
         {{"dataset", dataset_id}, {"guide", guide_id},
          {"influence", fileChecksum(layout_.influence)}},
         {{"seed", seed}, {"beta", text(options_.beta)}}},
        [&] {
          ftncfm_msgs::RefineWeightsGoal goal;
          goal.dataset_path = layout_.dataset;
          goal.model_path = layout_.guide;
          // Stage 1's records from the coordinator's latched topic when stage 1 ran in this run
          // (distill.launch remaps contrast_node's ~influence_records to it); the file otherwise.
          const bool records_from_topic = outcome_.stages_run.count("influence") > 0;
          goal.influence_path = records_from_topic ? "" : layout_.influence;
          goal.override_beta = true;
          goal.beta = options_.beta;
          goal.override_seed = true;
          goal.seed = options_.seed;
          goal.output_path = layout_.refined;
          const auto result = callStageAction<ftncfm_msgs::RefineWeightsAction>(
              "counterexamples", actions_.contrast, goal, timeout, progressOf("counterexamples"));
          announce("counterexamples",
                   std::to_string(result.elites) + " elites: " +
                       std::to_string(result.scene_counterexamples) + " scene, " +
                       std::to_string(result.language_counterexamples) + " language, " +
                       std::to_string(result.unrefined_elites) + " unrefined");
        },
        [&] { return std::vector<std::string>{layout_.refined}; });
  const std::string refined_id = fileChecksum(layout_.refined);

  // --- stage 3: distillation (and the random subset of the same ratio) ----------------------------
  const auto distill = [&](const std::string& name, const std::string& method,
                           const std::string& dir, bool weights_from_topic) {
    stage(name,
          {name,
           {{"dataset", dataset_id}, {"guide", guide_id}, {"weights", refined_id}},
           {{"seed", seed},
            {"method", method},
            {"ratio", text(options_.ratio)},
            {"weight_field", options_.weight_field},
            {"iterations", std::to_string(options_.distill_iterations)}}},
          [&] {
            ftncfm_msgs::DistillGoal goal;
            goal.dataset_path = layout_.dataset;
            goal.guide_path = layout_.guide;
            goal.use_weights_topic = weights_from_topic;
            goal.weights_path = weights_from_topic ? "" : layout_.refined;
            goal.weight_field = options_.weight_field;
            goal.method = method;
            goal.data_ratio = options_.ratio;
            goal.iterations = options_.distill_iterations;
            goal.seed = options_.seed;
            goal.output_dir = dir;
            goal.run_name = name;
            const auto result = callStageAction<ftncfm_msgs::DistillAction>(
                name, actions_.distill, goal, timeout, progressOf(name));
            announce(name, std::to_string(result.synthetic_samples) + " samples (" +
                               result.status + ", " + std::to_string(result.iterations) +
                               " iterations) -> " + result.output_bag);
          },
          [dir] {
            return std::vector<std::string>{dir + "/coreset.bag", dir + "/manifest.json"};
          });
  };
  // Stage 2 ran now: its refined weights come over contrast_node's latched ~records topic.
  distill("distill", options_.method, layout_.coreset_dir,
          outcome_.stages_run.count("counterexamples") > 0);
  const std::string coreset_id = ingestStage("coreset_ingest", {layout_.coreset_bag},
                                             layout_.coreset_dataset, "markers");
  outcome_.outputs["coreset_bag"] = layout_.coreset_bag;
  outcome_.outputs["coreset_manifest"] = layout_.coreset_manifest;
  outcome_.outputs["coreset_dataset"] = layout_.coreset_dataset;

  // --- downstream policies, one recipe (train_node's parameters) ------------------------------------
  const auto trainStage = [&](const std::string& name, const std::string& data,
                              const std::string& data_id, const std::string& validation,
                              const std::string& checkpoint, uint32_t max_steps,
                              uint32_t budget_steps) {
    stage(name,
          {name,
           {{"dataset", data_id}, {"validation", validation.empty() ? "" : dataset_id}},
           {{"seed", seed},
            {"max_steps", std::to_string(max_steps)},
            {"budget_steps", std::to_string(budget_steps)}}},
          [&] { train(name, data, validation, checkpoint, max_steps, budget_steps, 0, 0.0); },
          trainingOutputs(checkpoint));
  };
  trainStage("train_coreset", layout_.coreset_dataset, coreset_id, layout_.dataset,
             layout_.coreset_policy, options_.downstream_max_steps,
             options_.downstream_budget_steps);
  outcome_.outputs["coreset_policy"] = layout_.coreset_policy;
  if (options_.random_subset) {
    distill("random_subset", "random", layout_.random_dir, false);
    const std::string random_id =
        ingestStage("random_ingest", {layout_.random_bag}, layout_.random_dataset, "markers");
    trainStage("train_random", layout_.random_dataset, random_id, layout_.dataset,
               layout_.random_policy, options_.downstream_max_steps,
               options_.downstream_budget_steps);
    outcome_.outputs["random_subset_bag"] = layout_.random_bag;
    outcome_.outputs["random_subset_policy"] = layout_.random_policy;
  }
  std::string full_policy;
  if (options_.full_data) {
    full_policy = options_.full_checkpoint.empty() ? layout_.full_policy : options_.full_checkpoint;
    if (options_.full_checkpoint.empty()) {
      trainStage("train_full", layout_.dataset, dataset_id, "", layout_.full_policy,
                 options_.full_max_steps, options_.full_budget_steps);
    }
    outcome_.outputs["full_data_policy"] = full_policy;
  }

  // --- closed-loop evaluation with the library evaluator ----------------------------------------------
  if (options_.evaluate) {
    struct Candidate {
      std::string label, checkpoint, note;
    };
    std::vector<Candidate> candidates;
    if (options_.full_data) {
      candidates.push_back({"full data", full_policy,
                            options_.full_checkpoint.empty()
                                ? "trained here on every sample, same recipe"
                                : "given checkpoint " + options_.full_checkpoint});
    }
    candidates.push_back({"coreset (" + options_.method + ")", layout_.coreset_policy,
                          "the distilled coreset, ratio " + shortText(options_.ratio)});
    if (options_.random_subset) {
      candidates.push_back({"random subset", layout_.random_policy,
                            "random real samples, same ratio, same recipe"});
    }
    StageKey key{"evaluate",
                 {},
                 {{"tasks", joined(options_.evaluation_tasks)},
                  {"episodes", std::to_string(options_.evaluation_episodes)},
                  {"seed_base", std::to_string(options_.evaluation_seed_base)},
                  {"max_steps", std::to_string(options_.evaluation_max_steps)}}};
    for (const auto& candidate : candidates) {
      key.inputs[candidate.label] = fileChecksum(candidate.checkpoint);
    }
    stage(
        "evaluate", key,
        [&] {
          fs::create_directories(layout_.evaluation_dir);
          std::vector<ResultRow> rows;
          for (size_t i = 0; i < candidates.size(); ++i) {
            const Candidate& candidate = candidates[i];
            ftncfm::Progress progress;
            progress.stage = "evaluate/" + candidate.label;
            progress.done = i;
            progress.total = candidates.size();
            status_.running(progress, "evaluate");
            announce("evaluate", candidate.label + ": " + candidate.checkpoint);
            const std::string jsonl =
                layout_.evaluation_dir + "/" + fs::path(candidate.checkpoint).stem().string() +
                ".jsonl";
            const CheckpointScore score = evaluateCheckpoint(
                candidate.label, candidate.checkpoint, options_.evaluation_tasks,
                options_.evaluation_episodes, options_.evaluation_seed_base,
                options_.evaluation_max_steps, jsonl);
            ResultRow row;
            row.policy = candidate.label;
            row.success_rate = score.success_rate;
            row.families = score.families;
            row.episodes_per_task = options_.evaluation_episodes;
            row.checkpoint = candidate.checkpoint;
            row.note = candidate.note;
            if (fs::exists(summaryPath(candidate.checkpoint))) {
              const TrainingSummary summary = readTrainingSummary(candidate.checkpoint);
              row.train_samples = summary.train_samples;
              row.train_steps = summary.steps;
              row.train_seconds = summary.seconds;
              row.note += " (" + summary.stop_reason + ")";
            }
            rows.push_back(row);
          }
          if (!options_.full_data) {
            ResultRow absent;
            absent.policy = "full data";
            absent.present = false;
            absent.note = "switched off (full_data: false)";
            rows.insert(rows.begin(), absent);
          }
          for (const auto& [path, content] :
               {std::pair{layout_.results_json, resultsJson(rows, layout_.coreset_bag)},
                std::pair{layout_.results_table, resultsTable(rows, layout_.coreset_bag)}}) {
            std::ofstream out(path);
            out << content;
            if (!out) throw std::runtime_error("cannot write " + path);
          }
        },
        [&] { return std::vector<std::string>{layout_.results_json, layout_.results_table}; });
    std::ifstream table(layout_.results_table);
    std::stringstream content;
    content << table.rdbuf();
    outcome_.table = content.str();
    outcome_.outputs["results_table"] = layout_.results_table;
    outcome_.outputs["results_json"] = layout_.results_json;
  }

  outcome_.outputs["dataset"] = layout_.dataset;
  outcome_.outputs["guide"] = layout_.guide;
  outcome_.outputs["influence"] = layout_.influence;
  outcome_.outputs["refined_weights"] = layout_.refined;
  const Json done = {{"outputs", outcome_.outputs},
                     {"stages_run", outcome_.stages_run},
                     {"stages_skipped", outcome_.stages_skipped},
                     {"seconds", (ros::WallTime::now() - started).toSec()}};
  status_.succeeded(done.dump());
  ROS_INFO("[pipeline] done in %.1f s: %zu stages run, %zu current", done["seconds"].get<double>(),
           outcome_.stages_run.size(), outcome_.stages_skipped.size());
  return outcome_;
}

}  // namespace ftncfm::bringup
