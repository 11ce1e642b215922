// influence_bench: on the default guide model and the demo data set, seconds for one s_val (LiSSA
// defaults, incl. g_val and the scale estimate), samples/second of Score_base by the batched
// directional derivative over every training sample, and one training epoch of the same model as
// the yardstick; then the same scoring algorithm in Python (Debian's python3-torch, the network
// ported in ftncfm_models/src/tools/policy_net.py) on the same weights and inputs, run from this
// process so both sides share one environment, after a forward parity check. Writes
// docs/results/influence_bench.json. Usage (repository root):
//   influence_bench [--out PATH] [--dataset data/demo.ftds] [--guide CKPT]
//     [--full-data docs/results/full_data.json | --standard-steps N] [--threads 1]
//     [--guide-threads 2] [--repeats 5] [--seed 0] [--work-dir DIR] [--python DIR_OF_SCRIPTS]
#include <ATen/ATen.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_core/subprocess.h"
#include "ftncfm_influence/base_influence.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/policy_problem.h"
#include "ftncfm_models/guide_model.h"
#include "ftncfm_models/policy_export.h"
#include "ftncfm_models/training.h"

namespace fi = ftncfm::influence;
using json = nlohmann::ordered_json;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string envOr(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

// 1-minute load average: timings on a shared machine mean little without it.
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string first;
  return in >> first ? first : "unknown";
}

// The fastest run: on a shared machine the others are slowed by other processes.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
  std::string out = "docs/results/influence_bench.json";
  std::string dataset = "data/demo.ftds";
  std::string guide_path;
  std::string full_data = "docs/results/full_data.json";
  std::string work_dir = "/tmp/influence_bench";
  std::string python_dir = "src/ftncfm_influence/src/tools";
  int64_t standard_steps = 0;
  int threads = 1;
  int guide_threads = 2;
  int repeats = 5;
  uint64_t seed = 0;
  const char* usage =
      "usage: influence_bench [--threads 1] [--dataset data/demo.ftds] [--guide CKPT |\n"
      "  --full-data docs/results/full_data.json | --standard-steps N] [--guide-threads 2]\n"
      "  [--repeats 5] [--seed 0] [--work-dir /tmp/influence_bench]\n"
      "  [--python src/ftncfm_influence/src/tools] [--out docs/results/influence_bench.json]\n"
      "Times Stage 1 (s_val, scoring) on the guide model against the Python port, same threads.\n";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << usage;  // and nothing else: no guide trained, no results touched
      return 0;
    }
  }
  for (int i = 1; i < argc; i += 2) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "influence_bench: " << arg << " needs a value\n";
      return 2;
    }
    const std::string value = argv[i + 1];
    if (arg == "--out")
      out = value;
    else if (arg == "--dataset")
      dataset = value;
    else if (arg == "--guide")
      guide_path = value;
    else if (arg == "--full-data")
      full_data = value;
    else if (arg == "--standard-steps")
      standard_steps = std::stoll(value);
    else if (arg == "--threads")
      threads = std::stoi(value);
    else if (arg == "--guide-threads")
      guide_threads = std::stoi(value);
    else if (arg == "--repeats")
      repeats = std::stoi(value);
    else if (arg == "--seed")
      seed = std::stoull(value);
    else if (arg == "--work-dir")
      work_dir = value;
    else if (arg == "--python")
      python_dir = value;
    else {
      std::cerr << "influence_bench: unknown argument " << arg << "\n" << usage;
      return 2;
    }
  }
  try {
    const std::string load_at_start = loadAverage();
    if (threads < 1 || guide_threads < 1 || repeats < 1) {
      throw std::invalid_argument("--threads, --guide-threads and --repeats must be >= 1");
    }
    // Both sides allocate the same way: tuned in-process here, the same tunables for Python.
    ftncfm::tuneMallocForTorch();
    setenv("GLIBC_TUNABLES",
           "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=17179869184", 0);
    ftncfm::DatasetCacheInfo info;
    const ftncfm::Dataset data = ftncfm::loadDatasetCache(dataset, &info);
    std::ostringstream guide_note;
    ftncfm::models::PolicyModel model = [&]() {
      if (!guide_path.empty()) {
        guide_note << "loaded from " << guide_path;
        return ftncfm::models::PolicyModel::load(guide_path);
      }
      ftncfm::models::GuideTrainingSettings settings;
      settings.standard_steps = standard_steps > 0
                                    ? standard_steps
                                    : ftncfm::models::standardStepsFromBaseline(full_data);
      settings.threads = guide_threads;
      auto guide = ftncfm::models::trainGuideModel(data, settings);
      guide_note << "trained here: " << guide.steps << " AdamW steps (" << settings.fraction
                 << " x " << settings.standard_steps << ", the train_steps of " << full_data
                 << "), lr " << settings.learning_rate << ", batch " << settings.batch_size
                 << ", seed " << settings.seed << ", " << guide.training_seconds << " s";
      return std::move(guide.model);
    }();
    ftncfm::models::setTorchThreads(threads);
    auto problem = ftncfm::influence::makePolicyProblem(model, data);
    const std::vector<int64_t> train(data.train_indices.begin(), data.train_indices.end());
    std::set<std::string> tasks;
    for (size_t i : data.validation_indices) tasks.insert(data.samples[i].task);
    if (tasks.empty()) throw std::runtime_error(dataset + " has no validation samples");
    const std::string task = *tasks.begin();
    std::vector<int64_t> validation;
    for (size_t i : data.validation_indices) {
      if (data.samples[i].task == task) validation.push_back(static_cast<int64_t>(i));
    }

    fi::LissaParams lissa;  // defaults: J = 50, d = 0.01, minibatch 32, R = 1, auto scale
    lissa.seed = seed;
    std::vector<double> s_val_times;
    at::Tensor s_val;
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      s_val = fi::taskInverseHvp(problem, train, validation, lissa).solution;
      s_val_times.push_back(secondsSince(start));
    }
    // Scoring, timed twice on the C++ side: through the pipeline's adapter (each chunk encoded
    // from the data set) and on inputs encoded once (the work the Python side does). Runs before
    // and after the Python child, fastest of each, since the shared machine's load swings.
    fi::ScoringOptions scoring;
    const auto n = static_cast<int64_t>(train.size());
    std::vector<size_t> train_rows(data.train_indices.begin(), data.train_indices.end());
    auto encoded = ftncfm::influence::makeEncodedPolicyProblem(model, data, train_rows);
    const auto positions = fi::allIndices(n);
    std::vector<double> pipeline_times, encoded_times, scores, encoded_scores;
    auto timeCpp = [&]() {
      for (int r = 0; r < repeats; ++r) {
        auto start = std::chrono::steady_clock::now();
        scores = fi::directionalDerivatives(problem, s_val, train, scoring);
        pipeline_times.push_back(secondsSince(start));
        start = std::chrono::steady_clock::now();
        encoded_scores = fi::directionalDerivatives(encoded, s_val, positions, scoring);
        encoded_times.push_back(secondsSince(start));
      }
    };
    timeCpp();
    double encoded_difference = 0.0, largest = 0.0;
    for (size_t i = 0; i < scores.size(); ++i) {
      encoded_difference = std::max(encoded_difference, std::abs(scores[i] - encoded_scores[i]));
      largest = std::max(largest, std::abs(scores[i]));
    }

    auto start = std::chrono::steady_clock::now();
    ftncfm::models::exportPolicyForPython(model, data, train_rows, work_dir);
    const double export_seconds = secondsSince(start);
    {
      const auto flat = s_val.detach().to(at::kFloat).contiguous();
      ftncfm::models::writeRawFloats(
          work_dir + "/s_val.f32",
          std::vector<float>(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel()));
      ftncfm::models::writeRawDoubles(work_dir + "/cpp_scores.f64", scores);
      std::ofstream meta(work_dir + "/bench.json");
      meta << "{\"threads\": " << threads << ", \"repeats\": " << repeats
           << ", \"chunk_size\": " << scoring.chunk_size << "}\n";
    }
    const std::string script = python_dir + "/influence_bench.py";
    const ftncfm::ProcessResult run =
        ftncfm::runProcess({"/usr/bin/python3", script, work_dir}, {}, /*capture_output=*/true);
    const std::string& python_output = run.output;
    if (run.exit_code != 0) {
      throw std::runtime_error("influence_bench: " + script + " failed:\n" + python_output);
    }
    std::cout << python_output;
    json python;
    try {
      python = json::parse(
          python_output.substr(python_output.find_last_of('\n', python_output.size() - 2) + 1));
    } catch (const json::exception&) {
      throw std::runtime_error("influence_bench: unexpected Python output:\n" + python_output);
    }
    timeCpp();
    const double python_rate = python.at("samples_per_second").get<double>();
    const double pipeline_rate = static_cast<double>(n) / fastest(pipeline_times);
    const double cpp_rate = static_cast<double>(n) / fastest(encoded_times);

    // One epoch of the same architecture at the downstream batch (docs/algorithm.md: 256), no
    // validation.
    ftncfm::models::TrainingConfig epoch;
    epoch.model = model.config();
    epoch.seed = seed + 1;
    epoch.threads = threads;
    epoch.batch_size = 256;
    epoch.budget_steps = (n + epoch.batch_size - 1) / epoch.batch_size;
    epoch.log_every = epoch.budget_steps;
    epoch.print_progress = false;
    ftncfm::models::TrainingSet epoch_set{&data, data.train_indices, nullptr, {}};
    const double epoch_seconds = ftncfm::models::train(epoch_set, epoch).seconds;

    std::ostringstream notes;
    notes << "Default guide model: PolicyNet with ModelConfig defaults, " << guide_note.str()
          << "; data " << dataset << " (" << data.samples.size() << " samples). s_val: task "
          << task << " (" << validation.size() << " validation samples), Hessian over all " << n
          << " training samples, LiSSA defaults (J=50, d=0.01, minibatch 32, R=1, auto scale incl. "
             "power iteration and g_val), fastest of "
          << repeats << ". Scoring: all " << n << " training samples against that s_val, chunks of "
          << scoring.chunk_size
          << ". cpp_samples_per_second and the ratio: inputs encoded once, as the Python side gets "
             "them (same network, same numbers); cpp_pipeline_samples_per_second: through "
             "makePolicyProblem, which encodes each chunk from the data set (the influence "
             "nodes' path). Fastest of "
          << 2 * repeats << " C++ runs (" << repeats << " before and " << repeats
          << " after the Python child) and of " << repeats
          << " Python runs. Python: the same batched double-backward algorithm, Debian "
             "python3-torch, PolicyNet's forward ported in ftncfm_models/src/tools/policy_net.py "
             "with the same "
             "weights and inputs, run as a child process. epoch: one AdamW pass over the training "
             "samples, batch 256, no validation. Same environment both sides (threads, "
             "OMP_WAIT_POLICY, malloc tunables: see environment).";
    json j;
    j["s_val_seconds"] = fastest(s_val_times);
    j["cpp_samples_per_second"] = cpp_rate;
    j["python_samples_per_second"] = python_rate;
    j["ratio"] = cpp_rate / python_rate;
    j["epoch_seconds"] = epoch_seconds;
    j["cpp_pipeline_samples_per_second"] = pipeline_rate;
    j["python_forward_max_abs_difference"] = python.at("forward_max_abs_difference");
    j["python_max_relative_score_difference"] = python.at("max_relative_score_difference");
    j["encoded_vs_pipeline_max_relative_score_difference"] =
        largest > 0.0 ? encoded_difference / largest : 0.0;
    j["model"] = {{"image_encoder", model.config().image_encoder},
                  {"parameters", model.parameterCount()},
                  {"guide", guide_note.str()}};
    j["data"] = {{"dataset", dataset},
                 {"dataset_id", info.id},
                 {"samples", data.samples.size()},
                 {"scored_samples", n},
                 {"s_val_task", task},
                 {"s_val_validation_samples", validation.size()}};
    j["runs"] = {{"s_val_seconds", s_val_times},
                 {"cpp_encoded_seconds", encoded_times},
                 {"cpp_pipeline_seconds", pipeline_times},
                 {"python_seconds", python.at("run_seconds")},
                 {"export_seconds", export_seconds}};
    j["environment"] = {{"threads", threads},
                        {"OMP_WAIT_POLICY", envOr("OMP_WAIT_POLICY", "unset")},
                        {"GLIBC_TUNABLES", envOr("GLIBC_TUNABLES", "unset")},
                        {"malloc",
                         "C++ tuned in-process (tuneMallocForTorch), the Python child "
                         "through GLIBC_TUNABLES, the same thresholds"},
                        {"load_average_at_start", load_at_start},
                        {"load_average_at_end", loadAverage()}};
    j["notes"] = notes.str();
    std::ofstream file(out);
    if (!file) throw std::runtime_error("influence_bench: cannot write '" + out + "'");
    file << j.dump(2) << "\n";
    if (!file) throw std::runtime_error("influence_bench: writing '" + out + "' failed");
    std::cout << "s_val " << fastest(s_val_times) << " s; C++ " << cpp_rate
              << " samples/s (pipeline " << pipeline_rate << "); Python " << python_rate
              << " samples/s; epoch " << epoch_seconds << " s; wrote " << out << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "influence_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
