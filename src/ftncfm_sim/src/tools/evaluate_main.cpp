// ftncfm_evaluate: closed-loop evaluation of a policy on the simulated benchmark (options: kUsage).
// Checkpoint policies get the camera frames as rendered: the model resizes them to its input with
//   the resize ingest made the training images with (ftncfm_core image_resize.h).
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/help_request.h"
#include "ftncfm_models/torch_policy.h"
#include "ftncfm_sim/control_policies.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/random_policy.h"

using namespace ftncfm;
using namespace ftncfm::sim;
using namespace ftncfm::models;

namespace {

constexpr char kUsage[] = R"(usage: ftncfm_evaluate --policy expert --policy random [--episodes 100]
    [--tasks a,b] [--results-jsonl FILE (resume)] [--report-json FILE] [--summary-json
    docs/results/sim_experts.json]
    [--width 128 --height 128 --backend auto|egl|osmesa|none] [--verbose]
    [--trace-csv FILE (per-step gripper, key object, policy and expert actions)]
    [--max-steps N (every episode ends after at most N steps; default: the task's cap)]
Policies: expert | random | checkpoint:PATH (a trained PolicyModel, TorchPolicy) |
  mean_action_trajectory:CACHE (replays the per-task mean action at each step over the training
  split of a data set cache; observation ignored).
Controls: --control shuffled_instruction|blank_image wraps every policy (control_policies.h);
  --control-seed N (default 0) is mixed into the per-episode draw of the other instruction.
--name LABEL names the (single) policy in the JSONL and summaries (default: the spec, plus
  "+CONTROL"); --threads N sets torch's threads for checkpoint policies (default 1).
--help: this text; nothing is done.
)";

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// What made an episode, for the resume check: the checksum of the checkpoint (or of the data set
// of a mean action trajectory), with the control, so a retrained seed never inherits episodes.
std::string policyId(const std::string& policy, const std::string& control) {
  std::string id = policy;
  for (const std::string prefix : {"checkpoint:", "mean_action_trajectory:"}) {
    if (startsWith(policy, prefix)) {
      id = prefix + ftncfm::fileChecksum(policy.substr(prefix.size()));
    }
  }
  return control.empty() ? id : id + "+" + control;
}

PolicyFactory baseFactory(const std::string& policy, int threads) {
  if (policy == "expert")
    return [](const SimEnv& env, uint64_t) { return std::make_unique<ExpertPolicy>(&env); };
  if (policy == "random")
    return [](const SimEnv&, uint64_t seed) { return std::make_unique<RandomPolicy>(seed); };
  const std::string checkpoint = "checkpoint:", mean_action = "mean_action_trajectory:";
  if (startsWith(policy, checkpoint)) {
    // Loaded once; each episode gets its own copy (TorchPolicy owns its model).
    auto model = std::make_shared<PolicyModel>(PolicyModel::load(policy.substr(checkpoint.size())));
    setTorchThreads(threads);
    return [model, policy](const SimEnv&, uint64_t) -> std::unique_ptr<Policy> {
      return std::make_unique<TorchPolicy>(model->clone(), policy);
    };
  }
  if (startsWith(policy, mean_action)) {
    const std::string cache = policy.substr(mean_action.size());
    const Dataset data = loadDatasetCache(cache);
    auto trajectories = std::make_shared<std::map<std::string, ActionTrajectory>>(
        meanActionTrajectories(data, data.train_indices));
    return [trajectories, cache](const SimEnv& env, uint64_t) -> std::unique_ptr<Policy> {
      const auto found = trajectories->find(env.spec().task);
      if (found == trajectories->end())
        throw std::invalid_argument(cache + ": no training episodes of task " + env.spec().task);
      return std::make_unique<MeanActionTrajectoryPolicy>(found->second);
    };
  }
  throw std::invalid_argument(
      "--policy must be expert, random, checkpoint:PATH or mean_action_trajectory:CACHE (got '" +
      policy + "')");
}

PolicyFactory factoryFor(const std::string& policy, const std::string& control,
                         uint64_t control_seed, int threads) {
  PolicyFactory base = baseFactory(policy, threads);
  if (control.empty()) return base;
  if (control == "shuffled_instruction")
    return [base, control_seed](const SimEnv& env, uint64_t seed) -> std::unique_ptr<Policy> {
      return std::make_unique<ShuffledInstructionPolicy>(
          base(env, seed), otherTaskInstruction(env.spec().task, seed ^ control_seed));
    };
  if (control == "blank_image")
    return [base](const SimEnv& env, uint64_t seed) -> std::unique_ptr<Policy> {
      return std::make_unique<BlankImagePolicy>(base(env, seed));
    };
  throw std::invalid_argument("--control must be shuffled_instruction or blank_image (got '" +
                              control + "')");
}

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Merges this run's success rates into {"tasks": {task: {policy: rate}}, "mean": {policy: rate}}.
void writeSummary(const std::string& path, const std::vector<EvaluationReport>& reports,
                  const EvaluationOptions& options) {
  nlohmann::json j = nlohmann::json::object();
  {
    std::ifstream in(path);
    if (in) {
      try {
        in >> j;
      } catch (const nlohmann::json::exception&) {
        j = nlohmann::json::object();
      }
    }
  }
  for (const auto& r : reports) {
    for (const auto& kv : r.tasks) j["tasks"][kv.first][r.policy] = kv.second.success_rate;
    j["mean"][r.policy] = r.mean_success_rate;
    j["mean_steps"][r.policy] = [&] {
      nlohmann::json m;
      for (const auto& kv : r.tasks) m[kv.first] = kv.second.mean_steps;
      return m;
    }();
    j["wall_s"][r.policy] = r.total_wall_s;
  }
  j["episodes_per_task"] = options.episodes_per_task;
  j["seed_base"] = options.seed_base;
  j["resolution"] = {options.render.width, options.render.height};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << j.dump(2) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  try {
    std::vector<std::string> policies;
    EvaluationOptions options;
    std::string report_json, summary_json, control, name;
    uint64_t control_seed = 0;
    int threads = 1;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--policy")
        policies.push_back(value());
      else if (a == "--episodes")
        options.episodes_per_task = std::stoi(value());
      else if (a == "--tasks")
        options.tasks = splitComma(value());
      else if (a == "--seed-base")
        options.seed_base = std::stoull(value());
      else if (a == "--results-jsonl")
        options.results_jsonl = value();
      else if (a == "--report-json")
        report_json = value();
      else if (a == "--summary-json")
        summary_json = value();
      else if (a == "--width")
        options.render.width = std::stoi(value());
      else if (a == "--height")
        options.render.height = std::stoi(value());
      else if (a == "--backend")
        options.render.backend = value();
      else if (a == "--control")
        control = value();
      else if (a == "--control-seed")
        control_seed = std::stoull(value());
      else if (a == "--name")
        name = value();
      else if (a == "--threads")
        threads = std::stoi(value());
      else if (a == "--verbose")
        options.verbose = true;
      else if (a == "--trace-csv")
        options.trace_csv = value();
      else if (a == "--max-steps")
        options.max_steps = std::stoi(value());
      else
        throw std::invalid_argument("unknown option '" + a +
                                    "' (see --help)");
    }
    if (policies.empty()) throw std::invalid_argument("give at least one --policy");
    if (!name.empty() && policies.size() != 1)
      throw std::invalid_argument("--name labels a single --policy");
    if (options.seed_base < kDemoSeedLimit)
      throw std::invalid_argument("--seed-base below the demonstration seed limit");
    std::vector<EvaluationReport> reports;
    nlohmann::json all = nlohmann::json::array();
    for (const auto& p : policies) {
      const std::string label = !name.empty() ? name : (control.empty() ? p : p + "+" + control);
      options.policy_id = policyId(p, control);
      reports.push_back(evaluate(label, factoryFor(p, control, control_seed, threads), options));
      std::cout << reports.back().table() << std::endl;
      all.push_back(nlohmann::json::parse(reports.back().toJson()));
    }
    if (!report_json.empty()) {
      std::ofstream out(report_json);
      out << all.dump(2) << "\n";
    }
    if (!summary_json.empty()) writeSummary(summary_json, reports, options);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ftncfm_evaluate: " << e.what() << std::endl;
    return 2;
  }
}
