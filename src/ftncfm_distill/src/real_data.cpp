#include "ftncfm_distill/real_data.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <random>
#include <stdexcept>

#include "ftncfm_core/image_resize.h"
#include "ftncfm_distill/guide_features.h"
#include "ftncfm_distill/sample_weights.h"
#include "ftncfm_distill/seed_stream.h"

namespace ftncfm {
namespace distill {

std::vector<int64_t> RealTaskSet::counts() const {
  std::vector<int64_t> out;
  for (const auto& task : tasks) out.push_back(task.size());
  return out;
}

std::string taskInstruction(const std::vector<std::string>& row_instructions) {
  std::map<std::string, size_t> count;
  std::string best;
  size_t best_count = 0;
  for (const auto& text : row_instructions) {
    const size_t c = ++count[text];
    if (c > best_count) {  // strictly more: a tie keeps the one that got there first
      best = text;
      best_count = c;
    }
  }
  return best;
}

namespace {

// HWC uint8 at the model's size into row `row` of a [N, 3, H, W] uint8 tensor.
void copyImage(const Image& recorded, int width, int height, uint8_t* out) {
  const bool same = recorded.width == width && recorded.height == height;
  const Image resized = same ? Image() : resizeImage(recorded, width, height);
  const Image& image = same ? recorded : resized;
  if (image.rgb.size() != static_cast<size_t>(width) * height * 3) {
    throw std::invalid_argument("image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " has " +
                                std::to_string(image.rgb.size()) + " bytes");
  }
  const size_t plane = static_cast<size_t>(width) * height;
  for (size_t p = 0; p < plane; ++p) {
    for (size_t c = 0; c < 3; ++c) out[c * plane + p] = image.rgb[p * 3 + c];
  }
}

// Fisher-Yates with a generator seeded per task, so the permutation is the same on every platform
// for a given seed (std::shuffle's algorithm is left to the library).
std::vector<size_t> permutation(size_t n, uint64_t seed) {
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937_64 generator(seed);
  for (size_t i = n; i > 1; --i) {
    const size_t j = static_cast<size_t>(generator() % i);
    std::swap(order[i - 1], order[j]);
  }
  return order;
}

}  // namespace

RealTaskSet buildRealTasks(const Dataset& data, const RealDataOptions& options,
                           const std::string& dataset_id) {
  if (options.image_width <= 0 || options.image_height <= 0) {
    throw std::invalid_argument("real data: the model's image size must be positive");
  }
  if (options.weighting != RealWeighting::kUniform && options.weights == nullptr) {
    throw std::invalid_argument("real data: this weighting needs a weights file");
  }
  if (options.weights != nullptr && !dataset_id.empty() && !options.weights->dataset_id.empty() &&
      options.weights->dataset_id != dataset_id) {
    throw std::invalid_argument("weights file " + options.weights->path +
                                " was computed on data set " + options.weights->dataset_id +
                                ", not on " + dataset_id);
  }
  if (data.train_indices.empty()) throw std::invalid_argument("real data: no training samples");

  // Tasks by name; rows in data set order (train_indices sorted).
  std::vector<size_t> train = data.train_indices;
  std::sort(train.begin(), train.end());
  std::map<std::string, std::vector<size_t>> by_task;
  for (size_t index : train) {
    if (index >= data.samples.size()) {
      throw std::invalid_argument("real data: training index " + std::to_string(index) +
                                  " outside the data set");
    }
    by_task[data.samples[index].task].push_back(index);
  }

  RealTaskSet set;
  const int w = options.image_width, h = options.image_height;
  for (const auto& [task_name, indices] : by_task) {
    const auto n = static_cast<int64_t>(indices.size());
    const Sample& first = data.samples[indices.front()];
    const auto state_dim = static_cast<int64_t>(first.obs.state.size());
    const auto action_dim = static_cast<int64_t>(first.action.size());
    RealTaskData task;
    task.task_index = static_cast<int64_t>(set.tasks.size());
    task.task = task_name;
    task.images = at::empty({n, 3, h, w}, at::kByte);
    task.states = at::empty({n, state_dim}, at::kFloat);
    task.actions = at::empty({n, action_dim}, at::kFloat);
    auto* image_data = task.images.data_ptr<uint8_t>();
    auto* state_data = task.states.data_ptr<float>();
    auto* action_data = task.actions.data_ptr<float>();
    std::vector<std::string> instructions;
    std::vector<double> weights;
    for (int64_t row = 0; row < n; ++row) {
      const Sample& s = data.samples[indices[static_cast<size_t>(row)]];
      if (static_cast<int64_t>(s.obs.state.size()) != state_dim ||
          static_cast<int64_t>(s.action.size()) != action_dim) {
        throw std::invalid_argument("real data: sample " + s.id.str() +
                                    " has another state or action size than its task's first");
      }
      copyImage(s.obs.image, w, h, image_data + row * 3 * h * w);
      std::memcpy(state_data + row * state_dim, s.obs.state.data(), state_dim * sizeof(float));
      std::memcpy(action_data + row * action_dim, s.action.data(), action_dim * sizeof(float));
      task.ids.push_back(s.id.str());
      instructions.push_back(s.obs.instruction);
      if (options.weights != nullptr) {
        const auto found = options.weights->by_id.find(task.ids.back());
        if (found == options.weights->by_id.end()) {
          throw std::invalid_argument("weights file " + options.weights->path +
                                      " has no weight for training sample " + task.ids.back() +
                                      " (task " + task_name + ")");
        }
        weights.push_back(found->second);
      }
    }
    std::vector<double> p;
    if (options.weighting == RealWeighting::kUniform) {
      p.assign(static_cast<size_t>(n), 1.0 / static_cast<double>(n));
    } else {
      p = samplingProbabilities(weights, options.probabilities);
      if (options.weighting == RealWeighting::kPermuted) {
        const auto order =
            permutation(p.size(), deriveSeed(options.seed, SeedStream::kPermuteWeights,
                                             static_cast<uint64_t>(task.task_index)));
        std::vector<double> shuffled(p.size());
        for (size_t i = 0; i < p.size(); ++i) shuffled[i] = p[order[i]];
        p.swap(shuffled);
      }
    }
    task.probabilities = at::tensor(p, at::kDouble).to(at::kFloat);
    task.instruction = taskInstruction(instructions);
    task.row_instructions = std::move(instructions);
    set.tasks.push_back(std::move(task));
    set.indices.push_back(indices);
    set.weights.push_back(std::move(weights));
  }
  return set;
}

void computeTaskFeatures(RealTaskSet& set, size_t k, GuideFeatures& network, int64_t chunk) {
  if (chunk <= 0) throw std::invalid_argument("feature chunk must be positive");
  if (k >= set.tasks.size())
    throw std::out_of_range("computeTaskFeatures: no task " + std::to_string(k));
  at::NoGradGuard no_grad;
  const at::Device device =
      network.parameters().empty() ? at::Device(at::kCPU) : network.parameters().front().device();
  RealTaskData& task = set.tasks[k];
  std::vector<at::Tensor> parts;
  for (int64_t start = 0; start < task.size(); start += chunk) {
    const int64_t length = std::min(chunk, task.size() - start);
    const std::vector<std::string> texts(task.row_instructions.begin() + start,
                                         task.row_instructions.begin() + start + length);
    parts.push_back(network.featuresWithInstructions(
        task.images.narrow(0, start, length).to(device).to(at::kFloat).div(255.0),
        task.states.narrow(0, start, length).to(device),
        task.actions.narrow(0, start, length).to(device), task.task_index, texts));
  }
  task.features = at::cat(parts, 0);
}

void computeRealFeatures(RealTaskSet& set, GuideFeatures& network, int64_t chunk) {
  for (size_t k = 0; k < set.tasks.size(); ++k) computeTaskFeatures(set, k, network, chunk);
}

}  // namespace distill
}  // namespace ftncfm
