// ftncfm_contrast: stage 2 on a stage-1 result, for scripts (the contrast_node runs the same job).
//   ftncfm_contrast --dataset-path CACHE --model-path GUIDE --influence FILE --output-path OUT
//                   [--beta 1.0] [--templates position,substitution] ...
// Exit 0 on success, 2 on bad arguments (before any work), 1 when the work fails.
#include <malloc.h>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftncfm_contrast/contrast_job.h"
#include "ftncfm_contrast/contrast_params.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_influence/influence_results.h"

namespace {

using ftncfm::contrast::ContrastJobParams;

const char* kUsage =
    R"(usage: ftncfm_contrast --dataset-path CACHE --model-path GUIDE --influence FILE
                       --output-path OUT [options]

Stage 2 of FT-NCFM (docs/counterexamples.md): for every elite of the stage-1 results FILE, a
counterexample (the sample's scene rebuilt from the data set, edited by a template so that it
contradicts the instruction, validated and rendered; or, for samples without a scene, the
instruction with one word group swapped), Score_i and Score_c against the task's validation
gradient, and the refined weights w = Score_base (1 + tanh(beta delta)). OUT is the stage-1 file
with score_i, score_contrast, delta, the template, refined_weight and sampling_probability filled
(written atomically; ftncfm_distill --weights OUT --weight-field refined_weight reads it).

options (the contrast_node parameters of the same name, config/contrast.yaml):
  --beta B                      tanh sharpness (default 1.0; 0 gives w = Score_base)
  --normalize-delta BOOL        divide by the RMS over the elites (default true)
  --gamma G                     uniform floor of the probabilities (default 0.05)
  --templates A,B,...           scene templates to try, in order (default: the parse's order):
                                substitution, scale, position, color, twin
  --counterexamples-per-elite N Score_c is the mean over N (default 1)
  --language-counterexamples M  auto (only without a scene; default), always, never
  --seed N                      placements and substitutes (default 0)
  --render-backend B            auto, egl, osmesa
  --scale-up F / --scale-down F size-scaling factors (defaults 2.5 / 0.4)
  --min-displacement M          position change: at least this far (m)
  --action-threshold V          expert oracle: minimum action difference (m/s, default 0.05)
  and every other parameter of config/contrast.yaml as --name-with-dashes VALUE
  (--attempts, --clearance, --placement-tries, --max-penetration, --settle-steps, ...)
An interrupted run resumes: OUT.journal keeps each elite as it is done, and a rerun with the same
inputs and counterexample settings computes only the rest (then deletes it).
  --chunk-size N                samples per batched gradient product
  --threads N                   torch threads (default 1)
  --validation-json FILE        also write {"elites", "fraction_original_more_helpful",
                                "per_template"} (docs/results/contrast_validation.json)
  --bench-json FILE             also write the timings {"counterexamples_per_second",
                                "rebuild_render_seconds", "gradient_seconds", "elites"}
  --help                        this text; nothing is done
)";

[[noreturn]] void usageError(const std::string& message) {
  std::cerr << "ftncfm_contrast: " << message << "\n(--help lists the options)\n";
  std::exit(2);
}

struct Command {
  ContrastJobParams params;
  std::string validation_json, bench_json;
};

Command parse(int argc, char** argv) {
  Command c;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) usageError("unexpected argument '" + arg + "'");
    if (i + 1 >= argc) usageError(arg + " needs a value");
    const std::string value = argv[++i];
    std::string name = arg.substr(2);
    for (char& ch : name) {
      if (ch == '-') ch = '_';
    }
    try {
      if (name == "influence") {
        c.params.influence_path = value;
      } else if (name == "validation_json") {
        c.validation_json = value;
      } else if (name == "bench_json") {
        c.bench_json = value;
      } else {
        ftncfm::contrast::setContrastOption(c.params, name, {value});
      }
    } catch (const std::exception& err) {
      usageError(arg + ": " + err.what());
    }
  }
  if (c.params.influence_path.empty()) usageError("--influence is required");
  if (c.params.output_path.empty()) usageError("--output-path is required");
  try {
    c.params.validate();
  } catch (const std::exception& err) {
    usageError(err.what());
  }
  return c;
}

// Whole or not at all, the previous file kept on a failure (a full disk, a file-size limit).
void writeText(const std::string& path, const std::string& text) {
  ftncfm::writeFileAtomically(path, text + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  const Command c = parse(argc, argv);
  // Many small tensors per elite: without a trim threshold glibc keeps returning pages to the OS.
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  try {
    ftncfm::contrast::ContrastJob job(c.params);
    ftncfm::CancelToken never;
    const auto progress = [](const ftncfm::Progress& p) {
      std::cerr << "\r" << p.stage << " " << p.done << "/" << p.total;
      if (p.eta_seconds >= 0)
        std::cerr << " eta " << std::fixed << std::setprecision(0) << p.eta_seconds << " s";
      std::cerr << "   " << std::flush;
    };
    const auto refined = job.run(progress, never);
    std::cerr << "\n";
    ftncfm::influence::writeInfluenceResults(refined, c.params.output_path);
    job.removeJournal();
    const auto& st = job.stats();
    std::cout << "elites " << st.elites << ": scene " << st.scene << ", language " << st.language
              << ", unrefined " << st.unrefined << "; original more helpful for "
              << refined.contrast.fraction_original_more_helpful << "; " << st.seconds
              << " s (rebuild/render " << st.rebuild_render_seconds << " s, gradients "
              << st.gradient_seconds << " s) -> " << c.params.output_path << "\n";
    if (!c.validation_json.empty())
      writeText(c.validation_json, ftncfm::contrast::validationJson(st));
    if (!c.bench_json.empty()) {
      const nlohmann::json bench = {
          {"elites", st.elites},
          {"counterexamples", st.counterexamples},
          {"counterexamples_per_second", st.seconds > 0 ? st.counterexamples / st.seconds : 0.0},
          {"rebuild_render_seconds", st.rebuild_render_seconds},
          {"gradient_seconds", st.gradient_seconds},
          {"seconds", st.seconds},
          {"threads", c.params.threads}};
      writeText(c.bench_json, bench.dump(2));
    }
  } catch (const std::exception& err) {
    std::cerr << "\nftncfm_contrast: " << err.what() << "\n";
    return 1;
  }
  return 0;
}
