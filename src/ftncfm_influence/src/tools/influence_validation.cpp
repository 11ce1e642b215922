// influence_validation: checks LiSSA and Score_base against exact references on small models, and
// the default LiSSA (J = 50) against conjugate gradient and across seeds on the default guide model
// (the policy with ModelConfig defaults, trained for the guide budget on the demo set, through the
// policy adapter). Writes docs/results/influence_validation.json. Usage (repository root): kUsage.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/help_request.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_influence/influence_validation.h"
#include "ftncfm_influence/policy_problem.h"
#include "ftncfm_models/guide_model.h"

namespace fi = ftncfm::influence;
using json = nlohmann::ordered_json;

namespace {

constexpr char kUsage[] =
    R"(usage: influence_validation [--out docs/results/influence_validation.json]
    [--dataset data/demo.ftds] [--guide CKPT | --save-guide CKPT]
    [--full-data docs/results/full_data.json | --standard-steps N] [--task NAME]
    [--hessian-samples N] [--scored-samples N] [--threads 2] [--seed 0] [--guide-seed 42]
    [--no-repeats4] [--gauss-newton-jvp forward_mode|forward_difference|central_difference]
    [--all-tasks] [--help (this text; nothing is done)]
)";

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string first;
  return in >> first ? first : "unknown";
}

// A seeded subset of `from` (kept in data set order); all of it when n is 0 or not smaller.
std::vector<int64_t> subsample(std::vector<int64_t> from, int64_t n, uint64_t seed) {
  if (n <= 0 || n >= static_cast<int64_t>(from.size())) return from;
  std::mt19937_64 rng(seed);
  std::shuffle(from.begin(), from.end(), rng);
  from.resize(static_cast<size_t>(n));
  std::sort(from.begin(), from.end());
  return from;
}

std::vector<int64_t> ofTask(const ftncfm::Dataset& data, const std::vector<size_t>& indices,
                            const std::string& task) {
  std::vector<int64_t> out;
  for (size_t i : indices) {
    if (data.samples[i].task == task) out.push_back(static_cast<int64_t>(i));
  }
  return out;
}

struct Options {
  std::string out = "docs/results/influence_validation.json";
  std::string dataset = "data/demo.ftds";
  std::string guide, save_guide;
  std::string full_data = "docs/results/full_data.json";
  int64_t standard_steps = 0;
  std::string task;
  int64_t hessian_samples = 0;  // 0: every training sample
  int64_t scored_samples = 0;   // 0: every training sample of the task
  int threads = 2;
  uint64_t seed = 0;
  uint64_t guide_seed = ftncfm::models::GuideTrainingSettings{}.seed;  // a guide trained here
  bool repeats4 = true;
  bool all_tasks = false;  // --all-tasks: seed agreement on every task, not only the CG task
  // How LiSSA's Gauss-Newton products take J v (the CG reference always uses forward mode).
  fi::GaussNewtonJvp gauss_newton_jvp = fi::GaussNewtonJvp::kForwardMode;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-repeats4") {
      o.repeats4 = false;
      continue;
    }
    if (arg == "--all-tasks") {
      o.all_tasks = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
    const std::string v = argv[++i];
    if (arg == "--out")
      o.out = v;
    else if (arg == "--dataset")
      o.dataset = v;
    else if (arg == "--guide")
      o.guide = v;
    else if (arg == "--save-guide")
      o.save_guide = v;
    else if (arg == "--full-data")
      o.full_data = v;
    else if (arg == "--standard-steps")
      o.standard_steps = std::stoll(v);
    else if (arg == "--task")
      o.task = v;
    else if (arg == "--hessian-samples")
      o.hessian_samples = std::stoll(v);
    else if (arg == "--scored-samples")
      o.scored_samples = std::stoll(v);
    else if (arg == "--threads")
      o.threads = std::stoi(v);
    else if (arg == "--seed")
      o.seed = std::stoull(v);
    else if (arg == "--gauss-newton-jvp")
      o.gauss_newton_jvp = fi::gaussNewtonJvpFromName(v);
    else if (arg == "--guide-seed")
      o.guide_seed = std::stoull(v);
    else
      throw std::invalid_argument("unknown argument " + arg);
  }
  if (o.threads < 1) throw std::invalid_argument("--threads must be >= 1");
  return o;
}

json agreementJson(const fi::LissaAgreement& a) {
  return {{"repeats", a.repeats},
          {"j50_cosine_cg", a.j50_cosine_cg},
          {"seed_spearman", a.seed_spearman},
          {"lissa_seconds", a.lissa_seconds},
          {"scoring_seconds", a.scoring_seconds}};
}

}  // namespace

int main(int argc, char** argv) {
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  try {
    const auto started = std::chrono::steady_clock::now();
    const Options o = parse(argc, argv);
    ftncfm::models::setTorchThreads(o.threads);
    ftncfm::tuneMallocForTorch();  // docs/models.md: 2-2.5x faster torch steps on these VMs
    auto say = [&](const std::string& line) {
      std::cout << "[influence_validation " << static_cast<int>(secondsSince(started)) << " s] "
                << line << std::endl;
    };

    // 1. Exact references on models small enough to form H.
    const auto small = fi::runSmallModelChecks(o.seed);
    say("small models: lissa_cosine_exact " + std::to_string(small.lissa_cosine_exact) +
        ", exact-Hessian option " + std::to_string(small.lissa_cosine_exact_hessian) +
        ", score_pearson_exact " + std::to_string(small.score_pearson_exact) + ", loo_spearman " +
        std::to_string(small.loo_spearman));

    // 2. The default guide model on the default data set.
    ftncfm::DatasetCacheInfo info;
    const ftncfm::Dataset data = ftncfm::loadDatasetCache(o.dataset, &info);
    json guide_json;
    ftncfm::models::PolicyModel model = [&]() {
      if (!o.guide.empty()) {
        guide_json = {{"checkpoint", o.guide}, {"trained_here", false}};
        return ftncfm::models::PolicyModel::load(o.guide);
      }
      ftncfm::models::GuideTrainingSettings settings;
      settings.standard_steps = o.standard_steps > 0
                                    ? o.standard_steps
                                    : ftncfm::models::standardStepsFromBaseline(o.full_data);
      settings.threads = o.threads;
      settings.seed = o.guide_seed;
      say("training the guide model: " + std::to_string(settings.steps()) + " steps (" +
          std::to_string(settings.fraction) + " x " + std::to_string(settings.standard_steps) +
          ")");
      auto guide = ftncfm::models::trainGuideModel(data, settings);
      if (!o.save_guide.empty()) guide.model.save(o.save_guide);
      guide_json = {{"trained_here", true},
                    {"standard_steps", settings.standard_steps},
                    {"standard_steps_from", o.standard_steps > 0 ? std::string("--standard-steps")
                                                                 : o.full_data + " train_steps"},
                    {"fraction", settings.fraction},
                    {"steps", guide.steps},
                    {"learning_rate", settings.learning_rate},
                    {"batch_size", settings.batch_size},
                    {"optimizer", "AdamW, weight decay 1e-2"},
                    {"seed", settings.seed},
                    {"training_seconds", guide.training_seconds},
                    {"final_val_loss", guide.final_val_loss}};
      if (!o.save_guide.empty()) guide_json["checkpoint"] = o.save_guide;
      say("guide trained in " + std::to_string(guide.training_seconds) + " s, validation loss " +
          std::to_string(guide.final_val_loss));
      return std::move(guide.model);
    }();
    const auto& config = model.config();
    guide_json["parameters"] = model.parameterCount();
    guide_json["image_encoder"] = config.image_encoder;
    guide_json["architecture"] = "PolicyNet (ftncfm_core), ModelConfig defaults";
    guide_json["dataset"] = o.dataset;
    guide_json["dataset_id"] = info.id;
    guide_json["samples"] = data.samples.size();
    guide_json["train_samples"] = data.train_indices.size();
    guide_json["validation_samples"] = data.validation_indices.size();

    std::set<std::string> tasks;
    for (size_t i : data.validation_indices) tasks.insert(data.samples[i].task);
    if (tasks.empty()) throw std::runtime_error(o.dataset + " has no validation samples");
    const std::string task = o.task.empty() ? *tasks.begin() : o.task;
    const auto validation = ofTask(data, data.validation_indices, task);
    if (validation.empty()) {
      throw std::runtime_error("task '" + task + "' has no validation samples in " + o.dataset);
    }
    const std::vector<int64_t> all_train(data.train_indices.begin(), data.train_indices.end());
    const auto hessian_set = subsample(all_train, o.hessian_samples, o.seed + 101);
    const auto scored =
        subsample(ofTask(data, data.train_indices, task), o.scored_samples, o.seed + 202);

    auto problem = ftncfm::influence::makePolicyProblem(model, data);
    fi::ModelCheckOptions checks_options;
    checks_options.lissa.seed = o.seed;  // otherwise the defaults: J = 50, d = 0.01, B = 32, R = 1
    checks_options.lissa.gauss_newton_jvp = o.gauss_newton_jvp;
    checks_options.second_seed = o.seed + 1;
    checks_options.cg_tolerance = 1e-4;
    if (o.repeats4) checks_options.extra_repeats = {4};
    say("guide model checks on task " + task + ": " + std::to_string(validation.size()) +
        " validation samples, Hessian on " + std::to_string(hessian_set.size()) +
        " training samples, " + std::to_string(scored.size()) + " scored");
    const auto checks =
        fi::runModelChecks(problem, hessian_set, validation, scored, checks_options, say);

    // The seed agreement on the other tasks too (no CG: each costs two LiSSA runs and scoring).
    json per_task = json::object();
    double worst_task = checks.defaults.seed_spearman;
    per_task[task] = checks.defaults.seed_spearman;
    if (o.all_tasks) {
      for (const auto& other : tasks) {
        if (other == task) continue;
        const auto a = fi::lissaSeedAgreement(
            problem, hessian_set, ofTask(data, data.validation_indices, other),
            subsample(ofTask(data, data.train_indices, other), o.scored_samples, o.seed + 202),
            checks_options);
        per_task[other] = a.seed_spearman;
        worst_task = std::min(worst_task, a.seed_spearman);
        say("task " + other + ": seed_spearman " + std::to_string(a.seed_spearman));
      }
    }

    const fi::LissaParams& lissa = checks_options.lissa;
    const json guide_lissa = {
        {"model", "guide PolicyNet, see guide_model"},
        {"parameters", checks.parameters},
        {"task", task},
        {"validation_samples", checks.validation_samples},
        {"hessian_samples", checks.train_samples},
        {"hessian_samples_of", all_train.size()},
        {"scored_samples", checks.scored_samples},
        {"hessian", "gauss_newton"},
        {"gauss_newton_jvp", fi::gaussNewtonJvpName(lissa.gauss_newton_jvp)},
        {"depth", lissa.depth},
        {"damping", checks.damping},
        {"minibatch", lissa.minibatch_size},
        {"repeats", lissa.repeats},
        {"scale", checks.scale},
        {"scale_rule", "auto: 1.5 x lambda_max (20 power iterations on 256 samples)"},
        {"lambda_max", checks.lambda_max},
        {"effective_damping", checks.effective_damping},
        {"lissa_final_residual", checks.lissa_final_residual},
        {"lissa_seconds", checks.defaults.lissa_seconds},
        {"scoring_seconds", checks.defaults.scoring_seconds}};
    json j50 = guide_lissa;
    j50["reference"] =
        "conjugate gradient on (H + d s I) x = g_val, full-batch H on the Hessian samples";
    j50["cg_iterations"] = checks.cg_iterations;
    j50["cg_relative_residual"] = checks.cg_relative_residual;
    j50["cg_tolerance"] = checks_options.cg_tolerance;
    j50["cg_seconds"] = checks.cg_seconds;
    json seeds = guide_lissa;
    seeds["seeds"] = {lissa.seed, checks_options.second_seed};
    seeds["compared"] =
        "Score_base of the scored samples (Spearman); each seed draws its own minibatches and "
        "power-iteration probe";
    if (o.all_tasks) {
      seeds["per_task"] =
          "seed_spearman_per_task: the same on every task (its own validation samples, its own "
          "training samples scored); seed_spearman_min_over_tasks is the worst";
    }

    const json small_exact = {
        {"models", "tanh MLP (" + std::to_string(small.mlp_parameters) + " params, " +
                       std::to_string(small.mlp_train_samples) + " train) and conv+MLP (" +
                       std::to_string(small.conv_parameters) + " params, " +
                       std::to_string(small.conv_train_samples) +
                       " train), 300 Adam steps; the worse of the two"},
        {"reference", "explicit solve of (H + d s I) x = g_val"},
        {"hessian", "gauss_newton"},
        {"depth", fi::kExactCheckDepth},
        {"minibatch", "full batch"},
        {"damping", 0.01},
        {"scale", "auto"},
        {"repeats", 1},
        {"seconds", small.exact_seconds}};
    json small_pearson = small_exact;
    small_pearson["reference"] = "explicit per-sample gradients times the explicit solve";
    small_pearson["depth"] = fi::kPearsonCheckDepth;
    small_pearson["minibatch"] = 32;
    small_pearson["repeats"] = fi::kPearsonCheckRepeats;
    small_pearson["seconds"] = small.pearson_seconds;
    const json loo = {
        {"models", "ridge regression (" + std::to_string(small.ridge_parameters) + " params, " +
                       std::to_string(small.ridge_train_samples) + " train, l2 0.05)"},
        {"reference", "change of validation loss under exact leave-one-out refits (Spearman)"},
        {"hessian", "gauss_newton (= exact for ridge)"},
        {"depth", fi::kLooCheckDepth},
        {"minibatch", "full batch"},
        {"damping", fi::kLooCheckDamping},
        {"scale", "auto"},
        {"repeats", 1},
        {"seconds", small.loo_seconds}};

    json out;
    out["lissa_cosine_exact"] = small.lissa_cosine_exact;
    out["lissa_cosine_exact_hessian_option"] = small.lissa_cosine_exact_hessian;
    out["score_pearson_exact"] = small.score_pearson_exact;
    out["loo_spearman"] = small.loo_spearman;
    out["j50_cosine_cg"] = checks.defaults.j50_cosine_cg;
    out["seed_spearman"] = checks.defaults.seed_spearman;
    if (o.all_tasks) {
      out["seed_spearman_min_over_tasks"] = worst_task;
      out["seed_spearman_per_task"] = per_task;
    }
    for (const auto& extra : checks.extra) {
      const std::string suffix = "_repeats" + std::to_string(extra.repeats);
      out["j50_cosine_cg" + suffix] = extra.j50_cosine_cg;
      out["seed_spearman" + suffix] = extra.seed_spearman;
    }
    json exact_hessian = small_exact;
    exact_hessian["hessian"] = "exact (indefinite; damping raised to 1.5 x |lambda_min|)";
    out["provenance"] = {{"lissa_cosine_exact", small_exact},
                         {"lissa_cosine_exact_hessian_option", exact_hessian},
                         {"score_pearson_exact", small_pearson},
                         {"loo_spearman", loo},
                         {"j50_cosine_cg", j50},
                         {"seed_spearman", seeds}};
    for (const auto& extra : checks.extra) {
      json e = guide_lissa;
      e.update(agreementJson(extra));
      e["note"] = "scale and damping fixed to the R=1 run's, so CG's system is the same";
      out["provenance"]["repeats" + std::to_string(extra.repeats)] = e;
    }
    out["guide_model"] = guide_json;
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    const char* omp = std::getenv("OMP_WAIT_POLICY");
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    out["run"] = {{"command", command},
                  {"threads", o.threads},
                  {"seed", o.seed},
                  {"OMP_WAIT_POLICY", omp ? omp : "unset"},
                  {"GLIBC_TUNABLES", tunables ? tunables : "unset (tuned in-process)"},
                  {"load_average_at_end", loadAverage()},
                  {"seconds", secondsSince(started)}};
    out["notes"] =
        "The four exact keys need H formed explicitly, so they stay on small models (see "
        "provenance). j50_cosine_cg and seed_spearman are on the default guide model through the "
        "policy adapter (makePolicyProblem): one task's s_val (g_val over that task's validation "
        "samples, H over the training samples of every task, as InfluenceEngine::solveTask), "
        "Gauss-Newton Hessian, LiSSA defaults; Score_base compared over that task's training "
        "samples. Subsets, where hessian_samples < hessian_samples_of or scored_samples is below "
        "the task's training samples, are seeded draws made to keep the run short on 2 cores.";
    std::ofstream file(o.out);
    if (!file) throw std::runtime_error("cannot write '" + o.out + "'");
    file << out.dump(2) << "\n";
    if (!file) throw std::runtime_error("writing '" + o.out + "' failed");
    say("j50_cosine_cg " + std::to_string(checks.defaults.j50_cosine_cg) + ", seed_spearman " +
        std::to_string(checks.defaults.seed_spearman) + "; wrote " + o.out);
  } catch (const std::exception& e) {
    std::cerr << "influence_validation: " << e.what() << "\n(--help lists the options)\n";
    return 1;
  }
  return 0;
}
