// influence_bench: seconds for one s_val (LiSSA, defaults), samples/second of Score_base by the
// batched directional derivative, and one training epoch as the yardstick; then the same scoring
// algorithm in Python (Debian's python3-torch) on the same weights and data, run from this process
// so both sides share one environment. Writes docs/results/influence_bench.json. Usage:
//   influence_bench [--out PATH] [--threads N] [--samples N] [--repeats R] [--seed S]
//                   [--work-dir DIR] [--python SCRIPT]
#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ftncfm_influence/base_influence.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace fi = ftncfm::influence;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void write_raw(const std::string& path, const at::Tensor& t) {
  auto c = t.detach().contiguous();
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(c.data_ptr()), static_cast<std::streamsize>(c.nbytes()));
  if (!out) throw std::runtime_error("influence_bench: cannot write '" + path + "'");
}

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

// 1-minute load average: timings on a shared machine mean little without it.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string first;
  return in >> first ? first : "unknown";
}

// The fastest run: on a shared machine the others are slowed by other processes.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
  std::string out = "docs/results/influence_bench.json";
  std::string work_dir = "/tmp/influence_bench";
  std::string python_script = "src/ftncfm_influence/lissa/bench/influence_bench.py";
  int threads = 1;
  int64_t samples = 20000;
  int repeats = 5;
  uint64_t seed = 0;
  for (int i = 1; i < argc; i += 2) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "influence_bench: " << arg << " needs a value\n";
      return 2;
    }
    const std::string value = argv[i + 1];
    if (arg == "--out")
      out = value;
    else if (arg == "--threads")
      threads = std::stoi(value);
    else if (arg == "--samples")
      samples = std::stoll(value);
    else if (arg == "--repeats")
      repeats = std::stoi(value);
    else if (arg == "--seed")
      seed = std::stoull(value);
    else if (arg == "--work-dir")
      work_dir = value;
    else if (arg == "--python")
      python_script = value;
    else {
      std::cerr << "influence_bench: unknown argument " << arg << "\n";
      return 2;
    }
  }
  at::set_num_threads(threads);
  try {
    fi::MlpSpec spec;  // the 76k-parameter stand-in for the guide model (see influence_validation)
    spec.train_samples = samples;
    spec.validation_samples = 1000;
    spec.inputs = 32;
    spec.hidden = {256, 256};
    spec.outputs = 8;
    spec.seed = seed;
    auto model = fi::make_mlp_problem(spec);
    fi::AdamSpec warmup;
    warmup.steps = 100;
    warmup.batch_size = 64;
    warmup.learning_rate = 1e-3;
    fi::train_adam(model.problem, model.train, warmup);

    fi::AdamSpec epoch;  // one pass over the training set at the downstream batch size
    epoch.batch_size = 256;
    epoch.steps = (samples + epoch.batch_size - 1) / epoch.batch_size;
    epoch.learning_rate = 1e-4;
    auto start = std::chrono::steady_clock::now();
    fi::train_adam(model.problem, model.train, epoch);
    const double epoch_seconds = seconds_since(start);

    fi::LissaParams lissa;  // defaults: J = 50, d = 0.01, minibatch 32, R = 1, auto scale
    lissa.seed = seed;
    std::vector<double> s_val_times;
    at::Tensor s_val;
    for (int r = 0; r < repeats; ++r) {
      start = std::chrono::steady_clock::now();
      s_val = fi::task_inverse_hvp(model.problem, model.train, model.validation, lissa).solution;
      s_val_times.push_back(seconds_since(start));
    }
    fi::ScoringOptions scoring;
    std::vector<double> score_times;
    std::vector<double> scores;
    for (int r = 0; r < repeats; ++r) {
      start = std::chrono::steady_clock::now();
      scores = fi::directional_derivatives(model.problem, s_val, model.train, scoring);
      score_times.push_back(seconds_since(start));
    }
    const double cpp_rate = static_cast<double>(samples) / fastest(score_times);

    // Hand the same model and data to the Python side.
    std::system(("mkdir -p '" + work_dir + "'").c_str());
    for (size_t i = 0; i < model.problem.params.size(); ++i) {
      write_raw(work_dir + "/param" + std::to_string(i) + ".f32", model.problem.params[i]);
    }
    auto train_idx = fi::index_tensor(model.train);
    write_raw(work_dir + "/inputs.f32", model.inputs.index_select(0, train_idx));
    write_raw(work_dir + "/targets.f32", model.targets.index_select(0, train_idx));
    write_raw(work_dir + "/s_val.f32", s_val);
    write_raw(work_dir + "/cpp_scores.f64", at::tensor(scores, at::kDouble));
    {
      std::ofstream meta(work_dir + "/meta.json");
      meta << "{\"widths\": [" << spec.inputs;
      for (auto h : spec.hidden) meta << ", " << h;
      meta << ", " << spec.outputs << "], \"samples\": " << samples
           << ", \"chunk_size\": " << scoring.chunk_size << ", \"threads\": " << threads
           << ", \"repeats\": " << repeats << "}\n";
    }
    const std::string command = "/usr/bin/python3 '" + python_script + "' '" + work_dir + "'";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("influence_bench: cannot run " + command);
    std::string python_output;
    char buffer[256];
    while (fgets(buffer, sizeof buffer, pipe)) python_output += buffer;
    if (pclose(pipe) != 0) {
      throw std::runtime_error("influence_bench: " + command + " failed:\n" + python_output);
    }
    // Last line: "<samples_per_second> <max relative difference to the C++ scores>".
    std::istringstream last(
        python_output.substr(python_output.find_last_of('\n', python_output.size() - 2) + 1));
    double python_rate = 0.0, max_relative_difference = 0.0;
    if (!(last >> python_rate >> max_relative_difference)) {
      throw std::runtime_error("influence_bench: unexpected Python output:\n" + python_output);
    }

    std::ofstream json(out);
    if (!json) throw std::runtime_error("influence_bench: cannot write '" + out + "'");
    json << "{\n  \"s_val_seconds\": " << fastest(s_val_times)
         << ",\n  \"cpp_samples_per_second\": " << cpp_rate
         << ",\n  \"python_samples_per_second\": " << python_rate
         << ",\n  \"ratio\": " << cpp_rate / python_rate
         << ",\n  \"epoch_seconds\": " << epoch_seconds
         << ",\n  \"python_max_relative_score_difference\": " << max_relative_difference
         << ",\n  \"notes\": \"Stand-in for the guide model: tanh MLP 32-256-256-8 ("
         << fi::parameter_count(model.problem) << " params), " << samples
         << " training samples scored against one s_val, chunks of " << scoring.chunk_size
         << ", fastest of " << repeats << " runs each side. s_val: LiSSA defaults (J=50, d=0.01, "
         << "minibatch 32, R=1, auto scale incl. power iteration and g_val). epoch: one Adam pass, "
         << "batch 256. Python: the same batched double-backward algorithm with Debian "
         << "python3-torch on the same weights/data, run as a child process. Environment: "
         << threads << " thread(s), OMP_WAIT_POLICY=" << env_or("OMP_WAIT_POLICY", "unset")
         << ", GLIBC_TUNABLES=" << env_or("GLIBC_TUNABLES", "unset") << ", load average at the end "
         << load_average() << ". The lead reruns this on the default guide model.\"\n}\n";
    std::cout << "s_val " << fastest(s_val_times) << " s; C++ " << cpp_rate << " samples/s; Python "
              << python_rate << " samples/s; epoch " << epoch_seconds << " s; wrote " << out
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "influence_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
