// Stage 2, step 3 (SPEC "Stage 2"): a sample's scene rebuilt in the simulator from the data set
// alone (the episode's scene spec and the sample's recorded SceneState, never the bag), and
// rendered the way the sample's image V was made, so an edited scene renders V' comparably.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_sim/renderer.h"
#include "ftncfm_sim/scene_spec.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm::contrast {

struct RebuiltScene {
  sim::SceneSpec spec;  // the episode's spec, every object at the sample's recorded pose
  std::vector<double> joint_positions;  // manipulator joints in SimEnv::jointNames() order
};

// From the data set alone: the episode's scene spec (Dataset::scene_specs["bag/episode"]) and the
// sample's scene_state. Throws std::out_of_range on a bad index; std::invalid_argument naming the
// sample when it has no spec or no scene state, when the state's objects are not the spec's, or
// when a manipulator joint is missing from Dataset::state_names.
RebuiltScene rebuildScene(const Dataset& data, size_t sample_index);

// Renders rebuilt (or edited) scenes the way the recorder made V: its camera at its render
// resolution (RenderOptions, default = the recorder's 128 x 128), then ftncfm::resizeImage to
// the sample's image size, as ingest does. Keeps one SimEnv (one GL context) and rebuilds it per
// scene.
class SceneRenderer {
 public:
  explicit SceneRenderer(const sim::RenderOptions& options = {});
  ~SceneRenderer();

  // Rebuilds the environment on spec (objects at the spec's poses), sets the manipulator joints
  // (SimEnv::jointNames() order) and renders at width x height. Throws std::invalid_argument on
  // a bad spec, joint count or size.
  Image render(const sim::SceneSpec& spec, const std::vector<double>& joint_positions, int width,
               int height);
  // The same state without rendering (for the expert oracle, which needs the environment only).
  void place(const sim::SceneSpec& spec, const std::vector<double>& joint_positions);
  // The environment left in the last rendered state (for the expert oracle of the templates).
  // Throws std::logic_error before the first place() or render().
  sim::SimEnv& env();

 private:
  sim::RenderOptions options_;
  std::unique_ptr<sim::SimEnv> env_;
};

}  // namespace ftncfm::contrast
