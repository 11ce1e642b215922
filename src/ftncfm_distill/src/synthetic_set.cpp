#include "ftncfm_distill/synthetic_set.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>

#include <stdexcept>

namespace ftncfm {
namespace distill {
namespace {

at::Tensor gaussianLike(const at::Tensor& real, int64_t budget, at::Generator& generator) {
  const at::Tensor values = real.to(at::kCPU, at::kFloat);
  const at::Tensor mean = values.mean(0, /*keepdim=*/true);
  const at::Tensor std = values.size(0) > 1 ? values.std(0, /*unbiased=*/true, /*keepdim=*/true)
                                            : at::zeros_like(mean);
  return mean + std * at::randn({budget, values.size(1)}, generator, at::TensorOptions(at::kFloat));
}

}  // namespace

at::Tensor imagesAsFloat(const at::Tensor& images) {
  if (images.scalar_type() == at::kByte) return images.to(at::kFloat) / 255.0;
  return images.to(at::kFloat);
}

std::vector<std::string> syntheticRowInstructions(const SyntheticTask& synthetic,
                                                  const RealTaskData& real) {
  if (real.row_instructions.empty() || synthetic.init_rows.empty()) return {};
  std::vector<std::string> texts;
  texts.reserve(synthetic.init_rows.size());
  for (int64_t row : synthetic.init_rows) {
    if (row < 0 || static_cast<size_t>(row) >= real.row_instructions.size()) {
      throw std::invalid_argument("synthetic sample of task " + synthetic.task +
                                  " started from real row " + std::to_string(row) + " of " +
                                  std::to_string(real.row_instructions.size()));
    }
    texts.push_back(real.row_instructions[static_cast<size_t>(row)]);
  }
  return texts;
}

SyntheticTask initializeSyntheticTask(const RealTaskData& real, int64_t budget, SyntheticInit init,
                                      double noise_std, uint64_t seed, const std::string& device) {
  if (budget <= 0) throw std::invalid_argument("a synthetic budget must be positive");
  at::Generator generator = at::detail::createCPUGenerator(seed);
  SyntheticTask task;
  task.task_index = real.task_index;
  task.task = real.task;
  task.instruction = real.instruction;
  if (init == SyntheticInit::kRealByP) {
    const at::Tensor p = real.probabilities.to(at::kCPU, at::kDouble);
    const int64_t positive = p.gt(0).sum().item<int64_t>();
    const at::Tensor rows =
        at::multinomial(p, budget, /*replacement=*/budget > positive, generator);
    task.init_rows.assign(rows.data_ptr<int64_t>(), rows.data_ptr<int64_t>() + budget);
    const at::Tensor device_rows = rows.to(real.images.device());
    task.images = imagesAsFloat(real.images.index_select(0, device_rows));
    task.states = real.states.index_select(0, device_rows).to(at::kFloat);
    task.actions = real.actions.index_select(0, device_rows).to(at::kFloat);
  } else {
    const auto shape = real.images.sizes();
    task.images = (0.5 + noise_std * at::randn({budget, shape[1], shape[2], shape[3]}, generator,
                                               at::TensorOptions(at::kFloat)))
                      .clamp(0.0, 1.0);
    task.states = gaussianLike(real.states, budget, generator);
    task.actions = gaussianLike(real.actions, budget, generator);
  }
  const at::Device target(device);
  for (at::Tensor* tensor : {&task.images, &task.states, &task.actions}) {
    *tensor = tensor->to(target).contiguous().clone();
  }
  return task;
}

}  // namespace distill
}  // namespace ftncfm
