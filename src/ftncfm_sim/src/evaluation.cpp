#include "ftncfm_sim/evaluation.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ftncfm_sim/episode_run.h"
#include "ftncfm_sim/step_trace.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

using nlohmann::json;

std::string EpisodeResult::toJsonLine() const {
  json j{{"policy", policy},   {"task", task},   {"seed", seed},
         {"success", success}, {"steps", steps}, {"wall_s", wall_s}};
  if (!policy_id.empty()) j["policy_id"] = policy_id;
  return j.dump();
}

EpisodeResult EpisodeResult::fromJsonLine(const std::string& line) {
  try {
    const json j = json::parse(line);
    EpisodeResult r;
    r.policy = j.at("policy").get<std::string>();
    r.task = j.at("task").get<std::string>();
    r.seed = j.at("seed").get<uint64_t>();
    r.success = j.at("success").get<bool>();
    r.steps = j.at("steps").get<int>();
    r.wall_s = j.at("wall_s").get<double>();
    r.policy_id = j.value("policy_id", std::string());
    return r;
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("bad episode result line: ") + e.what());
  }
}

EpisodeResult runEpisode(SimEnv& env, Policy& policy, const StepCallback& on_step,
                         int max_steps) {
  const auto start = std::chrono::steady_clock::now();
  EpisodeRun run(env, max_steps);
  policy.reset(env.spec().instruction);
  EpisodeResult r;
  r.policy = policy.name();
  r.task = env.spec().task;
  r.seed = env.spec().seed;
  while (!run.done()) {
    const Observation obs = run.observe();
    const std::vector<float> action = policy.act(obs);
    if (on_step) on_step(run.steps(), obs, action);
    run.apply(action);
  }
  r.steps = run.steps();
  r.success = run.success();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

EvaluationReport evaluate(const std::string& policy_name, const PolicyFactory& factory,
                          const EvaluationOptions& options) {
  const std::vector<std::string> tasks = options.tasks.empty() ? taskNames() : options.tasks;
  for (const auto& t : tasks) findTask(t);  // fail early on a typo
  std::map<std::pair<std::string, uint64_t>, EpisodeResult> done;
  int unidentified = 0;
  if (!options.results_jsonl.empty()) {
    std::ifstream in(options.results_jsonl);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      EpisodeResult r;
      try {
        r = EpisodeResult::fromJsonLine(line);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(options.results_jsonl + ":" + std::to_string(number) + ": " +
                                    e.what());
      }
      if (r.policy != policy_name) continue;
      if (!options.policy_id.empty() && !r.policy_id.empty() && r.policy_id != options.policy_id) {
        throw std::invalid_argument(
            options.results_jsonl + ":" + std::to_string(number) + ": an episode of '" +
            policy_name + "' made by policy " + r.policy_id + ", this run's is " +
            options.policy_id + ": evaluate it under another --name, or remove that label's " +
            "lines to evaluate it anew");
      }
      if (!options.policy_id.empty() && r.policy_id.empty()) unidentified++;
      done[{r.task, r.seed}] = r;
    }
    if (unidentified > 0) {
      std::cerr << "evaluate: " << unidentified << " episodes of '" << policy_name << "' in "
                << options.results_jsonl
                << " carry no policy id (an older file): taken without checking\n";
    }
  }
  std::ofstream out;
  if (!options.results_jsonl.empty()) {
    out.open(options.results_jsonl, std::ios::app);
    if (!out) throw std::runtime_error("cannot append to '" + options.results_jsonl + "'");
  }
  std::unique_ptr<StepTrace> trace;
  if (!options.trace_csv.empty()) trace = std::make_unique<StepTrace>(options.trace_csv);
  std::unique_ptr<SimEnv> env;
  EvaluationReport report;
  report.policy = policy_name;
  for (const auto& task : tasks) {
    TaskSummary& s = report.tasks[task];
    int successes = 0;
    double steps = 0;
    for (int i = 0; i < options.episodes_per_task; ++i) {
      const uint64_t seed = options.seed_base + static_cast<uint64_t>(i);
      EpisodeResult r;
      auto found = done.find({task, seed});
      if (found != done.end()) {
        r = found->second;
      } else {
        const SceneSpec spec = makeScene(task, seed);
        if (env)
          env->rebuild(spec, false);
        else
          env = std::make_unique<SimEnv>(spec, options.render);
        std::unique_ptr<Policy> policy = factory(*env, seed);
        StepCallback on_step;
        if (trace) {
          trace->beginEpisode(*env, policy_name);
          on_step = [&](int step, const Observation& obs, const std::vector<float>& action) {
            trace->record(step, obs, action);
          };
        }
        r = runEpisode(*env, *policy, on_step, options.max_steps);
        if (trace) trace->endEpisode();
        r.policy = policy_name;
        r.policy_id = options.policy_id;
        if (out.is_open()) {
          out << r.toJsonLine() << "\n";
          out.flush();
        }
      }
      if (options.verbose)
        std::cerr << policy_name << " " << task << " seed " << seed << ": "
                  << (r.success ? "success" : "failure") << " in " << r.steps << " steps\n";
      s.episodes++;
      successes += r.success ? 1 : 0;
      steps += r.steps;
      s.wall_s += r.wall_s;
    }
    s.success_rate = s.episodes ? static_cast<double>(successes) / s.episodes : 0.0;
    s.mean_steps = s.episodes ? steps / s.episodes : 0.0;
    report.total_wall_s += s.wall_s;
    report.mean_success_rate += s.success_rate;
  }
  if (!tasks.empty()) report.mean_success_rate /= static_cast<double>(tasks.size());
  return report;
}

std::string EvaluationReport::toJson() const {
  json j;
  j["policy"] = policy;
  j["mean_success_rate"] = mean_success_rate;
  j["total_wall_s"] = total_wall_s;
  for (const auto& kv : tasks)
    j["tasks"][kv.first] = {{"episodes", kv.second.episodes},
                            {"success_rate", kv.second.success_rate},
                            {"mean_steps", kv.second.mean_steps},
                            {"wall_s", kv.second.wall_s}};
  return j.dump(2);
}

std::string EvaluationReport::table() const {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof(line), "%-34s %8s %8s %10s %9s\n", "task", "episodes", "success",
                "mean_steps", "wall_s");
  os << "policy: " << policy << "\n" << line;
  for (const auto& kv : tasks) {
    std::snprintf(line, sizeof(line), "%-34s %8d %8.3f %10.1f %9.1f\n", kv.first.c_str(),
                  kv.second.episodes, kv.second.success_rate, kv.second.mean_steps,
                  kv.second.wall_s);
    os << line;
  }
  std::snprintf(line, sizeof(line), "%-34s %8s %8.3f %10s %9.1f\n", "mean", "", mean_success_rate,
                "", total_wall_s);
  os << line;
  return os.str();
}

}  // namespace sim
}  // namespace ftncfm
