// sim_bench: throughput of the simulator on one thread, one row per render size (128x128, what
// recording and evaluation render; 64x64, the policy's input size).
//   frames_per_second: control steps per second, each = step (50 physics steps) + render.
//   render_frames_per_second / physics_steps_per_second: the two parts of those frames alone
//     (render = observe(): scene update, mjr_render, readback; physics = step()), so a missed
//     goal names its part.
//   *_per_cpu_second: the same per second of this process's CPU time (every thread), which other
//     jobs on a shared machine disturb far less than wall time.
//   episodes_per_second: the recorder's episodes: expert rollout (simulate + render every step) and
//     writing the bag (raw images, no compression), cycling over the tasks.
//   expert_episodes_per_second: the same rollouts without writing a bag.
// Median of several runs; the sizes alternate within each run, so load changes touch every row.
// Usage: kUsage below.
#include <unistd.h>
#include <algorithm>
#include <ctime>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ftncfm_core/help_request.h"
#include "ftncfm_core/load_average.h"
#include "ftncfm_sim/demo_recorder.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/random_policy.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm::sim;

namespace {

constexpr char kUsage[] =
    "usage: sim_bench [--out docs/results/sim_bench.json] [--runs 5] [--sizes 128,64]\n"
    "  [--frames 300] [--raster-threads 0 (LP_NUM_THREADS: 0 rasterizes in the calling thread,\n"
    "  N > 0 in N llvmpipe threads; the environment variable, when set, wins)]\n";
// The frame-rate goal of issue 16 at the recording resolution.
constexpr double kGoalFramesPerSecond = 500.0;
constexpr int kGoalSize = 128;

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<int> parseSizes(const std::string& text) {
  std::vector<int> sizes;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    const int size = std::stoi(part);
    if (size < 16) throw std::invalid_argument("--sizes: a size below 16 pixels: " + part);
    sizes.push_back(size);
  }
  if (sizes.empty()) throw std::invalid_argument("--sizes: no size given");
  return sizes;
}

// The figures of one render size, one entry per run.
struct SizeRuns {
  std::vector<double> fps, render_fps, physics_sps, eps, expert_eps;
  std::vector<double> fps_cpu, render_fps_cpu, physics_sps_cpu;
};

void benchOnce(SimEnv& env, const DemoRecorder& recorder, int run, int frames,
               const std::string& bag, SizeRuns& out) {
  ftncfm::CancelToken never;
  RandomPolicy policy(run);
  env.rebuild(makeScene("pick_ball_into_bowl", 0), false);
  double render_s = 0, physics_s = 0, render_cpu = 0, physics_cpu = 0;
  for (int f = 0; f < frames; ++f) {
    auto t = std::chrono::steady_clock::now();
    double c = processCpuSeconds();
    const auto obs = env.observe();
    render_s += seconds(t);
    render_cpu += processCpuSeconds() - c;
    const auto action = policy.act(obs);
    t = std::chrono::steady_clock::now();
    c = processCpuSeconds();
    env.step(action);
    physics_s += seconds(t);
    physics_cpu += processCpuSeconds() - c;
    if (f % 60 == 59) env.reset();
  }
  out.fps.push_back(frames / (render_s + physics_s));
  out.render_fps.push_back(frames / render_s);
  out.physics_sps.push_back(frames / physics_s);
  out.fps_cpu.push_back(frames / (render_cpu + physics_cpu));
  out.render_fps_cpu.push_back(frames / render_cpu);
  out.physics_sps_cpu.push_back(frames / physics_cpu);
  const std::vector<std::string> tasks = taskNames();
  auto t0 = std::chrono::steady_clock::now();
  for (const std::string& task : tasks) {
    env.rebuild(makeScene(task, 100 + run), false);
    ExpertPolicy expert(&env);
    runEpisode(env, expert);
  }
  out.expert_eps.push_back(tasks.size() / seconds(t0));
  t0 = std::chrono::steady_clock::now();
  for (const std::string& task : tasks) recorder.recordEpisode(task, 100 + run, bag, never);
  out.eps.push_back(tasks.size() / seconds(t0));
  std::filesystem::remove(bag);
}

}  // namespace

int main(int argc, char** argv) {
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  std::string out = "docs/results/sim_bench.json";
  int runs = 5, frames = 300;
  std::string sizes_text = "128,64", raster_threads = "0";
  try {
    for (int i = 1; i < argc; i += 2) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      const std::string v = argv[i + 1];
      if (a == "--out")
        out = v;
      else if (a == "--runs")
        runs = std::stoi(v);
      else if (a == "--sizes")
        sizes_text = v;
      else if (a == "--frames")
        frames = std::stoi(v);
      else if (a == "--raster-threads")
        raster_threads = std::to_string(std::stoi(v));
      else
        throw std::invalid_argument("unknown option " + a);
    }
    if (runs < 1 || frames < 1) throw std::invalid_argument("--runs and --frames must be >= 1");
  } catch (const std::exception& e) {
    std::cerr << "sim_bench: " << e.what() << "\n" << kUsage;
    return 2;
  }
  // One thread: Mesa's llvmpipe would otherwise rasterize on every core. 0 keeps rasterization in
  // this thread (no hand-off to a worker and back per frame; the same bytes: 360 expert frames of
  // every task hashed alike under 0 and 1, at 128 and at 64).
  setenv("LP_NUM_THREADS", raster_threads.c_str(), 0);
  try {
    const std::vector<int> sizes = parseSizes(sizes_text);
    const double load_at_start = ftncfm::loadAverage1Min();
    std::vector<std::unique_ptr<SimEnv>> envs;
    std::vector<std::unique_ptr<DemoRecorder>> recorders;
    for (int size : sizes) {
      RenderOptions render;
      render.width = render.height = size;
      envs.push_back(std::make_unique<SimEnv>(makeScene("pick_ball_into_bowl", 0), render));
      DemoRecorderParams recorder_params;
      recorder_params.render = render;
      recorders.push_back(std::make_unique<DemoRecorder>(recorder_params));
    }
    const std::string bag = (std::filesystem::temp_directory_path() /
                             ("ftncfm_sim_bench_" + std::to_string(::getpid()) + ".bag"))
                                .string();
    std::vector<SizeRuns> results(sizes.size());
    for (int r = 0; r < runs; ++r) {
      for (size_t s = 0; s < sizes.size(); ++s) {
        benchOnce(*envs[s], *recorders[s], r, frames, bag, results[s]);
        const SizeRuns& x = results[s];
        std::cerr << "run " << r << " " << sizes[s] << "x" << sizes[s] << ": " << x.fps.back()
                  << " frames/s (render " << x.render_fps.back() << ", physics "
                  << x.physics_sps.back() << "; " << x.fps_cpu.back() << " per CPU second), "
                  << x.eps.back() << " recorded episodes/s, "
                  << x.expert_eps.back() << " expert episodes/s\n";
      }
    }
    nlohmann::json rows = nlohmann::json::array();
    double goal_fps = -1;
    for (size_t s = 0; s < sizes.size(); ++s) {
      const SizeRuns& x = results[s];
      rows.push_back({{"resolution", {sizes[s], sizes[s]}},
                      {"frames_per_second", median(x.fps)},
                      {"render_frames_per_second", median(x.render_fps)},
                      {"physics_steps_per_second", median(x.physics_sps)},
                      {"episodes_per_second", median(x.eps)},
                      {"expert_episodes_per_second", median(x.expert_eps)},
                      {"frames_per_cpu_second", median(x.fps_cpu)},
                      {"render_frames_per_cpu_second", median(x.render_fps_cpu)},
                      {"physics_steps_per_cpu_second", median(x.physics_sps_cpu)},
                      {"frames_per_second_runs", x.fps},
                      {"render_frames_per_second_runs", x.render_fps},
                      {"physics_steps_per_second_runs", x.physics_sps},
                      {"episodes_per_second_runs", x.eps},
                      {"expert_episodes_per_second_runs", x.expert_eps},
                      {"frames_per_cpu_second_runs", x.fps_cpu}});
      if (sizes[s] == kGoalSize) goal_fps = median(x.fps);
    }
    // The machine is shared: record how busy it was, so a figure can be judged.
    nlohmann::json j = {{"rows", rows},
                        {"load_average_1min_at_start", load_at_start},
                        {"load_average_1min_at_end", ftncfm::loadAverage1Min()},
                        {"runs", runs},
                        {"frames_per_run", frames},
                        {"backend", envs.front()->renderBackend()},
                        {"threads", 1},
                        {"lp_num_threads", std::getenv("LP_NUM_THREADS")}};
    if (goal_fps >= 0) {
      j["goal"] = {{"frames_per_second_at_128", kGoalFramesPerSecond},
                   {"met", goal_fps >= kGoalFramesPerSecond}};
    }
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
