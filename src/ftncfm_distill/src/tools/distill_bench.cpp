// distill_bench: seconds per iteration of the NCFM minmax loop (psi forward, the weighted loss,
// the AdamW descent step on the synthetic set and the SGD ascent step on psi) and of the loss alone
// (with and without psi), at sizes given on the command line, against the Python reference
// (ncfm_reference.py on Debian's python3-torch) at equal sizes and threads.
//
// The features are the states themselves (StateFeatures, h = s), so these numbers are the loss and
// the loop alone, comparable with other implementations at equal sizes; the guide encoder's own
// cost is measured by the training and influence benches.
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_core/load_average.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_core/subprocess.h"
#include "ftncfm_distill/atomic_file.h"
#include "ftncfm_distill/cf_loss.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/state_features.h"

namespace {

using ftncfm::distill::DistillParams;

constexpr const char* kUsage = R"(usage: distill_bench [options]

Times one iteration of the NCFM minmax loop (psi forward, loss, AdamW descent on the synthetic set,
SGD ascent on psi) and the loss alone (forward, with and without psi), median of --runs, on
features h = states of width --dim (no encoder), then runs the Python reference at the same sizes
and threads and reports both.

  --real N           real samples per task (default 5000)
  --synthetic M      synthetic minibatch per task and iteration (default 32)
  --ratio R          synthetic set size / real (default M / N: the whole set is the minibatch);
                     a larger set at the same M must not cost more per iteration
  --ratios R1,R2     also time the iteration at these ratios (iteration_seconds_by_ratio)
  --dim D            feature width (default 128)
  --frequencies K    frequencies per iteration (default 1024)
  --tasks T          tasks (default 1); the loss alone is timed on the first
  --threads T        intra-op threads, both sides (default 1)
  --runs R           timed runs per measurement, the median is reported (default 7)
  --warmup W         untimed runs first (default 2)
  --real-side S      weighted | sampled (default weighted)
  --real-batch B     real minibatch when sampled (default 256)
  --psi-norm N       layer_norm | batch_norm (default layer_norm)
  --seed S           data and run seed (default 42)
  --python PATH      the interpreter (default /usr/bin/python3)
  --reference PATH   ncfm_reference.py (default: the source tree's, else beside this binary)
  --no-python        skip the Python reference
  --out FILE         write the JSON there (atomically); always printed to stdout
  --help             this text; nothing is run or written
)";

struct Options {
  int64_t real = 5000;
  int64_t synthetic = 32;
  double ratio = 0.0;          // 0: synthetic / real
  std::vector<double> ratios;  // more ratios whose iteration is timed too
  int64_t dim = 128;
  int64_t frequencies = 1024;
  int64_t tasks = 1;
  int threads = 1;
  int runs = 7;
  int warmup = 2;
  std::string real_side = "weighted";
  int64_t real_batch = 256;
  std::string psi_norm = "layer_norm";
  uint64_t seed = 42;
  std::string python = "/usr/bin/python3";
  std::string reference;
  bool no_python = false;
  std::string out;
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    auto integer = [&]() -> int64_t {
      const std::string text = value();
      size_t used = 0;
      const long long parsed = std::stoll(text, &used);
      if (used != text.size() || parsed <= 0) {
        throw std::invalid_argument(arg + " needs a positive integer, got '" + text + "'");
      }
      return parsed;
    };
    if (arg == "--help" || arg == "-h") {
      help = true;
    } else if (arg == "--real") {
      o.real = integer();
    } else if (arg == "--synthetic") {
      o.synthetic = integer();
    } else if (arg == "--ratios") {
      std::stringstream list(value());
      for (std::string item; std::getline(list, item, ',');) {
        const double r = std::stod(item);
        if (!(r > 0.0 && r <= 1.0))
          throw std::invalid_argument("--ratios: " + item + " not in (0, 1]");
        o.ratios.push_back(r);
      }
    } else if (arg == "--ratio") {
      const std::string text = value();
      o.ratio = std::stod(text);
      if (!(o.ratio > 0.0 && o.ratio <= 1.0)) {
        throw std::invalid_argument("--ratio must be in (0, 1], got " + text);
      }
    } else if (arg == "--dim") {
      o.dim = integer();
    } else if (arg == "--frequencies") {
      o.frequencies = integer();
    } else if (arg == "--tasks") {
      o.tasks = integer();
    } else if (arg == "--threads") {
      o.threads = static_cast<int>(integer());
    } else if (arg == "--runs") {
      o.runs = static_cast<int>(integer());
    } else if (arg == "--warmup") {
      const std::string text = value();
      o.warmup = std::stoi(text);
      if (o.warmup < 0) throw std::invalid_argument("--warmup must be >= 0");
    } else if (arg == "--real-side") {
      o.real_side = value();
      ftncfm::distill::parseRealSide(o.real_side);
    } else if (arg == "--real-batch") {
      o.real_batch = integer();
    } else if (arg == "--psi-norm") {
      o.psi_norm = value();
      ftncfm::distill::parsePsiNorm(o.psi_norm);
    } else if (arg == "--seed") {
      o.seed = std::stoull(value());
    } else if (arg == "--python") {
      o.python = value();
    } else if (arg == "--reference") {
      o.reference = value();
    } else if (arg == "--no-python") {
      o.no_python = true;
    } else if (arg == "--out") {
      o.out = value();
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  if (o.synthetic > o.real) throw std::invalid_argument("--synthetic must not exceed --real");
  if (o.ratio == 0.0) o.ratio = static_cast<double>(o.synthetic) / static_cast<double>(o.real);
  return o;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<double> timeRuns(const std::function<void()>& function, int runs, int warmup) {
  for (int i = 0; i < warmup; ++i) function();
  std::vector<double> seconds;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    function();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return seconds;
}

double peakRssMb(int who) {
  struct rusage usage {};
  getrusage(who, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

std::string referenceScript(const Options& o, const char* argv0) {
  if (!o.reference.empty()) return o.reference;
  if (std::filesystem::exists(NCFM_REFERENCE_PY)) return NCFM_REFERENCE_PY;
  std::error_code error;
  const auto self = std::filesystem::canonical("/proc/self/exe", error);
  const auto beside =
      (error ? std::filesystem::path(argv0) : self).parent_path() / "ncfm_reference.py";
  return beside.string();
}

// A double as text that parses back to the same value.
std::string exact(double value) {
  std::ostringstream text;
  text << std::setprecision(17) << value;
  return text.str();
}

nlohmann::json runPython(const Options& o, const std::string& script) {
  const auto output = std::filesystem::temp_directory_path() /
                      ("distill_bench_python_" + std::to_string(::getpid()) + ".json");
  // The same heap settings as this process (tuneMallocForTorch), through glibc's environment;
  // the arguments go to Python as they are (no shell).
  const std::vector<std::string> command = {o.python,
                                            script,
                                            "bench",
                                            "--real",
                                            std::to_string(o.real),
                                            "--synthetic",
                                            std::to_string(o.synthetic),
                                            "--ratio",
                                            exact(o.ratio),
                                            "--dim",
                                            std::to_string(o.dim),
                                            "--frequencies",
                                            std::to_string(o.frequencies),
                                            "--tasks",
                                            std::to_string(o.tasks),
                                            "--threads",
                                            std::to_string(o.threads),
                                            "--runs",
                                            std::to_string(o.runs),
                                            "--warmup",
                                            std::to_string(o.warmup),
                                            "--real-side",
                                            o.real_side,
                                            "--real-batch",
                                            std::to_string(o.real_batch),
                                            "--psi-norm",
                                            o.psi_norm,
                                            "--seed",
                                            std::to_string(o.seed),
                                            "--output",
                                            output.string()};
  const ftncfm::ProcessResult run = ftncfm::runProcess(
      command, {"GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold="
                "17179869184"});
  if (run.exit_code != 0) {
    throw std::runtime_error("the Python reference " + script + " failed (exit " +
                             std::to_string(run.exit_code) + ")");
  }
  std::ifstream stream(output);
  nlohmann::json result = nlohmann::json::parse(stream);
  std::filesystem::remove(output);
  return result;
}

int benchMain(const Options& o, const char* argv0) {
  at::set_num_threads(o.threads);
  ftncfm::tuneMallocForTorch();  // as ftncfm_distill does
  const double load_at_start = ftncfm::loadAverage1Min();
  at::Generator g = at::detail::createCPUGenerator(o.seed);
  std::vector<ftncfm::distill::RealTaskData> tasks;
  for (int64_t k = 0; k < o.tasks; ++k) {
    ftncfm::distill::RealTaskData task;
    task.task_index = k;
    task.task = "bench" + std::to_string(k);
    task.states = at::randn({o.real, o.dim}, g);
    task.probabilities = at::rand({o.real}, g, at::kDouble) + 0.05;
    task.images = at::zeros({o.real, 3, 1, 1});
    task.actions = at::zeros({o.real, 1});
    for (int64_t i = 0; i < o.real; ++i) task.ids.push_back(std::to_string(i));
    tasks.push_back(std::move(task));
  }
  const at::Tensor real = tasks[0].states;
  const at::Tensor p = tasks[0].probabilities;

  DistillParams params;
  params.ratio = o.ratio;
  params.seed = o.seed;
  params.max_iterations = 1000000;
  params.plateau_window = 0;
  params.synthetic_batch = o.synthetic;
  params.real_side = ftncfm::distill::parseRealSide(o.real_side);
  params.real_batch = o.real_batch;
  params.psi.frequencies = o.frequencies;
  params.psi.norm = ftncfm::distill::parsePsiNorm(o.psi_norm);
  ftncfm::distill::StateFeatures network(o.dim);
  nlohmann::json by_ratio = nlohmann::json::object();
  for (double r : o.ratios) {
    DistillParams at_ratio = params;
    at_ratio.ratio = r;
    ftncfm::distill::Distiller other(network, tasks, at_ratio);
    other.realFeatures(0);
    std::ostringstream key;  // "0.01", not 0.010000000000000000208
    key << r;
    by_ratio[key.str()] = median(timeRuns([&] { other.step(); }, o.runs, o.warmup));
  }
  ftncfm::distill::Distiller distiller(network, std::move(tasks), params);
  distiller.realFeatures(0);  // computed once, outside the timing

  const std::vector<double> iteration = timeRuns([&] { distiller.step(); }, o.runs, o.warmup);
  const at::Tensor synthetic = distiller.synthetic()[0].states.detach();
  const at::Tensor t = at::randn({o.frequencies, o.dim}, g);
  std::vector<double> loss;
  std::vector<double> loss_psi;
  {
    // The real side as configured: all N weighted by p, or a p-sampled minibatch.
    auto lossAt = [&](const at::Tensor& frequencies) {
      if (params.real_side == ftncfm::distill::RealSide::kWeighted) {
        return ftncfm::distill::weightedCfLoss(real, p, synthetic, frequencies);
      }
      return ftncfm::distill::sampledCfLoss(real, p, synthetic, frequencies, o.real_batch, g);
    };
    at::NoGradGuard no_grad;
    loss = timeRuns([&] { lossAt(t); }, o.runs, o.warmup);
    loss_psi = timeRuns([&] { lossAt(distiller.psi().frequencies(o.frequencies, 1.0, g)); }, o.runs,
                        o.warmup);
  }
  const double rss = peakRssMb(RUSAGE_SELF);

  nlohmann::json result = {
      {"iteration_seconds", median(iteration)},
      {"loss_seconds", median(loss)},
      {"loss_psi_seconds", median(loss_psi)},
      {"peak_rss_mb", rss},
      {"load_average_1min_at_start", load_at_start},
      {"load_average_1min_at_end", ftncfm::loadAverage1Min()},
      {"sizes",
       {{"real", o.real},
        {"synthetic", o.synthetic},
        {"dim", o.dim},
        {"frequencies", o.frequencies},
        {"tasks", o.tasks}}},
      {"data_ratio", params.ratio},
      {"iteration_seconds_by_ratio", by_ratio},
      {"synthetic_set", distiller.budgets()[0]},
      {"threads", o.threads},
      {"real_side", o.real_side},
      {"real_batch", o.real_batch},
      {"psi_norm", o.psi_norm},
      {"runs",
       {{"iteration_seconds", iteration}, {"loss_seconds", loss}, {"loss_psi_seconds", loss_psi}}},
      {"environment",
       {{"OMP_WAIT_POLICY", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : ""},
        {"GLIBC_TUNABLES", std::getenv("GLIBC_TUNABLES") ? std::getenv("GLIBC_TUNABLES") : ""}}},
      {"notes",
       "features h = states (no encoder): the loss and the loop alone. iteration: psi forward on "
       "K Gaussian noise vectors, the CF loss of every task (real side over all N samples "
       "weighted by p, or a p-sampled minibatch), backward, one row-wise AdamW step on the "
       "synthetic minibatch "
       "and one SGD ascent step on psi. loss: forward only, on task 0, real side as in the "
       "iteration (loss_psi includes the psi forward). Medians of `runs` after `warmup`. "
       "ratio = python_iteration_seconds / iteration_seconds (> 1: C++ faster)."},
  };
  if (!o.no_python) {
    const std::string script = referenceScript(o, argv0);
    const nlohmann::json python = runPython(o, script);
    result["python_iteration_seconds"] = python.at("iteration_seconds");
    result["python_loss_seconds"] = python.at("loss_seconds");
    result["python_loss_psi_seconds"] = python.at("loss_psi_seconds");
    result["python_peak_rss_mb"] = python.at("peak_rss_mb");
    result["python_torch_version"] = python.at("torch_version");
    result["ratio"] = python.at("iteration_seconds").get<double>() / median(iteration);
  }
  const std::string text = result.dump(2);
  std::cout << text << std::endl;
  if (!o.out.empty()) ftncfm::distill::writeFileAtomically(o.out, text + "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    bool help = false;
    const Options options = parse(argc, argv, help);
    if (help) {
      std::cout << kUsage;
      return 0;
    }
    return benchMain(options, argv[0]);
  } catch (const std::exception& error) {
    std::cerr << "distill_bench: " << error.what() << std::endl;
    return 2;
  }
}
