// ftncfm_evaluate: closed-loop evaluation of a policy on the simulated benchmark.
//   ftncfm_evaluate --policy expert --policy random [--episodes 100] [--tasks a,b]
//     [--results-jsonl FILE (resume)] [--report-json FILE] [--summary-json
//     docs/results/sim_experts.json]
//     [--width 128 --height 128 --backend auto|egl|osmesa|none] [--verbose]
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ftncfm_contrast/evaluation.h"
#include "ftncfm_contrast/expert_policy.h"
#include "ftncfm_contrast/random_policy.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

PolicyFactory factoryFor(const std::string& policy) {
  if (policy == "expert")
    return [](const SimEnv& env, uint64_t) { return std::make_unique<ExpertPolicy>(&env); };
  if (policy == "random")
    return [](const SimEnv&, uint64_t seed) { return std::make_unique<RandomPolicy>(seed); };
  throw std::invalid_argument("--policy must be expert or random (got '" + policy + "')");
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
  try {
    std::vector<std::string> policies;
    EvaluationOptions options;
    std::string report_json, summary_json;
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
      else if (a == "--verbose")
        options.verbose = true;
      else
        throw std::invalid_argument("unknown option '" + a +
                                    "' (see the header of evaluate_main.cpp)");
    }
    if (policies.empty()) throw std::invalid_argument("give at least one --policy expert|random");
    if (options.seed_base < kDemoSeedLimit)
      throw std::invalid_argument("--seed-base below the demonstration seed limit");
    std::vector<EvaluationReport> reports;
    nlohmann::json all = nlohmann::json::array();
    for (const auto& p : policies) {
      reports.push_back(evaluate(p, factoryFor(p), options));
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
