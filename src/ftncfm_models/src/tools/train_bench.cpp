// Training throughput of the default policy model: samples per second of full AdamW steps
// (batch encoding, forward, backward, update) on 64x64 toy data, median over several windows.
// Usage: kUsage below.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_core/help_request.h"
#include "ftncfm_core/load_average.h"
#include "ftncfm_core/toy_dataset.h"
#include "ftncfm_models/training.h"

namespace {

constexpr char kUsage[] =
    "usage: train_bench [--threads 2] [--runs 5] [--steps 10] [--batch 256]\n"
    "                   [--out docs/results/train_bench.json]\n";

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? "" : value;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, runs = 5, steps = 10, batch = 256;
  std::string out = "docs/results/train_bench.json";
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("option " + arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--threads")
        threads = std::stoi(value);
      else if (arg == "--runs")
        runs = std::stoi(value);
      else if (arg == "--steps")
        steps = std::stoi(value);
      else if (arg == "--batch")
        batch = std::stoi(value);
      else if (arg == "--out")
        out = value;
      else
        throw std::invalid_argument("unknown option " + arg);
    }
    if (runs < 1 || steps < 1 || batch < 1 || threads < 1) {
      throw std::invalid_argument("--runs, --steps, --batch and --threads must be positive");
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "train_bench: %s\n%s", error.what(), kUsage);
    return 2;
  }

  // Other processes on the machine distort the figure: record how busy it was.
  const double load_at_start = ftncfm::loadAverage1Min();
  ftncfm::ToyDatasetOptions data_options;
  data_options.image_size = 64;
  data_options.episodes = 64;
  data_options.steps_per_episode = 16;  // 1024 samples, 4 batches of 256 per epoch
  data_options.validation_episodes = 1;
  const ftncfm::Dataset data = ftncfm::makeToyDataset(data_options);

  ftncfm::models::TrainingConfig config;  // default model and optimizer
  config.threads = threads;
  config.batch_size = batch;
  config.budget_steps = static_cast<int64_t>(steps) * (runs + 1);  // the first window warms up
  config.log_every = steps;
  config.eval_every = config.budget_steps;
  config.print_progress = false;
  std::vector<double> rates;
  const auto result =
      ftncfm::models::train(data, config, [&](const ftncfm::models::TrainingProgress& p) {
        if (p.step > steps) rates.push_back(p.samples_per_second);
      });
  std::vector<double> sorted = rates;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 == 1
                            ? sorted[sorted.size() / 2]
                            : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);

  nlohmann::json report = {
      {"command", "train_bench --threads " + std::to_string(threads) + " --runs " +
                      std::to_string(runs) + " --steps " + std::to_string(steps) + " --batch " +
                      std::to_string(batch)},
      {"what", "AdamW training steps of the default policy model on 64x64 toy images"},
      {"threads", threads},
      {"batch_size", batch},
      {"image_size", 64},
      {"parameter_count", result.model.parameterCount()},
      {"steps_per_run", steps},
      {"runs_samples_per_second", rates},
      {"samples_per_second_median", median},
      {"seconds_per_step_median", batch / median},
      {"environment",
       {{"load_average_1min_at_start", load_at_start},
        {"malloc_tuned_by_train", config.tune_malloc},
        {"OMP_WAIT_POLICY", environment("OMP_WAIT_POLICY")},
        {"GLIBC_TUNABLES", environment("GLIBC_TUNABLES")}}}};
  const std::filesystem::path path(out);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream(out) << report.dump(2) << "\n";
  std::printf("train_bench: %.1f samples/s median (%.3f s per step of %d, %zu parameters) -> %s\n",
              median, batch / median, batch, result.model.parameterCount(), out.c_str());
  return 0;
}
