// Stage 2 as a job, ROS-free and Torch-free in its interface (SPEC, "Stage 2"): load the data set,
// the guide model and a stage-1 result; for every elite make a counterexample (a rebuilt scene
// that contradicts the instruction, or, without a scene spec, a swapped instruction), score the
// original and its counterexamples against the task's validation gradient, refine the weights and
// return the records with score_i, score_contrast, delta, the template, refined_weight and p.
// The contrast_node runs it off the callback thread; ftncfm_contrast (the CLI) runs it directly.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_contrast/counterexample_template.h"
#include "ftncfm_contrast/counterexample_validation.h"
#include "ftncfm_contrast/refinement.h"
#include "ftncfm_core/progress.h"
#include "ftncfm_core/sample.h"
#include "ftncfm_influence/influence_results.h"

namespace ftncfm::contrast {

// Where the language-side counterexample (issue 11 item 4) is used.
enum class LanguageCounterexamples {
  kAuto,    // only for elites whose episode has no scene spec (real recordings)
  kAlways,  // for every elite, instead of the simulator
  kNever,   // elites without a scene stay unrefined
};
std::string toString(LanguageCounterexamples mode);                 // "auto", "always", "never"
LanguageCounterexamples languageModeFromString(const std::string& name);  // throws listing names

struct ContrastJobParams {
  std::string dataset_path;    // data set cache
  std::string model_path;      // guide checkpoint (stage 1's)
  std::string influence_path;  // stage-1 results file ("" when the records are given directly)
  // Where run()'s caller writes the refined records; run() keeps its resume journal beside it
  // (output_path + ".journal", contrast_journal.h; "" = no journal).
  std::string output_path;
  std::string lexicon_dir;     // the parser's data files ("" = defaultDataDir())
  RefinementParams refinement;
  std::vector<std::string> templates;  // scene templates to try in order ([] = the parse's order)
  uint32_t counterexamples_per_elite = 1;
  LanguageCounterexamples language = LanguageCounterexamples::kAuto;
  TemplateParams template_params;
  ValidationParams validation;
  uint64_t seed = 0;
  std::string render_backend = "auto";  // see sim::RenderOptions
  // The camera resolution the bags were recorded at (the recorder's, before ingest's resize):
  // counterexamples render at it and are resized to the sample's image size as ingest did.
  int render_width = 128;
  int render_height = 128;
  uint32_t chunk_size = 64;             // samples per batched gradient dot product
  int threads = 1;                      // torch threads (set when the job is built)

  int attempts = 3;                     // tries (variants, seeds) per template before the next

  // Throws std::invalid_argument naming the field (beta NaN or negative, gamma outside [0, 1],
  // zero counterexamples, an unknown template, a non-positive chunk size, ...): validateOptions()
  // and that the input files exist.
  void validate() const;
  void validateOptions() const;
};

// One elite's counterexamples and scores (also what RenderCounterexample shows).
struct EliteContrastOutcome {
  size_t record = 0;  // index into the results' records
  size_t sample = 0;  // index into the data set
  std::string kind;   // "scene", "language" or "none" (no valid counterexample)
  std::vector<std::string> templates;  // per counterexample
  std::string description;             // of the first counterexample, or why none was valid
  double score_i = 0.0;
  std::vector<double> score_contrast;  // per counterexample
};

// Per template: how often it was tried, applied, found valid and used, and for how many refined
// elites the original helped more than the counterexample. valid_fraction = valid / applicable.
struct TemplateStats {
  uint32_t attempted = 0;   // samples it was tried on
  uint32_t applicable = 0;  // ... of which it applied to (an edit was attempted)
  uint32_t valid = 0;       // ... of which an edit passed validation
  uint32_t used = 0;
  uint32_t original_more_helpful = 0;
};

struct ContrastStats {
  std::map<std::string, TemplateStats> per_template;  // scene templates and "language:<group>"
  uint32_t elites = 0;
  uint32_t scene = 0, language = 0, unrefined = 0;
  uint32_t original_more_helpful = 0;  // over refined elites: Score_i > Score_c
  uint32_t counterexamples = 0;
  uint32_t restored = 0;                // elites taken from the resume journal
  double rebuild_render_seconds = 0.0;  // rebuild, templates, validation and rendering
  double gradient_seconds = 0.0;        // g_test per task and every Score_i / Score_c
  double seconds = 0.0;                 // the whole run, loading excluded
};

// A counterexample rendered for inspection (the RenderCounterexample service).
struct CounterexampleView {
  Image original;  // the sample's V as ingested
  Image image;     // V' (the same image for a language counterexample)
  std::string template_used;
  std::string description;
  std::string instruction;  // V' 's instruction (the swapped one for a language counterexample)
  std::string parse_json;
  double action_difference = 0.0;
};

// Called with each elite's first counterexample as run() makes it (for the node's image topics).
using CounterexampleSink = std::function<void(const CounterexampleView&)>;

class ContrastJob {
 public:
  // Loads and checks the data set, the guide and the stage-1 records (the same data set id;
  // throws std::runtime_error naming the file and the problem). `records` replaces the
  // influence_path file when given (records from the ~influence_records topic). Without either,
  // only render() works.
  explicit ContrastJob(const ContrastJobParams& params,
                       const influence::InfluenceResults* records = nullptr);
  ~ContrastJob();
  ContrastJob(const ContrastJob&) = delete;
  ContrastJob& operator=(const ContrastJob&) = delete;

  // Counterexamples and scores for every elite, then the refinement. Progress: stage
  // "counterexamples" (done/total = elites, with ETA), then "refine". Checks `cancel` after every
  // elite (throws Cancelled; only the journal is written: the caller writes the result). Elites
  // in the journal of an earlier run with the same inputs and settings are not recomputed.
  influence::InfluenceResults run(const ProgressSink& progress, const CancelToken& cancel,
                                  const CounterexampleSink& on_counterexample = {});

  // Deletes the resume journal; call it once the refined records are written.
  void removeJournal();

  const ContrastStats& stats() const;
  const std::vector<EliteContrastOutcome>& outcomes() const;  // after run()
  const influence::InfluenceResults& stageOneRecords() const;

  // One counterexample of any sample (elite or not): `template_name` "" = the first valid one in
  // the parse's order; a language swap when the sample has no scene. Throws
  // std::invalid_argument with the reason (unknown sample, unparseable instruction, no valid
  // template).
  CounterexampleView render(const SampleId& id, const std::string& template_name, uint64_t seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// {"elites", "fraction_original_more_helpful", "per_template": {name: {"count",
// "fraction_original_more_helpful", "valid_fraction"}}} (docs/results/contrast_validation.json).
std::string validationJson(const ContrastStats& stats);

}  // namespace ftncfm::contrast
