#include "ftncfm_bringup/embedding_scene.h"

#include <algorithm>
#include <set>

namespace ftncfm::bringup {

EmbeddingScene buildEmbeddingScene(const EmbeddingPca& pca, const std::vector<EmbeddingFeature>& real,
                                   const std::map<std::string, SampleWeight>& weights,
                                   const std::vector<EmbeddingFeature>& synthetic) {
  EmbeddingScene scene;
  std::set<std::string> real_tasks;
  for (const auto& f : real) real_tasks.insert(f.task);
  scene.tasks.assign(real_tasks.begin(), real_tasks.end());
  std::set<std::string> extra_tasks;
  for (const auto& f : synthetic) {
    if (!real_tasks.count(f.task)) extra_tasks.insert(f.task);
  }
  scene.tasks.insert(scene.tasks.end(), extra_tasks.begin(), extra_tasks.end());
  const auto taskIndex = [&](const std::string& task) {
    return static_cast<uint32_t>(std::find(scene.tasks.begin(), scene.tasks.end(), task) -
                                 scene.tasks.begin());
  };
  scene.task_weights.resize(scene.tasks.size());
  for (size_t t = 0; t < scene.tasks.size(); ++t) scene.task_weights[t].task = scene.tasks[t];

  double positive_total = 0.0;
  std::vector<double> positive(scene.tasks.size(), 0.0), base_sum(scene.tasks.size(), 0.0);
  std::vector<uint32_t> weighted(scene.tasks.size(), 0);
  for (const auto& f : real) {
    EmbeddingPoint point;
    point.position = pca.project(f.h).cast<float>();
    point.task = taskIndex(f.task);
    TaskWeight& task = scene.task_weights[point.task];
    ++task.samples;
    const auto found = weights.find(f.id);
    if (found == weights.end()) {
      ++scene.unweighted;
    } else {
      point.weight = static_cast<float>(found->second.weight);
      point.base_score = static_cast<float>(found->second.base_score);
      point.elite = found->second.elite;
      task.weight_sum += found->second.weight;
      base_sum[point.task] += found->second.base_score;
      ++weighted[point.task];
      positive[point.task] += std::max(found->second.weight, 0.0);
      positive_total += std::max(found->second.weight, 0.0);
      if (point.elite) {
        ++task.elites;
        scene.elites.push_back(point);
      }
    }
    scene.real.push_back(point);
  }
  for (size_t t = 0; t < scene.tasks.size(); ++t) {
    TaskWeight& task = scene.task_weights[t];
    task.positive_share = positive_total > 0.0 ? positive[t] / positive_total : 0.0;
    task.mean_base_score = weighted[t] > 0 ? base_sum[t] / weighted[t] : 0.0;
  }
  for (const auto& f : synthetic) {
    EmbeddingPoint point;
    point.position = pca.project(f.h).cast<float>();
    point.task = taskIndex(f.task);
    scene.synthetic.push_back(point);
  }
  return scene;
}

}  // namespace ftncfm::bringup
