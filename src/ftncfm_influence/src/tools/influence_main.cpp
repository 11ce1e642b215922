// ftncfm_influence: stage 1 in one process, for scripts (the coordinator and workers do the same
// over ROS). Writes the influence results file (docs/influence.md, "Results file").
//   ftncfm_influence --data CACHE --model GUIDE --out RESULTS.json [options]
// Exit 0 on success, 2 on bad arguments (before any work), 1 when the work fails. A run killed
// while scoring resumes from RESULTS.json.journal when the same command is run again.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_core/job_files.h"
#include "ftncfm_core/text_numbers.h"
#include "ftncfm_influence/influence_job.h"
#include "ftncfm_influence/influence_journal.h"
#include "ftncfm_influence/influence_options.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_models/policy_model.h"

namespace {

using ftncfm::influence::InfluenceJobParams;

constexpr char kUsage[] =
    R"(usage: ftncfm_influence --data CACHE --model GUIDE --out RESULTS.json [options]

Stage 1 (docs/influence.md): s_val = (H + d s I)^-1 g_val per task by LiSSA on the task's
validation samples, then Score_base = g_i^T s_val for every training sample and the elites per
task; writes the results file that ftncfm_distill --weights and the refinement read. The same
options as the coordinator's parameters (config/influence_coordinator.yaml), with the lissa/
prefix dropped and '-' for '_':
  --depth N --damping X --minibatch-size N --repeats N --scale X (0 = auto)
  --scale-margin X --power-iterations N --power-batch-size N --hessian gauss_newton|exact
  --gauss-newton-jvp forward_mode|forward_difference|central_difference   J v of the
                         Gauss-Newton products (default forward_mode) --jvp-relative-step X (1e-5)
  --seed N --chunk-size N --chunks-per-shard N --elite-fraction X --tasks a,b,c
  --batch-tasks true|false    all tasks' s_val in one solve on shared minibatches (default true)
  --scoring-method exact|forward|central_difference   how Score_base is computed (default forward)
  --central-difference-step X step relative to the parameter scale (default 1e-4)
  --threads N            torch threads (default 1)
  --help                 this text; nothing is done
Each scored shard is appended to RESULTS.json.journal; a run killed while scoring, started again
with the same command, solves s_val again and scores only the shards the journal lacks (the
results are the same); the journal is deleted once RESULTS.json is written.
  --die-after-shards N   fault injection for tests: SIGKILL itself after scoring N shards
)";

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "ftncfm_influence: %s\n(--help lists the options)\n", message.c_str());
  std::exit(2);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

}  // namespace

int main(int argc, char** argv) {
  InfluenceJobParams params;
  std::string out_path;
  int threads = 1;
  int die_after_shards = 0;
  const auto& names = ftncfm::influence::influenceOptionNames();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) usageError("unexpected argument '" + arg + "'");
    if (i + 1 >= argc) usageError(arg + " needs a value");
    const std::string value = argv[++i];
    if (arg == "--data") {
      params.dataset_path = value;
    } else if (arg == "--model") {
      params.model_path = value;
    } else if (arg == "--out") {
      out_path = value;
    } else if (arg == "--threads" || arg == "--die-after-shards") {
      long long number = 0;
      try {
        number = ftncfm::parseInteger(value);
      } catch (const std::invalid_argument&) {
      }
      if (number <= 0 || number > 1 << 20) {
        usageError(arg + " must be a positive integer, got '" + value + "'");
      }
      (arg == "--threads" ? threads : die_after_shards) = static_cast<int>(number);
    } else {
      std::string name = arg.substr(2);
      std::replace(name.begin(), name.end(), '-', '_');
      if (std::find(names.begin(), names.end(), "lissa/" + name) != names.end()) {
        name = "lissa/" + name;
      }
      try {
        ftncfm::influence::setInfluenceOption(
            params, name, name == "tasks" ? splitList(value) : std::vector<std::string>{value});
      } catch (const std::invalid_argument& error) {
        const std::string what = error.what();
        usageError(what.rfind("unknown option", 0) == 0 ? "unknown option '" + arg + "'"
                                                        : arg + what.substr(what.find(':')));
      }
    }
  }
  if (out_path.empty()) usageError("--out is required");
  const std::string journal_path = ftncfm::influence::influenceJournalPath(out_path);
  try {
    params.validate();
    // Before the work, not after it (issue 15).
    ftncfm::requireInputFile("--data", params.dataset_path);
    ftncfm::requireInputFile("--model", params.model_path);
    ftncfm::requireWritableFile("--out", out_path);
    ftncfm::requireWritableFile("--out's journal", journal_path);
  } catch (const std::invalid_argument& error) {
    usageError(error.what());
  }
  ftncfm::reportFileSizeLimitAsError();

  try {
    ftncfm::models::setTorchThreads(threads);
    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    double s_val_seconds = 0.0;
    const ftncfm::ProgressSink progress = [&](const ftncfm::Progress& p) {
      const double elapsed = seconds();
      std::fprintf(stderr, "[influence] %s %llu/%llu  %.0f s", p.stage.c_str(),
                   static_cast<unsigned long long>(p.done),
                   static_cast<unsigned long long>(p.total), elapsed);
      if (p.stage == "scoring" && p.done > 0 && p.total > p.done) {
        const double per_sample = (elapsed - s_val_seconds) / static_cast<double>(p.done);
        std::fprintf(stderr, "  eta %.0f s", static_cast<double>(p.total - p.done) * per_sample);
      }
      std::fputc('\n', stderr);
    };
    const ftncfm::CancelToken never;
    ftncfm::influence::InfluenceScoringJob job(params, progress, never);
    s_val_seconds = seconds();
    ftncfm::influence::InfluenceJournal journal(journal_path, job, threads);
    if (journal.replacedOther()) {
      std::fprintf(stderr, "[influence] %s was written for other inputs or settings: replaced\n",
                   journal_path.c_str());
    }
    if (journal.restored() > 0) {
      std::fprintf(stderr, "[influence] resuming: %zu of %zu shards from %s\n", journal.restored(),
                   job.shards().size(), journal_path.c_str());
    }
    const ftncfm::ProgressSink scoring = [&](const ftncfm::Progress& p) {
      progress(p);
      if (die_after_shards > 0 && journal.appended() >= static_cast<size_t>(die_after_shards)) {
        std::raise(SIGKILL);
      }
    };
    job.scoreAllLocally("ftncfm_influence", never, scoring, &journal);
    const auto results = job.results(seconds());
    ftncfm::influence::writeInfluenceResults(results, out_path);
    journal.remove();
    std::printf(
        "ftncfm_influence: %zu samples of %zu tasks scored in %.1f s (s_val %.1f s), "
        "data set %s -> %s\n",
        results.records.size(), results.tasks.size(), results.seconds, s_val_seconds,
        results.dataset_id.c_str(), out_path.c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ftncfm_influence: %s\n", error.what());
    return 1;
  }
  return 0;
}
