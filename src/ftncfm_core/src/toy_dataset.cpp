#include "ftncfm_core/toy_dataset.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

namespace ftncfm {
namespace {

struct Color {
  const char* name;
  uint8_t r, g, b;
};
constexpr Color kColors[] = {
    {"red", 220, 30, 30}, {"green", 30, 200, 40}, {"blue", 40, 60, 230}, {"yellow", 230, 210, 30}};

void fillSquare(Image& image, int cx, int cy, int half, uint8_t r, uint8_t g, uint8_t b) {
  for (int y = std::max(0, cy - half); y <= std::min(image.height - 1, cy + half); ++y) {
    for (int x = std::max(0, cx - half); x <= std::min(image.width - 1, cx + half); ++x) {
      uint8_t* p = image.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
  }
}

}  // namespace

Dataset makeToyDataset(const ToyDatasetOptions& options) {
  if (options.objects < 1 || options.objects > 4 || options.episodes < 1 ||
      options.steps_per_episode < 1 || options.image_size < 8 || options.validation_episodes < 0 ||
      options.validation_episodes >= options.episodes) {
    throw std::invalid_argument("ToyDatasetOptions out of range");
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<float> unit(0.15f, 0.85f);
  const int size = options.image_size;
  const int half = std::max(1, size / 12);
  Dataset data;
  data.state_names = {"gripper_x", "gripper_y"};
  data.action_names = {"dx", "dy"};
  data.control_rate_hz = 10.0;
  for (int episode = 0; episode < options.episodes; ++episode) {
    // Object positions far enough apart that squares do not overlap.
    std::vector<std::pair<float, float>> positions;
    while (static_cast<int>(positions.size()) < options.objects) {
      const std::pair<float, float> p{unit(rng), unit(rng)};
      bool apart = true;
      for (const auto& q : positions) {
        apart =
            apart && std::max(std::abs(p.first - q.first), std::abs(p.second - q.second)) > 0.2f;
      }
      if (apart) positions.push_back(p);
    }
    std::vector<int> colors = {0, 1, 2, 3};
    std::shuffle(colors.begin(), colors.end(), rng);
    const int target = static_cast<int>(rng() % static_cast<uint64_t>(options.objects));
    const std::string instruction =
        std::string("Push the ") + kColors[colors[target]].name + " block.";
    float gx = unit(rng), gy = unit(rng);
    for (int step = 0; step < options.steps_per_episode; ++step) {
      Sample sample;
      sample.id = {"toy.bag", static_cast<uint32_t>(episode), static_cast<uint32_t>(step)};
      sample.task = instruction;
      sample.obs.instruction = instruction;
      sample.obs.image.width = sample.obs.image.height = size;
      sample.obs.image.rgb.assign(static_cast<size_t>(size) * size * 3, 110);
      for (int o = 0; o < options.objects; ++o) {
        const Color& c = kColors[colors[o]];
        fillSquare(sample.obs.image, static_cast<int>(positions[o].first * size),
                   static_cast<int>(positions[o].second * size), half, c.r, c.g, c.b);
      }
      fillSquare(sample.obs.image, static_cast<int>(gx * size), static_cast<int>(gy * size),
                 std::max(0, half / 2), 255, 255, 255);
      sample.obs.state = {gx, gy};
      const float dx = 0.3f * (positions[target].first - gx);
      const float dy = 0.3f * (positions[target].second - gy);
      sample.action = {dx, dy};
      const size_t index = data.samples.size();
      (episode >= options.episodes - options.validation_episodes ? data.validation_indices
                                                                 : data.train_indices)
          .push_back(index);
      data.samples.push_back(std::move(sample));
      gx += dx;
      gy += dy;
    }
  }
  return data;
}

}  // namespace ftncfm
