// Records scripted-expert demonstrations of benchmark tasks as bags (one episode per bag), the data a
// user would otherwise record on a robot. Episodes whose expert fails are not recorded but counted;
// the next seed is tried instead, so each task gets the requested number of successful episodes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftncfm_sim/bag_episode_writer.h"
#include "ftncfm_sim/renderer.h"
#include "ftncfm_core/progress.h"

namespace ftncfm {
namespace sim {

struct DemoRecorderParams {
  RenderOptions render;     // camera resolution (px) and GL back-end
  BagWriterOptions bag;     // chunk compression and image format
  // A task gives up after episodes_per_task * max_attempts_factor attempts (expert failures).
  uint32_t max_attempts_factor = 2;
  // Standard deviation [m/s] of zero-mean Gaussian noise added to the velocity the robot executes,
  // never to the recorded command (DART: the expert's corrections from disturbed states are the
  // recovery behaviour a cloned policy needs once it drifts). 0 = clean demonstrations.
  double action_noise = 0.0;
};

struct RecordRequest {
  std::vector<std::string> tasks;  // empty = every benchmark task
  uint32_t episodes_per_task = 1;
  uint64_t seed = 0;               // episode attempt k of a task uses seed + k
  std::string output_dir;
};

struct RecordOutcome {
  std::vector<std::string> bags;  // in task order, then seed order
  uint32_t episodes_recorded = 0;
  uint32_t expert_failures = 0;
};

// Bag file name of one episode: "<task>_s<seed>.bag".
std::string demoBagName(const std::string& task, uint64_t seed);

class DemoRecorder {
 public:
  explicit DemoRecorder(const DemoRecorderParams& params);

  // Records the request; progress counts episodes. Throws ftncfm::Cancelled when the token is set
  // (finished bags stay, the bag in progress is removed), std::invalid_argument on bad requests.
  // on_frame, if set, sees every recorded camera frame (for live display).
  RecordOutcome record(const RecordRequest& request, const ProgressSink& progress,
                       const CancelToken& cancel,
                       const std::function<void(const Image&)>& on_frame = {}) const;

  // Runs one expert episode of seed and writes it to path; returns whether the expert succeeded
  // (a failed episode's bag is not kept).
  bool recordEpisode(const std::string& task, uint64_t seed, const std::string& path,
                     const CancelToken& cancel,
                     const std::function<void(const Image&)>& on_frame = {}) const;

 private:
  DemoRecorderParams params_;
};

}  // namespace sim
}  // namespace ftncfm
