// ftncfm_distill: one coreset from a data set cache (stage 3, issue 12) for scripts.
//   ftncfm_distill --dataset CACHE --guide CKPT [--weights influence.json] --method M --ratio 0.05
//                  --out DIR [--seed N] [--iterations N] [--threads N] ...
// Prints a progress line to stderr; exit 0 on success, 2 on bad arguments (before any work),
// 1 when the work fails.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ftncfm_distill/coreset_job.h"
#include "ftncfm_distill/coreset_options.h"

namespace {

using ftncfm::distill::CoresetJobSpec;

const char* kUsage = R"(usage: ftncfm_distill --dataset CACHE --method METHOD --out DIR [options]

Makes a coreset of the data set's training split: DIR/coreset.bag (the recorded bag layout, one
one-step episode per sample, readable by ftncfm_ingest) and DIR/manifest.json.

methods (all at the same per-task budgets, round(ratio * N) split over tasks, at least 1 each):
  ftncfm          influence-weighted NCFM, p from --weights (needs --guide, --weights)
  uniform_ncfm    NCFM with uniform weights (needs --guide)
  random_weights  NCFM with the weights' p permuted within each task (needs --guide, --weights)
  random          a seeded random subset of real training samples
  topk            the real training samples with the highest Score_base per task (needs --weights)

options:
  --dataset CACHE        data set cache (from ftncfm_ingest)
  --guide CKPT           guide policy checkpoint: the frozen feature network of NCFM
  --weights FILE         stage-1 influence results JSON
  --weight-field NAME    base_score (default) or refined_weight
  --gamma G              uniform floor of the weights' probabilities (default 0.05)
  --probability-mapping M
                         weights to p per task: clip (default; max(w, 0)), shift_min (w - min)
                         or softmax (at the temperature, in units of the task's weight std)
  --temperature T        softmax's temperature, > 0 (default 1.0)
  --method METHOD        see above (default ftncfm)
  --ratio R              synthetic / real samples, in (0, 1] (default 0.05)
  --out DIR              output directory (created)
  --seed N               every random choice (default 42)
  --iterations N         NCFM iteration cap (default 1000)
  --frequencies K        NCFM frequencies per iteration (default 1024)
  --synthetic-batch N    NCFM synthetic minibatch per task (default 32)
  --real-side SIDE       sampled (default: real_batch samples drawn by p) or weighted (all N)
  --plateau-window N     plateau rule window, 0 = off (default 100)
  --checkpoint PATH      NCFM checkpoint (resumed when it exists; PATH.taskK per task with
                         --independent-tasks true)
  --independent-tasks B  true: each task distilled on its own psi and seed, as distill workers
                         do (default false: one psi for all tasks)
  --synthesize-actions B false: every synthetic sample keeps its init's actions (the recorded
                         labels; default true); --synthesize-images / --synthesize-states alike
  --device DEV           cpu (default), cuda, cuda:1
  --threads N            torch threads (default 1)
  and every other option of config/distill.yaml as --name-with-dashes VALUE
  (--psi-lr, --synthetic-lr, --alpha, --beta, --init, --psi-norm, --plateau-patience, ...)
  --help                 this text; nothing is done
)";

[[noreturn]] void usageError(const std::string& message) {
  std::cerr << "ftncfm_distill: " << message << "\n(--help lists the options)\n";
  std::exit(2);
}

CoresetJobSpec parse(int argc, char** argv) {
  CoresetJobSpec spec;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
  }
  const std::map<std::string, std::string*> paths = {
      {"--dataset", &spec.dataset_path},
      {"--guide", &spec.guide_path},
      {"--weights", &spec.weights_path},
      {"--out", &spec.out_dir},
      {"--checkpoint", &spec.params.checkpoint_path}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) usageError("unexpected argument '" + arg + "'");
    if (i + 1 >= argc) usageError(arg + " needs a value");
    const std::string value = argv[++i];
    const auto path = paths.find(arg);
    if (path != paths.end()) {
      *path->second = value;
      continue;
    }
    std::string name = arg.substr(2);  // --synthetic-batch -> synthetic_batch
    std::replace(name.begin(), name.end(), '-', '_');
    try {
      ftncfm::distill::setCoresetOption(spec, name, value);
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();  // "option NAME: bad value ..." or "unknown ..."
      usageError(what.rfind("unknown option", 0) == 0 ? "unknown option '" + arg + "'"
                                                      : arg + what.substr(what.find(':')));
    }
  }
  try {
    ftncfm::distill::validate(spec);
  } catch (const std::invalid_argument& error) {
    usageError(error.what());
  }
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  const CoresetJobSpec spec = parse(argc, argv);
  ftncfm::distill::CoresetJobCallbacks callbacks;
  callbacks.stage = [](const std::string& stage) {
    std::cerr << "ftncfm_distill: " << stage << "\n";
  };
  const int64_t cap = spec.params.max_iterations;
  const int64_t every = std::max<int64_t>(1, cap / 100);
  callbacks.iteration = [every](const ftncfm::distill::CoresetIteration& it) {
    const int64_t done = it.iteration, total = it.max_iterations;
    const double loss = it.loss, eta = it.eta_seconds;
    if (done % every != 0 && done != total) return;
    std::ostringstream line;
    line << "iteration " << done << "/" << total << "  loss " << std::fixed << std::setprecision(6)
         << loss << "  eta ";
    if (eta < 0) {
      line << "?";
    } else {
      line << std::lround(eta) << " s";
    }
    std::cerr << line.str() << "\n";
  };
  try {
    const auto result = ftncfm::distill::runCoresetJob(spec, callbacks);
    std::string budgets;
    for (int64_t b : result.budgets) budgets += (budgets.empty() ? "" : ",") + std::to_string(b);
    std::cout << "coreset " << spec.method << ": " << result.samples << " samples (budgets "
              << budgets << "), " << result.status;
    if (result.iterations > 0) std::cout << " after " << result.iterations << " iterations";
    std::cout << "\nbag " << result.bag_path << "\nmanifest " << result.manifest_path << "\n";
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "ftncfm_distill: " << error.what() << "\n";
    return 1;
  }
}
