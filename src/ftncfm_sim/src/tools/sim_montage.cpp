// sim_montage: the documentation pictures.
//   <dir>/benchmark_tasks.png  first camera frame of every task (seed 0), with its task name
//   <dir>/benchmark_tasks_64.png  the same frames at 64x64 (what a small policy sees), upscaled
//   <dir>/expert_strip.png     frames of one expert episode
// Usage: kUsage below.
#include <iostream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ftncfm_core/help_request.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

constexpr char kUsage[] =
    "usage: sim_montage [--dir docs/images] [--strip-task pick_ball_into_bowl] [--seed 0]\n";

cv::Mat toBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat labeled(const cv::Mat& frame, const std::string& text, int size) {
  cv::Mat scaled;
  cv::resize(frame, scaled, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
  cv::Mat tile(size + 18, size, CV_8UC3, cv::Scalar(255, 255, 255));
  scaled.copyTo(tile(cv::Rect(0, 0, size, size)));
  cv::putText(tile, text, cv::Point(2, size + 13), cv::FONT_HERSHEY_SIMPLEX, 0.33,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return tile;
}

cv::Mat grid(const std::vector<cv::Mat>& tiles, int columns) {
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int w = tiles[0].cols, h = tiles[0].rows, pad = 4;
  cv::Mat out(rows * (h + pad) + pad, columns * (w + pad) + pad, CV_8UC3,
              cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    tiles[i].copyTo(out(cv::Rect(pad + c * (w + pad), pad + r * (h + pad), w, h)));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "docs/images", strip_task = "pick_ball_into_bowl";
  uint64_t seed = 0;
  if (ftncfm::printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--dir") {
      dir = argv[i + 1];
    } else if (i + 1 < argc && a == "--strip-task") {
      strip_task = argv[i + 1];
    } else if (i + 1 < argc && a == "--seed") {
      seed = std::stoull(argv[i + 1]);
    } else {  // a mistyped option must not overwrite the pictures with the defaults
      std::cerr << "sim_montage: unknown option or missing value: " << a << "\n" << kUsage;
      return 2;
    }
  }
  try {
    std::vector<cv::Mat> tiles, tiles64;
    RenderOptions small;
    small.width = small.height = 64;
    for (const auto& task : taskNames()) {
      const SceneSpec spec = makeScene(task, seed);
      SimEnv env(spec);
      tiles.push_back(labeled(toBgr(env.render()), task, 256));
      SimEnv env64(spec, small);
      tiles64.push_back(labeled(toBgr(env64.render()), task, 256));
    }
    cv::imwrite(dir + "/benchmark_tasks.png", grid(tiles, 3));
    cv::imwrite(dir + "/benchmark_tasks_64.png", grid(tiles64, 3));
    SimEnv env(makeScene(strip_task, seed));
    ExpertPolicy expert(&env);
    std::vector<cv::Mat> frames;
    std::vector<int> steps;
    runEpisode(env, expert, [&](int step, const Observation& obs, const std::vector<float>&) {
      frames.push_back(toBgr(obs.image));
      steps.push_back(step);
    });
    frames.push_back(toBgr(env.render()));
    steps.push_back(env.stepCount());
    std::vector<cv::Mat> strip;
    const int n = 8;
    for (int k = 0; k < n; ++k) {
      const size_t i = k * (frames.size() - 1) / (n - 1);
      strip.push_back(labeled(frames[i], "step " + std::to_string(steps[i]), 192));
    }
    cv::imwrite(dir + "/expert_strip.png", grid(strip, n));
    std::cout << "expert episode of " << strip_task << ": " << env.stepCount() << " steps, "
              << (env.success() ? "success" : "failure") << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "sim_montage: " << e.what() << std::endl;
    return 2;
  }
}
