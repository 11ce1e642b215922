// sim_bench: throughput of the simulator on one thread at the default resolution.
//   frames_per_second: control steps per second, each = step (50 physics steps) + render.
//   episodes_per_second: the recorder's episodes: expert rollout (simulate + render every step) and
//     writing the bag (raw images, no compression), cycling over the tasks.
//   expert_episodes_per_second: the same rollouts without writing a bag.
// Median of several runs. Usage: sim_bench [--out docs/results/sim_bench.json] [--runs 5]
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "ftncfm_core/load_average.h"
#include "ftncfm_sim/demo_recorder.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/random_policy.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm::sim;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "docs/results/sim_bench.json";
  int runs = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--out")
      out = argv[i + 1];
    else if (a == "--runs")
      runs = std::stoi(argv[i + 1]);
  }
  // One thread: Mesa's llvmpipe would otherwise rasterize on every core.
  setenv("LP_NUM_THREADS", "1", 0);
  try {
    RenderOptions render;  // the default resolution
    SimEnv env(makeScene("pick_ball_into_bowl", 0), render);
    std::vector<double> fps, eps, expert_eps;
    DemoRecorderParams recorder_params;
    recorder_params.render = render;
    const DemoRecorder recorder(recorder_params);
    const std::string bag = (std::filesystem::temp_directory_path() /
                             ("ftncfm_sim_bench_" + std::to_string(::getpid()) + ".bag"))
                                .string();
    ftncfm::CancelToken never;
    for (int r = 0; r < runs; ++r) {
      RandomPolicy policy(r);
      env.reset();
      const int frames = 300;
      auto t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < frames; ++f) {
        const auto obs = env.observe();
        env.step(policy.act(obs));
        if (f % 60 == 59) env.reset();
      }
      fps.push_back(frames / seconds(t0));
      const std::vector<std::string> tasks = taskNames();
      t0 = std::chrono::steady_clock::now();
      for (size_t t = 0; t < tasks.size(); ++t) {
        env.rebuild(makeScene(tasks[t], 100 + r), false);
        ExpertPolicy expert(&env);
        runEpisode(env, expert);
      }
      expert_eps.push_back(tasks.size() / seconds(t0));
      t0 = std::chrono::steady_clock::now();
      for (const std::string& task : tasks) recorder.recordEpisode(task, 100 + r, bag, never);
      eps.push_back(tasks.size() / seconds(t0));
      std::filesystem::remove(bag);
      std::cerr << "run " << r << ": " << fps.back() << " frames/s, " << eps.back()
                << " recorded episodes/s, " << expert_eps.back() << " expert episodes/s\n";
    }
    // The machine is shared: record how busy it was, so a figure can be judged.
    nlohmann::json j = {{"resolution", {render.width, render.height}},
                        {"load_average_1min_at_end", ftncfm::loadAverage1Min()},
                        {"frames_per_second", median(fps)},
                        {"episodes_per_second", median(eps)},
                        {"expert_episodes_per_second", median(expert_eps)},
                        {"runs", runs},
                        {"backend", env.renderBackend()},
                        {"threads", 1},
                        {"lp_num_threads", std::getenv("LP_NUM_THREADS")},
                        {"frames_per_second_runs", fps},
                        {"episodes_per_second_runs", eps},
                        {"expert_episodes_per_second_runs", expert_eps}};
    std::ofstream f(out);
    if (!f) throw std::runtime_error("cannot write " + out);
    f << j.dump(2) << "\n";
    std::cout << j.dump(2) << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "sim_bench: " << e.what() << std::endl;
    return 2;
  }
}
