// Trains a policy (or, with --budget-steps / --guide-of, a guide model) on a data set cache and
// writes a self-contained checkpoint. ROS-free; see --help.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_models/model_config_json.h"
#include "ftncfm_models/training_options.h"

namespace {

constexpr char kUsage[] = R"(usage: ftncfm_train --data CACHE --out CHECKPOINT [options]
  --data FILE             data set cache (saveDatasetCache); trains on its train split,
                          validates on its validation split
  --validation-data FILE  train on every sample of --data (a coreset) and validate on this
                          data set's validation split (the source data's held-out episodes)
  --sample-weights FILE   JSON {"bag/episode/step": weight, ...}: the training loss is
                          sum w l / sum w over the batch (importance weights 1/(n p) of a
                          coreset, scripts/importance_weights.py); every training sample needs
                          a finite weight > 0; validation stays unweighted
  --out FILE              policy checkpoint to write
  --result FILE           JSON summary (steps, seconds, stop reason, losses)
  --state FILE            training state for exact resume, written every --checkpoint-every steps
  --checkpoint-every N    (default 0: only at the end)
  --resume FILE           continue exactly from a training state
  --threads N             torch threads (default 1)
  --seed N                (default 1)
  --lr X --weight-decay X --batch N            AdamW (defaults 1e-4, 1e-2, 256)
  --max-steps N --eval-every N --patience N --min-improvement X   convergence rule
  --lr-decays N           at a plateau, multiply the learning rate by --lr-decay-factor
                          (default 0.1) and go on, up to N times (default 0: constant)
  --lr-decay-latest-step N  the first decay at the latest at step N (default 0: plateau only)
  --before-decay-out FILE the policy just before the first decay (the same run without it)
  --budget-steps N        train exactly N steps
  --guide-of N            guide model: train exactly guide-fraction x N steps (N = the standard
  --guide-fraction X        budget's step count; default fraction 0.10)
  --augment-shift N       random image shifts of up to N pixels (default 0)
  --restore-best true|false  keep the weights of the best validation evaluation, not the last
                          (default false; the run's length is unchanged)
  --log-every N
  --image-encoder cnn_patches|cnn_keypoints|film_keypoints  --image-size N
  --film-condition mean|ordered   (film_keypoints: what FiLM is conditioned on)
  --cnn-channels 16,32,32  --cnn-strides 2,2,1
  --no-coordinate-channels  --keypoints N  --d-model N  --heads N  --layers N
  --feedforward N  --dropout X  --max-tokens N  --action-hidden N
)";

// --max-steps -> max_steps: the option's name in the shared table (training_options.h).
std::string optionName(const std::string& flag) {
  std::string name = flag.substr(2);
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

// Every training parameter of the run (the option names of training_options.h).
nlohmann::json recipeJson(const ftncfm::models::TrainingConfig& c) {
  return {{"lr", c.learning_rate},
          {"weight_decay", c.weight_decay},
          {"batch", c.batch_size},
          {"threads", c.threads},
          {"eval_every", c.eval_every},
          {"patience", c.patience},
          {"min_improvement", c.min_relative_improvement},
          {"max_steps", c.max_steps},
          {"lr_decays", c.lr_decays},
          {"lr_decay_factor", c.lr_decay_factor},
          {"lr_decay_latest_step", c.lr_decay_latest_step},
          {"budget_steps", c.budget_steps},
          {"augment_shift", c.augment_shift_pixels},
          {"restore_best", c.restore_best},
          {"model", ftncfm::models::configJson(c.model)}};
}

// Two runs trained bit for bit alike have the same fingerprint (for reproducibility checks).
std::string weightsFingerprint(const ftncfm::models::PolicyModel& model) {
  const std::vector<float> weights = model.flatParameters();
  return ftncfm::hex64(ftncfm::fnv1a64(reinterpret_cast<const uint8_t*>(weights.data()),
                                       weights.size() * sizeof(float)));
}

}  // namespace

int main(int argc, char** argv) {
  ftncfm::models::TrainingRunOptions options;
  ftncfm::models::TrainingConfig config;
  std::string data_path, out_path, result_path, before_decay_path, validation_path, weights_path;
  const std::map<std::string, std::function<void(const std::string&)>> paths = {
      {"--data", [&](const std::string& v) { data_path = v; }},
      {"--validation-data", [&](const std::string& v) { validation_path = v; }},
      {"--sample-weights", [&](const std::string& v) { weights_path = v; }},
      {"--out", [&](const std::string& v) { out_path = v; }},
      {"--result", [&](const std::string& v) { result_path = v; }},
      {"--state", [&](const std::string& v) { options.config.checkpoint_path = v; }},
      {"--resume", [&](const std::string& v) { options.config.resume_from = v; }},
      {"--before-decay-out", [&](const std::string& v) { before_decay_path = v; }},
  };
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      }
      if (arg == "--no-coordinate-channels") {
        ftncfm::models::setTrainingOption(options, "coordinate_channels", "false");
        continue;
      }
      if (arg.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument " + arg);
      if (i + 1 >= argc) throw std::invalid_argument("option " + arg + " needs a value");
      const auto path = paths.find(arg);
      if (path != paths.end()) {
        path->second(argv[++i]);
      } else {
        ftncfm::models::setTrainingOption(options, optionName(arg), argv[++i]);
      }
    }
    if (data_path.empty() || out_path.empty()) {
      throw std::invalid_argument("--data and --out are required");
    }
    config = options.resolved();
    // Missing inputs and outputs that cannot be written: refused now, not after the training.
    ftncfm::requireInputFile("--data", data_path);
    if (!validation_path.empty()) ftncfm::requireInputFile("--validation-data", validation_path);
    if (!config.resume_from.empty()) ftncfm::requireInputFile("--resume", config.resume_from);
    if (!weights_path.empty()) ftncfm::requireInputFile("--sample-weights", weights_path);
    const std::pair<const char*, std::string> outputs[] = {
        {"--out", out_path},
        {"--state", config.checkpoint_path},
        {"--result", result_path},
        {"--before-decay-out", before_decay_path}};
    for (const auto& [flag, path] : outputs) {
      if (!path.empty()) ftncfm::requireWritableFile(flag, path);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ftncfm_train: %s\n%s", error.what(), kUsage);
    return 2;
  }

  try {
    ftncfm::DatasetCacheInfo info;
    const ftncfm::Dataset data = ftncfm::loadDatasetCache(data_path, &info);
    std::printf("ftncfm_train: %zu samples (%zu train, %zu validation) from %s (id %s)\n",
                data.samples.size(), data.train_indices.size(), data.validation_indices.size(),
                data_path.c_str(), info.id.c_str());
    if (!before_decay_path.empty()) {
      config.before_lr_decay = [&](const ftncfm::models::PolicyModel& model, int64_t step,
                                   int decay) {
        if (decay != 1) return;
        model.save(before_decay_path);
        std::printf("ftncfm_train: policy before the decay at step %lld -> %s\n",
                    static_cast<long long>(step), before_decay_path.c_str());
      };
    }
    std::optional<ftncfm::Dataset> validation;
    ftncfm::DatasetCacheInfo validation_info;
    if (!validation_path.empty()) {
      validation = ftncfm::loadDatasetCache(validation_path, &validation_info);
      std::printf("ftncfm_train: all %zu samples train, validation on %zu samples of %s (id %s)\n",
                  data.samples.size(), validation->validation_indices.size(),
                  validation_path.c_str(), validation_info.id.c_str());
      if (validation->validation_indices.empty()) {
        throw std::invalid_argument("--validation-data " + validation_path +
                                    " has no validation split");
      }
    }
    auto set = validation ? ftncfm::models::TrainingSet::all(data, &*validation)
                          : ftncfm::models::TrainingSet::split(data);
    std::string weights_checksum;
    if (!weights_path.empty()) {
      // A start check like the ones above (exit 2), only it needs the data's sample ids.
      try {
        set.train_weights =
            ftncfm::models::sampleWeightsFromFile(weights_path, data, set.train_indices);
      } catch (const std::invalid_argument& error) {
        std::fprintf(stderr, "ftncfm_train: %s\n", error.what());
        return 2;
      }
      weights_checksum = ftncfm::fileChecksum(weights_path);
      std::printf("ftncfm_train: %zu training sample weights from %s (fnv1a64 %s)\n",
                  set.train_weights.size(), weights_path.c_str(), weights_checksum.c_str());
    }
    const auto result = ftncfm::models::train(set, config);
    result.model.save(out_path);
    std::printf("ftncfm_train: %lld steps in %.1f s (%s), best val %.5f, final val %.5f -> %s\n",
                static_cast<long long>(result.steps), result.seconds, result.stop_reason.c_str(),
                result.best_val_loss, result.final_val_loss, out_path.c_str());
    if (!result_path.empty()) {
      nlohmann::json summary = {{"dataset", data_path},
                                {"dataset_id", info.id},
                                {"train_samples", set.train_indices.size()},
                                {"validation_dataset", validation_path},
                                {"validation_dataset_id", validation_info.id},
                                {"sample_weights", weights_path},
                                {"sample_weights_fnv1a64", weights_checksum},
                                {"checkpoint", out_path},
                                {"steps", result.steps},
                                {"seconds", result.seconds},
                                {"stop_reason", result.stop_reason},
                                {"best_val_loss", result.best_val_loss},
                                {"final_val_loss", result.final_val_loss},
                                {"restored_step", result.restored_step},
                                {"parameter_count", result.model.parameterCount()},
                                {"threads", config.threads},
                                {"seed", config.seed},
                                {"budget_steps", config.budget_steps},
                                {"max_steps", config.max_steps},
                                {"lr_decay_steps", result.lr_decay_steps},
                                {"weights_fnv1a64", weightsFingerprint(result.model)},
                                {"recipe", recipeJson(config)}};
      ftncfm::writeFileAtomically(result_path, summary.dump(2) + "\n");
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ftncfm_train: %s\n", error.what());
    return 1;
  }
  return 0;
}
