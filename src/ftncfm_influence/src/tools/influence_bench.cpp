// influence_bench: on the default guide model and the demo data set, seconds for one s_val (LiSSA
// defaults, incl. g_val and the scale estimate), samples/second of Score_base by the batched
// directional derivative over every training sample, and one training epoch of the same model as
// the yardstick; then the same scoring algorithm in Python (Debian's python3-torch, the network
// ported in ftncfm_models/src/tools/policy_net.py) on the same weights and inputs, run from this
// process so both sides share one environment, after a forward parity check (--no-python skips
// that part). Then issue 16's figures in epochs of that run: scoring all samples by each
// ScoringMethod and every task's s_val (R = 4) in one batched solve. Writes
// docs/results/influence_bench.json. Usage (repository root):
//   influence_bench [--out PATH] [--dataset data/demo.ftds] [--guide CKPT]
//     [--full-data docs/results/full_data.json | --standard-steps N] [--threads 1]
//     [--guide-threads 2] [--repeats 5] [--seed 0] [--work-dir DIR] [--python DIR_OF_SCRIPTS]
//     [--no-python]
#include <ATen/ATen.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_core/subprocess.h"
#include "ftncfm_influence/base_influence.h"
#include "ftncfm_influence/elite_selection.h"
#include "ftncfm_influence/hessian_vector.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/policy_problem.h"
#include "ftncfm_influence/rank_statistics.h"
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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Fraction of a's per-task elites (top 5 %) that are also b's.
double eliteOverlap(const std::vector<double>& a, const std::vector<double>& b,
                    const std::vector<int64_t>& task_of_sample) {
  const auto ea = fi::selectElites(a, task_of_sample, 0.05);
  const auto eb = fi::selectElites(b, task_of_sample, 0.05);
  const std::set<int64_t> in_a(ea.begin(), ea.end());
  size_t shared = 0;
  for (auto e : eb) shared += in_a.count(e);
  return static_cast<double>(shared) / static_cast<double>(ea.size());
}

// A seeded draw of `size` samples of `train` (all of them when fewer).
at::Tensor seededBatch(std::vector<int64_t> train, int64_t size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::shuffle(train.begin(), train.end(), rng);
  train.resize(std::min(train.size(), static_cast<size_t>(size)));
  return fi::indexTensor(train);
}

// How far a difference JVP's Gauss-Newton product is from forward mode's, by the step, on a
// seeded probe batch of the power iteration's size: along a random direction and along the top
// eigenvector (20 forward-mode power steps), where the scale estimate looks. Relative error of
// H v and the Rayleigh quotient v^T H v there.
json jvpStepScan(const fi::RegressionProblem& problem, const std::vector<int64_t>& train,
                 uint64_t seed) {
  const auto idx = seededBatch(train, fi::LissaParams{}.power_batch_size, seed);
  const int64_t n = fi::parameterCount(problem);
  at::manual_seed(seed);
  auto random = at::randn({n}, problem.params.front().options());
  random = random / random.norm();
  auto top = random.clone();
  for (int it = 0; it < 20; ++it) {
    const auto w = fi::hessianVectorProduct(problem, idx, top, fi::HessianKind::kGaussNewton);
    top = w / w.norm();
  }
  json scan = json::array();
  for (const auto& [direction_name, v] : {std::pair<std::string, at::Tensor>{"random", random},
                                          std::pair<std::string, at::Tensor>{"top", top}}) {
    const auto reference =
        fi::hessianVectorProduct(problem, idx, v, fi::HessianKind::kGaussNewton).to(at::kDouble);
    const double reference_rayleigh = at::dot(reference, v.to(at::kDouble)).item<double>();
    for (auto jvp :
         {fi::GaussNewtonJvp::kForwardDifference, fi::GaussNewtonJvp::kCentralDifference}) {
      for (double step : {3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6}) {
        fi::HessianProduct product;
        product.jvp = jvp;
        product.jvp_relative_step = step;
        const auto hv = fi::hessianVectorProduct(problem, idx, v, product).to(at::kDouble);
        const double error = ((hv - reference).norm() / reference.norm()).item<double>();
        const double rayleigh = at::dot(hv, v.to(at::kDouble)).item<double>();
        scan.push_back({{"direction", direction_name},
                        {"jvp", fi::gaussNewtonJvpName(jvp)},
                        {"relative_step", step},
                        {"relative_error", error},
                        {"rayleigh", rayleigh},
                        {"rayleigh_forward_mode", reference_rayleigh}});
        std::cout << "jvp step scan: " << direction_name << " " << fi::gaussNewtonJvpName(jvp)
                  << " step " << step << ": relative error " << error << ", v'Hv " << rayleigh
                  << " (forward mode " << reference_rayleigh << ")" << std::endl;
      }
    }
  }
  return scan;
}

// Seconds of one LiSSA step's products (9 vectors, a minibatch of 32: every task's h on one H_j)
// by each JVP, interleaved round by round so that the shared machine's load swings hit all alike;
// medians of `rounds`.
json gaussNewtonStepTimes(const fi::RegressionProblem& problem, const std::vector<int64_t>& train,
                          uint64_t seed, int rounds) {
  const auto idx = seededBatch(train, fi::LissaParams{}.minibatch_size, seed + 1);
  at::manual_seed(seed + 1);
  std::vector<at::Tensor> vs;
  for (int t = 0; t < 9; ++t) vs.push_back(at::randn({fi::parameterCount(problem)}));
  const std::vector<fi::GaussNewtonJvp> jvps = {fi::GaussNewtonJvp::kForwardMode,
                                                fi::GaussNewtonJvp::kForwardDifference,
                                                fi::GaussNewtonJvp::kCentralDifference};
  std::map<std::string, std::vector<double>> times;
  for (int r = 0; r < rounds; ++r) {
    for (auto jvp : jvps) {
      fi::HessianProduct product;
      product.jvp = jvp;
      const auto t0 = std::chrono::steady_clock::now();
      fi::hessianVectorProducts(problem, idx, vs, product);
      times[fi::gaussNewtonJvpName(jvp)].push_back(secondsSince(t0));
    }
  }
  json out = json::object();
  const double reference = median(times.at("forward_mode"));
  for (const auto& [name, runs] : times) {
    out[name] = {{"seconds_median", median(runs)},
                 {"speedup_vs_forward_mode", reference / median(runs)},
                 {"runs", runs}};
    std::cout << "Gauss-Newton step, 9 vectors, batch " << idx.numel() << ", J v by " << name
              << ": " << median(runs) << " s (" << reference / median(runs) << "x forward mode)"
              << std::endl;
  }
  return out;
}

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
  bool python_side = true;
  bool s_val_only = false;
  bool out_given = false;
  const char* usage =
      "usage: influence_bench [--threads 1] [--dataset data/demo.ftds] [--guide CKPT |\n"
      "  --full-data docs/results/full_data.json | --standard-steps N] [--guide-threads 2]\n"
      "  [--repeats 5] [--seed 0] [--work-dir /tmp/influence_bench]\n"
      "  [--python src/ftncfm_influence/src/tools] [--out docs/results/influence_bench.json]\n"
      "  [--methods-only] (only the scoring methods and the batched s_val: no encoded-input,\n"
      "  Python or task-by-task runs, which take hours and gigabytes on the benchmark set)\n"
      "  [--s-val-only] (with --methods-only's reductions, no scoring methods either: the epoch\n"
      "  and the all-task s_val by each Gauss-Newton JVP; needs --out, a partial file)\n"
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
    if (arg == "--methods-only" || arg == "--s-val-only") {
      python_side = false;
      s_val_only = s_val_only || arg == "--s-val-only";
      --i;  // a flag: no value follows
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "influence_bench: " << arg << " needs a value\n";
      return 2;
    }
    const std::string value = argv[i + 1];
    if (arg == "--out")
      out = value, out_given = true;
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
  if (s_val_only && !out_given) {
    std::cerr << "influence_bench: --s-val-only writes a partial file: name it with --out\n";
    return 2;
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
    double s_val_scale = 0.0;  // the auto scale s it used (it depends on the guide: issue 16)
    for (int r = 0; r < (python_side ? repeats : 1); ++r) {
      const auto start = std::chrono::steady_clock::now();
      const auto solved = fi::taskInverseHvp(problem, train, validation, lissa);
      s_val_times.push_back(secondsSince(start));
      s_val = solved.solution;
      s_val_scale = solved.scale;
    }
    // Scoring, timed twice on the C++ side: through the pipeline's adapter (each chunk encoded
    // from the data set) and on inputs encoded once (the work the Python side does). Runs before
    // and after the Python child, fastest of each, since the shared machine's load swings.
    fi::ScoringOptions scoring;
    const auto n = static_cast<int64_t>(train.size());
    std::vector<size_t> train_rows(data.train_indices.begin(), data.train_indices.end());
    fi::RegressionProblem encoded;
    if (python_side) encoded = ftncfm::influence::makeEncodedPolicyProblem(model, data, train_rows);
    const auto positions = fi::allIndices(n);
    std::vector<double> pipeline_times, encoded_times, scores, encoded_scores;
    auto timeCpp = [&]() {
      for (int r = 0; r < repeats; ++r) {
        auto start = std::chrono::steady_clock::now();
        scores = fi::directionalDerivatives(problem, s_val, train, scoring);
        pipeline_times.push_back(secondsSince(start));
        if (!python_side) continue;
        start = std::chrono::steady_clock::now();
        encoded_scores = fi::directionalDerivatives(encoded, s_val, positions, scoring);
        encoded_times.push_back(secondsSince(start));
      }
    };
    if (python_side) timeCpp();
    double encoded_difference = 0.0, largest = 0.0;
    for (size_t i = 0; i < encoded_scores.size(); ++i) {
      encoded_difference = std::max(encoded_difference, std::abs(scores[i] - encoded_scores[i]));
      largest = std::max(largest, std::abs(scores[i]));
    }

    double export_seconds = 0.0;
    json python;
    if (python_side) {
      auto start = std::chrono::steady_clock::now();
      ftncfm::models::exportPolicyForPython(model, data, train_rows, work_dir);
      export_seconds = secondsSince(start);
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
      try {
        python = json::parse(
            python_output.substr(python_output.find_last_of('\n', python_output.size() - 2) + 1));
      } catch (const json::exception&) {
        throw std::runtime_error("influence_bench: unexpected Python output:\n" + python_output);
      }
      timeCpp();
    }
    const double python_rate = python_side ? python.at("samples_per_second").get<double>() : 0.0;
    double pipeline_rate = python_side ? static_cast<double>(n) / fastest(pipeline_times) : 0.0;
    double cpp_rate = python_side ? static_cast<double>(n) / fastest(encoded_times) : 0.0;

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
    ftncfm::models::TrainingSet epoch_set{&data, data.train_indices, nullptr, {}, {}};
    const double epoch_seconds = ftncfm::models::train(epoch_set, epoch).seconds;

    // Issue 16 items 1 and 2, in epochs of the run above (same threads, same process): scoring all
    // N by each method against the same s_val, and s_val of every task with R = 4 in one batched
    // solve (shared minibatches and scale) beside task by task (seed + t, the earlier layout).
    json methods = json::object();
    std::vector<int64_t> task_of_sample;
    {
      std::map<std::string, int64_t> task_ids;
      for (auto i : train) {
        const auto& name = data.samples[static_cast<size_t>(i)].task;
        task_ids.emplace(name, static_cast<int64_t>(task_ids.size()));
        task_of_sample.push_back(task_ids.at(name));
      }
    }
    std::vector<double> exact_scores;
    std::string fastest_method;
    double fastest_method_seconds = 0.0;
    std::vector<fi::ScoringMethod> scoring_methods = {fi::ScoringMethod::kExact,
                                                      fi::ScoringMethod::kForward,
                                                      fi::ScoringMethod::kCentralDifference};
    if (s_val_only) scoring_methods.clear();
    for (auto method : scoring_methods) {
      fi::ScoringOptions options = scoring;
      options.method = method;
      std::vector<double> times, method_scores;
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        method_scores = fi::directionalDerivatives(problem, s_val, train, options);
        times.push_back(secondsSince(t0));
      }
      if (method == fi::ScoringMethod::kExact) {
        exact_scores = method_scores;
        if (!python_side) pipeline_rate = cpp_rate = static_cast<double>(n) / fastest(times);
      }
      const double seconds = median(times);
      json entry = {
          {"seconds_median", seconds},
          {"epochs", seconds / epoch_seconds},
          {"pearson_vs_exact", fi::pearsonCorrelation(exact_scores, method_scores)},
          {"elite_overlap_vs_exact", eliteOverlap(exact_scores, method_scores, task_of_sample)},
          {"runs", times}};
      if (method == fi::ScoringMethod::kCentralDifference) {
        entry["relative_step"] = options.relative_step;
      }
      methods[fi::scoringMethodName(method)] = entry;
      std::cout << "scoring " << fi::scoringMethodName(method) << ": " << seconds << " s ("
                << seconds / epoch_seconds << " epochs)" << std::endl;
      const bool valid = entry["pearson_vs_exact"].get<double>() >= 0.9999 &&
                         entry["elite_overlap_vs_exact"].get<double>() >= 0.99;
      if (valid && (fastest_method.empty() || seconds < fastest_method_seconds)) {
        fastest_method = fi::scoringMethodName(method);
        fastest_method_seconds = seconds;
      }
    }

    std::vector<std::string> task_names;
    std::vector<at::Tensor> g_vals;
    for (const auto& name : tasks) {
      std::vector<int64_t> task_validation;
      for (size_t i : data.validation_indices) {
        if (data.samples[i].task == name) task_validation.push_back(static_cast<int64_t>(i));
      }
      task_names.push_back(name);
      g_vals.push_back(fi::meanLossGradient(problem, task_validation));
    }
    const json jvp_step_scan = jvpStepScan(problem, train, seed);
    const json gauss_newton_step = gaussNewtonStepTimes(problem, train, seed, 3 * repeats);
    // Every task's s_val with R = 4 by each Gauss-Newton JVP, the same seed (so the same scale
    // probe and minibatches): what differs between them is only how J v is taken, measured as the
    // cosine of each task's solution against forward mode's. forward_mode runs first and is the
    // s_val_all_tasks of earlier files.
    fi::LissaParams all_tasks = lissa;
    all_tasks.repeats = 4;
    std::vector<double> batched_times;
    double shared_scale = 0.0;
    json jvps = json::object();
    std::vector<at::Tensor> reference_solutions;
    std::string s_val_jvp;
    double s_val_jvp_seconds = 0.0;
    // Round by round, every JVP once per round: the load swings of a shared machine then reach
    // each alike (solves one after another gave ratios that the step timing above contradicted).
    const std::vector<fi::GaussNewtonJvp> jvp_kinds = {fi::GaussNewtonJvp::kForwardMode,
                                                       fi::GaussNewtonJvp::kForwardDifference,
                                                       fi::GaussNewtonJvp::kCentralDifference};
    std::map<fi::GaussNewtonJvp, std::vector<double>> jvp_times;
    std::map<fi::GaussNewtonJvp, std::vector<fi::LissaResult>> jvp_solutions;
    for (int r = 0; r < std::max(1, repeats / 2); ++r) {
      for (auto jvp : jvp_kinds) {
        fi::LissaParams params = all_tasks;
        params.gauss_newton_jvp = jvp;
        const auto t0 = std::chrono::steady_clock::now();
        jvp_solutions[jvp] = fi::lissaInverseHvps(problem, g_vals, train, params);
        jvp_times[jvp].push_back(secondsSince(t0));
      }
    }
    for (auto jvp : jvp_kinds) {
      const std::vector<double>& times = jvp_times.at(jvp);
      const std::vector<fi::LissaResult>& solved = jvp_solutions.at(jvp);
      if (jvp == fi::GaussNewtonJvp::kForwardMode) {
        batched_times = times;
        shared_scale = solved.front().scale;
        for (const auto& one : solved) reference_solutions.push_back(one.solution);
      }
      std::vector<double> cosines;
      for (size_t t = 0; t < solved.size(); ++t) {
        const auto a = solved[t].solution.to(at::kDouble);
        const auto b = reference_solutions[t].to(at::kDouble);
        cosines.push_back((at::dot(a, b) / (a.norm() * b.norm())).item<double>());
      }
      const double seconds = median(times);
      const double min_cosine = *std::min_element(cosines.begin(), cosines.end());
      json entry = {{"seconds_median", seconds},
                    {"epochs", seconds / epoch_seconds},
                    {"runs", times},
                    {"scale", solved.front().scale},
                    // The last round's: the power iteration inside the solve's seconds.
                    {"scale_seconds", solved.front().scale_seconds},
                    {"cosine_vs_forward_mode", cosines},
                    {"min_cosine_vs_forward_mode", min_cosine}};
      if (jvp != fi::GaussNewtonJvp::kForwardMode) {
        entry["jvp_relative_step"] = all_tasks.jvp_relative_step;
      }
      jvps[fi::gaussNewtonJvpName(jvp)] = entry;
      std::cout << "s_val, " << g_vals.size() << " tasks, R = 4, J v by "
                << fi::gaussNewtonJvpName(jvp) << ": " << seconds << " s ("
                << seconds / epoch_seconds << " epochs), min cosine to forward mode " << min_cosine
                << std::endl;
      if (min_cosine >= 0.999 && (s_val_jvp.empty() || seconds < s_val_jvp_seconds)) {
        s_val_jvp = fi::gaussNewtonJvpName(jvp);
        s_val_jvp_seconds = seconds;
      }
    }
    double task_by_task_seconds = 0.0;
    if (python_side) {
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t t = 0; t < g_vals.size(); ++t) {
        auto one = all_tasks;
        one.seed = all_tasks.seed + t;
        fi::lissaInverseHvp(problem, g_vals[t], train, one);
      }
      task_by_task_seconds = secondsSince(t0);
    }
    const double s_val_all_seconds = median(batched_times);
    std::cout << "s_val, " << g_vals.size() << " tasks, R = 4: batched " << s_val_all_seconds
              << " s (" << s_val_all_seconds / epoch_seconds << " epochs), task by task "
              << task_by_task_seconds << " s" << std::endl;

    std::ostringstream notes;
    notes
        << "Default guide model: PolicyNet with ModelConfig defaults, " << guide_note.str()
        << "; data " << dataset << " (" << data.samples.size() << " samples). s_val: task " << task
        << " (" << validation.size() << " validation samples), Hessian over all " << n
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
           "OMP_WAIT_POLICY, malloc tunables: see environment). scoring_methods: all "
        << n
        << " training samples against that s_val by each ScoringMethod through "
           "makePolicyProblem, median of "
        << repeats
        << " runs, agreement with the exact (double-backward) scores: Pearson and the overlap "
           "of the per-task top-5 % elites; scoring_method / scoring_epochs: the fastest method "
           "that passes Pearson >= 0.9999 and overlap >= 0.99. s_val_epochs: every task's s_val "
           "(R = 4, the other LiSSA settings the defaults, incl. g_val outside the timing and the "
           "one shared scale estimate inside) by one batched solve, median of "
        << std::max(1, repeats / 2)
        << " runs, with the fastest Gauss-Newton JVP (s_val_jvps) whose every task's solution "
           "has cosine >= 0.999 to forward mode's (same seed, same minibatches); "
           "s_val_all_tasks is forward mode's; task_by_task_seconds: the same tasks one at a time "
           "(seed + t), once. Epochs "
           "are of this data set: on a small set the s_val figure in epochs is large, since "
           "s_val's cost does not grow with N.";
    json j;
    j["s_val_seconds"] = fastest(s_val_times);
    j["s_val_scale"] = s_val_scale;
    j["cpp_samples_per_second"] = cpp_rate;
    if (python_side) {
      j["python_samples_per_second"] = python_rate;
      j["ratio"] = cpp_rate / python_rate;
    }
    j["epoch_seconds"] = epoch_seconds;
    j["cpp_pipeline_samples_per_second"] = pipeline_rate;
    j["scoring_method"] = s_val_only ? json() : json(fastest_method);
    j["scoring_epochs"] = s_val_only ? json() : json(fastest_method_seconds / epoch_seconds);
    j["scoring_methods"] = methods;
    j["s_val_method"] =
        "batched: lissaInverseHvps, all tasks on shared minibatches, one scale; J v by " +
        s_val_jvp;
    j["s_val_jvp"] = s_val_jvp;
    j["s_val_epochs"] = s_val_jvp_seconds / epoch_seconds;
    j["s_val_jvps"] = jvps;
    j["jvp_step_scan"] = jvp_step_scan;
    j["gauss_newton_step_seconds"] = gauss_newton_step;
    j["s_val_all_tasks"] = {
        {"tasks", task_names},
        {"repeats", all_tasks.repeats},
        {"depth", all_tasks.depth},
        {"minibatch_size", all_tasks.minibatch_size},
        {"scale", shared_scale},
        {"batched_seconds_median", s_val_all_seconds},
        {"batched_runs", batched_times},
        {"task_by_task_seconds", python_side ? json(task_by_task_seconds) : json()}};
    if (python_side) {
      j["python_forward_max_abs_difference"] = python.at("forward_max_abs_difference");
      j["python_max_relative_score_difference"] = python.at("max_relative_score_difference");
      j["encoded_vs_pipeline_max_relative_score_difference"] =
          largest > 0.0 ? encoded_difference / largest : 0.0;
    }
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
                 {"python_seconds", python_side ? python.at("run_seconds") : json()},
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
