#include "ftncfm_distill/coreset_export.h"

#include <ATen/ATen.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ftncfm_distill/atomic_file.h"
#include "ftncfm_ingest/sample_bag_writer.h"

namespace ftncfm {
namespace distill {
namespace {

std::vector<float> rowOf(const at::Tensor& matrix, int64_t row) {
  const at::Tensor r = matrix[row].detach().to(at::kCPU, at::kFloat).contiguous();
  const float* data = r.data_ptr<float>();
  return std::vector<float>(data, data + r.numel());
}

SampleId coresetId(const std::string& bag, size_t k) {
  SampleId id;
  id.bag = bag;
  id.episode = static_cast<uint32_t>(k);
  id.step = 0;
  return id;
}

void setWeight(ManifestEntry& entry, const RealTaskSet& real, size_t task, int64_t row) {
  const auto r = static_cast<size_t>(row);
  entry.probability = real.tasks[task].probabilities[row].item<double>();
  entry.has_weight = !real.weights[task].empty();
  if (entry.has_weight) entry.weight = real.weights[task][r];
}

// The phrasing a synthetic sample is exported with: that of the real sample it started from
// (init real_by_p), else of its nearest real sample; the synthetic set's one instruction per task
// only where the real set kept no per-row texts. The recordings phrase every task 3-4 ways, and
// the evaluator and the validation split draw a phrasing per episode, so a coreset with one
// phrasing per task teaches the policy a quarter to a third of what it is asked (lab log 14).
const std::string& exportedInstruction(const DistilledTask& task, const RealTaskSet& real, size_t t,
                                       int64_t i) {
  const SyntheticTask& s = task.synthetic;
  if (t >= real.tasks.size() || real.tasks[t].row_instructions.empty()) return s.instruction;
  const std::vector<std::string>& texts = real.tasks[t].row_instructions;
  const auto k = static_cast<size_t>(i);
  const int64_t row =
      s.init_rows.size() == static_cast<size_t>(s.size()) ? s.init_rows[k] : task.nearest_rows[k];
  if (row < 0 || static_cast<size_t>(row) >= texts.size()) {
    throw std::invalid_argument("distilled task " + s.task + ": sample " + std::to_string(i) +
                                " stands for real row " + std::to_string(row) + " of " +
                                std::to_string(texts.size()));
  }
  return texts[static_cast<size_t>(row)];
}

}  // namespace

Image quantizeImage(const at::Tensor& chw) {
  if (chw.dim() != 3 || chw.size(0) != 3) {
    throw std::invalid_argument("quantizeImage: expected [3, H, W], got " + c10::str(chw.sizes()));
  }
  const at::Tensor hwc = chw.detach()
                             .to(at::kCPU, at::kFloat)
                             .clamp(0.0, 1.0)
                             .mul(255.0)
                             .round()
                             .to(at::kByte)
                             .permute({1, 2, 0})
                             .contiguous();
  Image image;
  image.height = static_cast<int>(hwc.size(0));
  image.width = static_cast<int>(hwc.size(1));
  const uint8_t* data = hwc.data_ptr<uint8_t>();
  image.rgb.assign(data, data + hwc.numel());
  return image;
}

Coreset coresetFromDistilled(const std::vector<DistilledTask>& tasks, const RealTaskSet& real,
                             const std::string& bag_basename) {
  Coreset coreset;
  for (const DistilledTask& task : tasks) {
    const SyntheticTask& s = task.synthetic;
    const auto t = static_cast<size_t>(s.task_index);
    if (t >= real.tasks.size()) throw std::invalid_argument("distilled task index out of range");
    if (static_cast<int64_t>(task.nearest_rows.size()) != s.size()) {
      throw std::invalid_argument("distilled task " + s.task +
                                  " has no nearest real samples (a cancelled run is no coreset)");
    }
    for (int64_t i = 0; i < s.size(); ++i) {
      const size_t k = coreset.samples.size();
      Sample sample;
      sample.id = coresetId(bag_basename, k);
      sample.task = s.task;
      sample.obs.instruction = exportedInstruction(task, real, t, i);
      sample.obs.image = quantizeImage(s.images[i]);
      sample.obs.state = rowOf(s.states, i);
      sample.action = rowOf(s.actions, i);
      ManifestEntry entry;
      entry.id = sample.id.str();
      entry.task = s.task;
      entry.instruction = sample.obs.instruction;
      const int64_t nearest = task.nearest_rows[static_cast<size_t>(i)];
      setWeight(entry, real, t, nearest);
      entry.nearest_id = task.nearest_ids[static_cast<size_t>(i)];
      entry.nearest_distance = task.nearest_distances[static_cast<size_t>(i)];
      if (static_cast<int64_t>(s.init_rows.size()) == s.size()) {
        entry.init_id = real.tasks[t].ids[static_cast<size_t>(s.init_rows[static_cast<size_t>(i)])];
      }
      coreset.samples.push_back(std::move(sample));
      coreset.entries.push_back(std::move(entry));
    }
  }
  return coreset;
}

Coreset coresetFromSelection(const Dataset& data, const RealTaskSet& real,
                             const std::vector<std::vector<int64_t>>& rows,
                             const std::string& bag_basename) {
  if (rows.size() != real.tasks.size()) {
    throw std::invalid_argument("selection has " + std::to_string(rows.size()) + " tasks, data " +
                                std::to_string(real.tasks.size()));
  }
  Coreset coreset;
  for (size_t t = 0; t < rows.size(); ++t) {
    for (int64_t row : rows[t]) {
      if (row < 0 || row >= real.tasks[t].size()) {
        throw std::invalid_argument("selected row " + std::to_string(row) + " outside task " +
                                    real.tasks[t].task);
      }
      const Sample& source = data.samples[real.indices[t][static_cast<size_t>(row)]];
      const size_t k = coreset.samples.size();
      Sample sample = source;
      sample.id = coresetId(bag_basename, k);
      ManifestEntry entry;
      entry.id = sample.id.str();
      entry.task = source.task;
      entry.instruction = source.obs.instruction;
      setWeight(entry, real, t, row);
      entry.nearest_id = source.id.str();
      entry.nearest_distance = 0.0;
      coreset.samples.push_back(std::move(sample));
      coreset.entries.push_back(std::move(entry));
    }
  }
  return coreset;
}

std::string manifestJson(const CoresetManifest& m) {
  using nlohmann::json;
  json samples = json::array();
  for (const ManifestEntry& e : m.samples) {
    samples.push_back({{"id", e.id},
                       {"task", e.task},
                       {"instruction", e.instruction},
                       {"weight", e.has_weight ? json(e.weight) : json(nullptr)},
                       {"probability", e.probability},
                       {"nearest_real_id", e.nearest_id},
                       {"nearest_real_distance", e.nearest_distance},
                       {"init_real_id", e.init_id}});
  }
  json params = json::parse(m.params_json);
  const json doc = {{"format", "ftncfm_coreset_manifest"},
                    {"version", 1},
                    {"method", m.method},
                    {"ratio", m.ratio},
                    {"seed", m.seed},
                    {"parameters", params},
                    // How the synthetic samples' features were encoded (lab log entry 16): each
                    // with its real init's phrasing. Manifests without it predate that.
                    {"synthetic_phrasing", "init_real_sample"},
                    {"dataset", {{"path", m.dataset_path}, {"id", m.dataset_id}}},
                    {"guide_model", {{"path", m.model_path}, {"id", m.model_id}}},
                    {"weights",
                     {{"path", m.weights_path},
                      {"field", m.weight_field},
                      {"gamma", m.gamma},
                      {"mapping", m.probability_mapping},
                      {"temperature", m.temperature}}},
                    {"status", m.status},
                    {"iterations", m.iterations},
                    {"final_loss", m.final_loss},
                    {"tasks", m.tasks},
                    {"budgets", m.budgets},
                    {"real_samples", m.real_samples},
                    {"sample_count", m.samples.size()},
                    {"bag", m.bag},
                    {"samples", samples}};
  return doc.dump(1) + "\n";
}

void exportCoreset(const std::string& dir, const std::string& bag_basename, const Coreset& coreset,
                   const std::vector<std::string>& state_names, CoresetManifest manifest) {
  if (bag_basename.empty() || bag_basename.find('/') != std::string::npos) {
    throw std::invalid_argument("coreset bag name '" + bag_basename + "' must be a plain name");
  }
  manifest.samples = coreset.entries;
  manifest.bag = bag_basename + ".bag";
  ingest::SampleBagOptions options;
  options.callerid = "/ftncfm_distill";
  // Both files whole beside their targets before either replaces a previous coreset, so a failed
  // write (a full disk) leaves that one as it was. The old manifest goes before the renames: a
  // stop between them leaves no manifest (no finished coreset), never an old one over a new bag.
  const std::string bag = dir + "/" + manifest.bag, manifest_path = dir + "/manifest.json";
  const std::string bag_new = bag + ".new", manifest_new = manifest_path + ".new";
  try {
    ingest::writeSampleBag(bag_new, coreset.samples, state_names, options);
    writeFileAtomically(manifest_new, manifestJson(manifest));
  } catch (const std::exception&) {
    std::error_code ignored;
    std::filesystem::remove(bag_new, ignored);
    std::filesystem::remove(manifest_new, ignored);
    throw;
  }
  std::filesystem::remove(manifest_path);
  std::filesystem::rename(bag_new, bag);
  std::filesystem::rename(manifest_new, manifest_path);
}

}  // namespace distill
}  // namespace ftncfm
