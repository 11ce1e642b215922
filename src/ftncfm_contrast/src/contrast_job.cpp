#include "ftncfm_contrast/contrast_job.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <ATen/Parallel.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "ftncfm_contrast/contrast_journal.h"
#include "ftncfm_contrast/counterexample_generator.h"
#include "ftncfm_contrast/data_dir.h"
#include "ftncfm_contrast/instruction_parser.h"
#include "ftncfm_contrast/language_counterexample.h"
#include "ftncfm_contrast/parse_json.h"
#include "ftncfm_contrast/scene_rebuild.h"
#include "ftncfm_core/checksum.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_influence/influence_engine.h"
#include "ftncfm_sim/seeded_random.h"

namespace ftncfm::contrast {

std::string toString(LanguageCounterexamples mode) {
  switch (mode) {
    case LanguageCounterexamples::kAuto:
      return "auto";
    case LanguageCounterexamples::kAlways:
      return "always";
    case LanguageCounterexamples::kNever:
      return "never";
  }
  return "auto";
}

LanguageCounterexamples languageModeFromString(const std::string& name) {
  if (name == "auto") return LanguageCounterexamples::kAuto;
  if (name == "always") return LanguageCounterexamples::kAlways;
  if (name == "never") return LanguageCounterexamples::kNever;
  throw std::invalid_argument("unknown language_counterexamples '" + name +
                              "' (expected auto, always or never)");
}

void ContrastJobParams::validateOptions() const {
  if (!std::isfinite(refinement.beta) || refinement.beta < 0) {
    throw std::invalid_argument("beta must be a finite number >= 0 (got " +
                                std::to_string(refinement.beta) + ")");
  }
  if (!std::isfinite(refinement.gamma) || refinement.gamma < 0 || refinement.gamma > 1) {
    throw std::invalid_argument("gamma must lie in [0, 1] (got " +
                                std::to_string(refinement.gamma) + ")");
  }
  if (counterexamples_per_elite == 0) {
    throw std::invalid_argument("counterexamples_per_elite must be at least 1");
  }
  if (chunk_size == 0) throw std::invalid_argument("chunk_size must be positive");
  if (threads <= 0) throw std::invalid_argument("threads must be positive");
  if (attempts < 1) throw std::invalid_argument("attempts must be at least 1");
  const auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(name) + " must be a positive number");
    }
  };
  positive(template_params.scale_up, "scale_up");
  positive(template_params.scale_down, "scale_down");
  positive(validation.action_threshold, "action_threshold");
  if (template_params.placement_tries < 1) {
    throw std::invalid_argument("placement_tries must be at least 1");
  }
  if (render_width <= 0 || render_height <= 0) {
    throw std::invalid_argument("render_width and render_height must be positive");
  }
  for (const auto& name : templates) makeTemplate(name);  // throws listing the known names
}

void ContrastJobParams::validate() const {
  validateOptions();
  namespace fs = std::filesystem;
  const auto require = [](const std::string& path, const char* what) {
    if (path.empty()) throw std::invalid_argument(std::string(what) + " is not set");
    if (!fs::is_regular_file(path)) {
      throw std::invalid_argument(std::string(what) + " '" + path + "' does not exist");
    }
  };
  require(dataset_path, "dataset_path");
  require(model_path, "model_path");
  if (!influence_path.empty()) require(influence_path, "influence_path");
  if (!output_path.empty()) {
    // The nearest existing folder of the output must be writable (missing ones are created).
    fs::path dir = fs::absolute(output_path).parent_path();
    while (!dir.empty() && !fs::exists(dir) && dir != dir.parent_path()) dir = dir.parent_path();
    if (!fs::is_directory(dir) || ::access(dir.c_str(), W_OK) != 0) {
      throw std::invalid_argument("output_path '" + output_path + "' cannot be written (" +
                                  dir.string() + " is not a writable folder)");
    }
  }
}

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string episodeKey(const SampleId& id) {
  return id.bag + "/" + std::to_string(id.episode);
}

// A counterexample sample: the elite's L, S and A with another V (or another L).
struct MadeCounterexample {
  Sample sample;
  std::string template_name;
  std::string description;
  double action_difference = 0.0;
};

struct Made {
  std::string kind = "none";  // "scene", "language", "none"
  std::vector<MadeCounterexample> counterexamples;
  std::string reason;  // when none
  std::vector<TemplateAttempt> attempts;
};

}  // namespace

struct ContrastJob::Impl {
  Impl(const ContrastJobParams& p, const influence::InfluenceResults* given)
      : params(p),
        engine(p.dataset_path, p.model_path),
        parser(Lexicon::load(p.lexicon_dir.empty() ? defaultDataDir() : p.lexicon_dir)) {
    has_records = given || !p.influence_path.empty();
    if (given) records = *given;
    if (!given && !p.influence_path.empty()) {
      records = influence::readInfluenceResults(p.influence_path);
    }
    if (has_records && records.dataset_id != engine.datasetId()) {
      throw std::runtime_error("the stage-1 records are for data set " + records.dataset_id +
                               ", " + p.dataset_path + " is " + engine.datasetId());
    }
    const Dataset& data = engine.dataset();
    for (size_t i = 0; i < data.samples.size(); ++i) by_id[data.samples[i].id.str()] = i;
    // A record's sample is its id; the index is a shortcut the file carries and the message
    // (InfluenceRecord) does not, so an index that does not name the record's sample is resolved
    // by the id.
    for (auto& row : records.records) {
      if (row.sample_index < data.samples.size() && data.samples[row.sample_index].id == row.id) {
        continue;
      }
      const auto it = by_id.find(row.id.str());
      if (it == by_id.end()) {
        throw std::runtime_error("stage-1 record " + row.id.str() + " names no sample of " +
                                 p.dataset_path);
      }
      row.sample_index = static_cast<uint32_t>(it->second);
    }
  }

  const Dataset& data() const { return engine.dataset(); }

  const ParseResult& parseOf(const std::string& instruction) {
    auto it = parses.find(instruction);
    if (it == parses.end()) it = parses.emplace(instruction, parser.parse(instruction)).first;
    return it->second;
  }

  // Every instruction of the data set parsed once: the vocabulary of language swaps.
  const Vocabulary& vocabulary() {
    if (!vocabulary_) {
      std::vector<InstructionParse> ok;
      std::map<std::string, bool> seen;
      for (const auto& s : data().samples) {
        if (seen.emplace(s.obs.instruction, true).second) {
          const auto& parse = parseOf(s.obs.instruction);
          if (parse.ok()) ok.push_back(parse.value());
        }
      }
      vocabulary_ = collectVocabulary(ok);
    }
    return *vocabulary_;
  }

  SceneRenderer& renderer() {
    if (!renderer_) {
      sim::RenderOptions options;
      options.backend = params.render_backend;
      options.width = params.render_width;
      options.height = params.render_height;
      renderer_ = std::make_unique<SceneRenderer>(options);
    }
    return *renderer_;
  }

  bool hasScene(const Sample& s) const {
    return s.rebuildable && !s.scene_state.empty() &&
           data().scene_specs.count(episodeKey(s.id)) != 0;
  }

  // Scene templates when the sample has a scene (and language swaps are not forced), else the
  // language swap where allowed.
  Made make(size_t sample_index, const std::vector<std::string>& templates, size_t count,
            uint64_t seed) {
    const Sample& s = data().samples[sample_index];
    Made made;
    const auto& parse = parseOf(s.obs.instruction);
    if (!parse.ok()) {
      made.reason = "instruction '" + s.obs.instruction + "' does not parse: " +
                    parse.error().reason;
      return made;
    }
    const bool scene = hasScene(s) && params.language != LanguageCounterexamples::kAlways;
    if (scene) {
      const RebuiltScene rebuilt = rebuildScene(data(), sample_index);
      SceneRenderer& r = renderer();
      r.place(rebuilt.spec, rebuilt.joint_positions);  // the oracle's environment; no image needed
      GeneratorParams generator;
      generator.count = count;
      generator.attempts = params.attempts;
      generator.templates = params.template_params;
      generator.validation = params.validation;
      std::vector<TemplateAttempt> attempts;
      const auto generated = generateCounterexamples(
          r.env(), rebuilt.spec, rebuilt.joint_positions, s.action, parse.value(), parser.lexicon(),
          templates, generator, seed, &attempts);
      made.attempts = attempts;
      if (!generated.ok()) {
        made.reason = generated.error();
        return made;
      }
      made.kind = "scene";
      for (const auto& cx : generated.value()) {
        MadeCounterexample m;
        m.sample = s;
        m.sample.obs.image = r.render(cx.spec, rebuilt.joint_positions, s.obs.image.width,
                                      s.obs.image.height);
        m.template_name = cx.template_name;
        m.description = cx.description;
        m.action_difference = cx.validation.action_difference;
        made.counterexamples.push_back(std::move(m));
      }
      return made;
    }
    if (params.language == LanguageCounterexamples::kNever) {
      made.reason = "sample has no scene to rebuild and language counterexamples are off";
      return made;
    }
    const auto groups = swappableGroups(parse.value(), vocabulary());
    for (size_t k = 0; k < groups.size() && made.counterexamples.size() < count; ++k) {
      const auto swap = makeLanguageCounterexample(parse.value(), vocabulary(), groups[k], seed);
      if (!swap.ok()) continue;
      MadeCounterexample m;
      m.sample = s;
      m.sample.obs.instruction = swap.value().instruction;
      m.template_name = "language:" + toString(groups[k]);
      m.description = "'" + swap.value().original_words + "' -> '" +
                      swap.value().replacement_words + "'";
      made.counterexamples.push_back(std::move(m));
    }
    if (made.counterexamples.empty()) {
      made.reason = "no word group of '" + s.obs.instruction +
                    "' has another value in the data set's vocabulary";
      return made;
    }
    made.kind = "language";
    return made;
  }

  // One elite's counterexamples and scores, timed into the stats.
  JournalEntry computeEntry(uint32_t record,
                            const std::map<std::string, std::vector<size_t>>& validation,
                            const CounterexampleSink& on_counterexample) {
    const auto& row = records.records[record];
    const uint64_t seed = sim::SeededRandom(params.seed, "contrast/" + row.id.str()).next();
    auto t0 = Clock::now();
    Made made = make(row.sample_index, params.templates, params.counterexamples_per_elite, seed);
    stats.rebuild_render_seconds += secondsSince(t0);
    JournalEntry entry;
    entry.record = record;
    entry.kind = made.kind;
    entry.attempts = made.attempts;
    if (made.kind == "none") {
      entry.description = made.reason;
      return entry;
    }
    t0 = Clock::now();
    auto g = g_test.find(row.task);
    if (g == g_test.end()) {
      const auto v = validation.find(row.task);
      if (v == validation.end()) {
        throw std::runtime_error("task '" + row.task +
                                 "' has no validation samples: g_test needs them");
      }
      g = g_test.emplace(row.task, engine.meanGradient(v->second)).first;
    }
    entry.score_i = engine.score({row.sample_index}, g->second, 1).front();
    std::vector<Sample> samples;
    for (const auto& cx : made.counterexamples) {
      samples.push_back(cx.sample);
      entry.templates.push_back(cx.template_name);
    }
    entry.score_contrast = engine.scoreSamples(samples, g->second, params.chunk_size);
    entry.counterexamples = static_cast<uint32_t>(samples.size());
    stats.gradient_seconds += secondsSince(t0);
    entry.description = made.counterexamples.front().description;
    if (on_counterexample) on_counterexample(view(row.sample_index, made));
    return entry;
  }

  std::string journalPath() const {
    return params.output_path.empty() ? "" : params.output_path + ".journal";
  }

  // Everything an elite's outcome depends on (not the refinement settings).
  std::string journalKey() const {
    std::string records_text;
    for (const auto& r : records.records) {
      records_text += r.id.str() + " " + std::to_string(r.sample_index) + (r.elite ? " e\n" : "\n");
    }
    const auto& t = params.template_params;
    const auto& v = params.validation;
    const nlohmann::json key = {
        {"version", 1},
        {"dataset_id", engine.datasetId()},
        {"model", fileChecksum(params.model_path)},
        {"records", hex64(fnv1a64(records_text))},
        {"templates", params.templates},
        {"counterexamples_per_elite", params.counterexamples_per_elite},
        {"language", toString(params.language)},
        {"template_params",
         {t.scale_up, t.scale_down, t.min_displacement, t.clearance, t.placement_tries}},
        {"validation_params",
         {v.action_threshold, v.gripper_threshold, v.reproduce_tolerance,
          v.gripper_reproduce_tolerance, v.max_penetration, v.settle_steps}},
        {"attempts", params.attempts},
        {"seed", params.seed},
        {"render", {params.render_backend, params.render_width, params.render_height}},
        {"lexicon", params.lexicon_dir.empty() ? defaultDataDir() : params.lexicon_dir},
        {"chunk_size", params.chunk_size},
        {"threads", params.threads}};
    return key.dump();
  }

  CounterexampleView view(size_t sample_index, const Made& made) {
    const Sample& s = data().samples[sample_index];
    CounterexampleView view;
    view.original = s.obs.image;
    const auto& cx = made.counterexamples.front();
    view.image = cx.sample.obs.image;
    view.template_used = cx.template_name;
    view.description = cx.description;
    view.instruction = cx.sample.obs.instruction;
    view.parse_json = toJson(parseOf(s.obs.instruction).value()).dump();
    view.action_difference = cx.action_difference;
    return view;
  }

  ContrastJobParams params;
  influence::InfluenceEngine engine;
  InstructionParser parser;
  bool has_records = false;
  influence::InfluenceResults records;
  std::map<std::string, size_t> by_id;
  std::map<std::string, ParseResult> parses;
  std::optional<Vocabulary> vocabulary_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::map<std::string, std::vector<float>> g_test;  // per task
  ContrastStats stats;
  std::vector<EliteContrastOutcome> outcomes;
};

ContrastJob::ContrastJob(const ContrastJobParams& params,
                         const influence::InfluenceResults* records) {
  params.validateOptions();
  at::set_num_threads(params.threads);
  impl_ = std::make_unique<Impl>(params, records);
}

ContrastJob::~ContrastJob() = default;

const ContrastStats& ContrastJob::stats() const { return impl_->stats; }
const std::vector<EliteContrastOutcome>& ContrastJob::outcomes() const {
  return impl_->outcomes;
}
void ContrastJob::removeJournal() {
  const std::string path = impl_->journalPath();
  if (!path.empty()) std::filesystem::remove(path);
}

const influence::InfluenceResults& ContrastJob::stageOneRecords() const {
  return impl_->records;
}

influence::InfluenceResults ContrastJob::run(const ProgressSink& progress,
                                             const CancelToken& cancel,
                                             const CounterexampleSink& on_counterexample) {
  Impl& m = *impl_;
  if (!m.has_records) {
    throw std::invalid_argument("no stage-1 records: influence_path is not set and none were given");
  }
  // Past a file-size limit the journal's write fails naming it, instead of SIGXFSZ killing the
  // process without a word (the CLI and the node alike; training and stage 3 do the same).
  reportFileSizeLimitAsError();
  const auto start = Clock::now();
  const Dataset& data = m.data();
  m.stats = ContrastStats();
  m.outcomes.clear();
  influence::InfluenceResults out = m.records;

  // g_test per task: the mean loss gradient of that task's validation samples.
  std::map<std::string, std::vector<size_t>> validation;
  for (size_t i : data.validation_indices) validation[data.samples[i].task].push_back(i);

  std::vector<size_t> elites;
  for (size_t r = 0; r < out.records.size(); ++r) {
    if (out.records[r].elite) elites.push_back(r);
  }
  m.stats.elites = static_cast<uint32_t>(elites.size());

  EtaEstimator eta;
  eta.start();
  const auto report = [&](const std::string& stage, uint64_t done, uint64_t total) {
    if (!progress) return;
    Progress p;
    p.stage = stage;
    p.done = done;
    p.total = total;
    p.eta_seconds = eta.etaSeconds(done, total);
    progress(p);
  };
  report("counterexamples", 0, elites.size());

  ContrastJournal journal(m.journalPath(), m.journalKey());
  m.stats.restored = static_cast<uint32_t>(journal.restored());

  std::vector<EliteContrast> contrasts;
  for (size_t e = 0; e < elites.size(); ++e) {
    cancel.throwIfCancelled();
    auto& row = out.records[elites[e]];
    const uint32_t record = static_cast<uint32_t>(elites[e]);
    JournalEntry entry;
    if (const JournalEntry* done = journal.find(record)) {
      entry = *done;
    } else {
      entry = m.computeEntry(record, validation, on_counterexample);
      journal.append(entry);
    }
    for (const auto& a : entry.attempts) {
      auto& st = m.stats.per_template[a.template_name];
      ++st.attempted;
      if (a.applicable) ++st.applicable;
      if (a.valid) ++st.valid;
    }

    EliteContrastOutcome outcome;
    outcome.record = elites[e];
    outcome.sample = row.sample_index;
    outcome.kind = entry.kind;
    outcome.templates = entry.templates;
    outcome.description = entry.description;
    outcome.score_i = entry.score_i;
    outcome.score_contrast = entry.score_contrast;
    if (entry.kind == "none") {
      ++m.stats.unrefined;
      row.counterexample_template.clear();
      row.counterexample_description = entry.description;
    } else {
      (entry.kind == "scene" ? m.stats.scene : m.stats.language)++;
      m.stats.counterexamples += entry.counterexamples;
      const double mean_c =
          std::accumulate(entry.score_contrast.begin(), entry.score_contrast.end(), 0.0) /
          static_cast<double>(entry.score_contrast.size());
      const bool original_more = entry.score_i > mean_c;
      if (original_more) ++m.stats.original_more_helpful;
      for (const auto& name : entry.templates) {
        auto& st = m.stats.per_template[name];
        ++st.used;
        if (original_more) ++st.original_more_helpful;
        if (entry.kind == "language") ++st.attempted, ++st.applicable, ++st.valid;
      }
      row.score_i = entry.score_i;
      row.score_contrast = mean_c;
      row.counterexample_template = entry.templates.front();
      row.counterexample_description = entry.description;
      EliteContrast c;
      c.sample = elites[e];
      c.score_i = entry.score_i;
      c.score_contrast = entry.score_contrast;
      contrasts.push_back(std::move(c));
    }
    m.outcomes.push_back(std::move(outcome));
    report("counterexamples", e + 1, elites.size());
  }
  cancel.throwIfCancelled();

  // The refinement over all records: unrefined elites keep Score_base like non-elites.
  std::vector<double> base(out.records.size());
  std::vector<std::string> tasks(out.records.size());
  for (size_t r = 0; r < out.records.size(); ++r) {
    base[r] = out.records[r].base_score;
    tasks[r] = out.records[r].task;
  }
  const RefinedWeights refined = refineWeights(base, contrasts, m.params.refinement);
  const auto p = taskProbabilities(refined.weights, tasks, m.params.refinement.gamma);
  for (size_t r = 0; r < out.records.size(); ++r) {
    out.records[r].refined_weight = refined.weights[r];
    out.records[r].sampling_probability = p[r];
    out.records[r].delta = 0.0;
  }
  for (size_t k = 0; k < contrasts.size(); ++k) {
    out.records[contrasts[k].sample].delta = refined.delta[k];
  }
  report("refine", 1, 1);

  m.stats.seconds = secondsSince(start);
  auto& c = out.contrast;
  c.refined = true;
  c.beta = m.params.refinement.beta;
  c.normalize_delta = m.params.refinement.normalize_delta;
  c.sigma = refined.sigma;
  c.gamma = m.params.refinement.gamma;
  c.counterexamples_per_elite = m.params.counterexamples_per_elite;
  c.templates = m.params.templates;
  c.elites = m.stats.elites;
  c.scene_counterexamples = m.stats.scene;
  c.language_counterexamples = m.stats.language;
  c.unrefined_elites = m.stats.unrefined;
  const uint32_t refined_elites = m.stats.scene + m.stats.language;
  c.fraction_original_more_helpful =
      refined_elites ? static_cast<double>(m.stats.original_more_helpful) / refined_elites : 0.0;
  c.seed = m.params.seed;
  c.seconds = m.stats.seconds;
  return out;
}

CounterexampleView ContrastJob::render(const SampleId& id, const std::string& template_name,
                                       uint64_t seed) {
  Impl& m = *impl_;
  const auto it = m.by_id.find(id.str());
  if (it == m.by_id.end()) {
    throw std::invalid_argument("sample " + id.str() + " is not in the data set");
  }
  if (!template_name.empty()) makeTemplate(template_name);  // throws listing the names
  std::vector<std::string> templates;
  if (!template_name.empty()) templates.push_back(template_name);
  Made made = m.make(it->second, templates, 1, seed);
  if (made.kind == "none") throw std::invalid_argument("sample " + id.str() + ": " + made.reason);
  return m.view(it->second, made);
}

std::string validationJson(const ContrastStats& stats) {
  nlohmann::json per_template = nlohmann::json::object();
  for (const auto& [name, st] : stats.per_template) {
    per_template[name] = {
        {"count", st.used},
        {"attempted", st.attempted},
        {"applicable", st.applicable},
        {"fraction_original_more_helpful",
         st.used ? static_cast<double>(st.original_more_helpful) / st.used : 0.0},
        {"valid_fraction", st.applicable ? static_cast<double>(st.valid) / st.applicable : 0.0}};
  }
  const uint32_t refined = stats.scene + stats.language;
  nlohmann::json doc = {
      {"elites", stats.elites},
      {"refined_elites", refined},
      {"scene_counterexamples", stats.scene},
      {"language_counterexamples", stats.language},
      {"unrefined_elites", stats.unrefined},
      {"fraction_original_more_helpful",
       refined ? static_cast<double>(stats.original_more_helpful) / refined : 0.0},
      {"per_template", per_template}};
  return doc.dump(2);
}

}  // namespace ftncfm::contrast
