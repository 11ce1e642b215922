#include "ftncfm_sim/demo_datasets.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "ftncfm_sim/scene_spec.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {
namespace {

constexpr const char* kStampFile = "dataset.stamp.json";

}  // namespace

DemoDatasetSpec namedDemoDataset(const std::string& name) {
  DemoDatasetSpec spec;
  spec.name = name;
  spec.request.seed = 0;
  if (name == "demo") {
    spec.request.episodes_per_task = 6;
  } else if (name == "benchmark") {
    // 200 per task (>= 50 after the 10 % validation split) with DART noise: the full-data
    // baseline needs both the layouts and the recovery states to reach its goal (docs/results.md).
    spec.request.episodes_per_task = 200;
    spec.recorder.action_noise = 0.05;
    spec.recorder.bag.compression = "lz4";
  } else {
    throw std::invalid_argument("unknown demo data set '" + name + "' (expected demo or benchmark)");
  }
  return spec;
}

std::string demoDatasetStamp(const DemoDatasetSpec& spec) {
  const RecordRequest& r = spec.request;
  const DemoRecorderParams& p = spec.recorder;
  nlohmann::json stamp = {
      {"name", spec.name},
      {"generator_version", kGeneratorVersion},
      {"bag_format_version", kBagFormatVersion},
      {"tasks", r.tasks.empty() ? taskNames() : r.tasks},
      {"episodes_per_task", r.episodes_per_task},
      {"seed", r.seed},
      {"width", p.render.width},
      {"height", p.render.height},
      {"compression", p.bag.compression},
      {"image_format", p.bag.image_format},
      {"jpeg_quality", p.bag.jpeg_quality},
      {"action_noise", p.action_noise},
  };
  return stamp.dump(2);
}

bool ensureDemoDataset(const DemoDatasetSpec& spec, const std::string& dir,
                       const ProgressSink& progress, const CancelToken& cancel) {
  namespace fs = std::filesystem;
  const std::string stamp = demoDatasetStamp(spec);
  const fs::path stamp_path = fs::path(dir) / kStampFile;
  if (fs::exists(stamp_path)) {
    std::ifstream in(stamp_path);
    std::stringstream existing;
    existing << in.rdbuf();
    if (existing.str() == stamp) return false;
  }
  fs::remove_all(dir);
  RecordRequest request = spec.request;
  request.output_dir = dir;
  DemoRecorder(spec.recorder).record(request, progress, cancel);
  const fs::path tmp = stamp_path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << stamp;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, stamp_path);
  return true;
}

}  // namespace sim
}  // namespace ftncfm
