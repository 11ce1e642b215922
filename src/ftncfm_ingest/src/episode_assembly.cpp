#include "ftncfm_ingest/episode_assembly.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

const ScalarSeries& joint(const EpisodeStreams& streams, const std::string& name) {
  const auto it = streams.joints.find(name);
  if (it == streams.joints.end() || it->second.empty()) {
    throw std::invalid_argument("joint '" + name + "' has no position in any JointState message");
  }
  return it->second;
}

// All joints at t (as recorded, double), or nothing if one has no value within tolerance.
std::optional<std::vector<double>> stateAt(const EpisodeStreams& streams,
                                           const std::vector<std::string>& joints, int64_t t,
                                           const StepGrid& grid, int64_t tolerance_ns) {
  std::vector<double> state;
  state.reserve(joints.size());
  for (const auto& name : joints) {
    const auto value = joint(streams, name).at(t, grid.state_sync, tolerance_ns);
    if (!value) return std::nullopt;
    state.push_back(*value);
  }
  return state;
}

std::vector<float> toFloat(const std::vector<double>& values) {
  return std::vector<float>(values.begin(), values.end());
}

}  // namespace

AssembledEpisode assembleEpisode(EpisodeStreams& streams, const StepGrid& grid) {
  if (!(grid.rate_hz > 0)) throw std::invalid_argument("action rate must be positive");
  if (grid.state_joints.empty()) throw std::invalid_argument("no state joints selected");
  for (auto& [name, series] : streams.joints) series.finalize();
  const int64_t tolerance_ns = std::llround(grid.tolerance_s * 1e9);
  const double period_ns = 1e9 / grid.rate_hz;

  int64_t t0 = 0, t_end = 0;
  if (grid.derive_actions) {
    if (grid.action_joints.empty()) throw std::invalid_argument("no joints to derive actions from");
    bool first = true;
    for (const auto& name : grid.state_joints) {
      const ScalarSeries& s = joint(streams, name);
      t0 = first ? s.firstTime() : std::max(t0, s.firstTime());
      t_end = first ? s.lastTime() : std::min(t_end, s.lastTime());
      first = false;
    }
    for (const auto& name : grid.action_joints) joint(streams, name);
  } else {
    if (streams.action_times.empty()) throw std::invalid_argument("episode has no action message");
    t0 = streams.action_times.front();
    t_end = streams.action_times.back();
  }
  AssembledEpisode out;
  if (t_end < t0) return out;
  const auto steps = static_cast<uint32_t>(
      std::floor((static_cast<double>(t_end - t0) + static_cast<double>(tolerance_ns)) /
                 period_ns) +
      1);
  const auto timeOf = [&](uint32_t k) { return t0 + std::llround(k * period_ns); };
  // Deriving needs the state one step later, so the grid's last point is not a sample.
  const uint32_t samples = grid.derive_actions ? steps - 1 : steps;
  for (uint32_t k = 0; k < samples; ++k) {
    const int64_t t = timeOf(k);
    const auto image = nearestIndex(streams.image_times, t, tolerance_ns);
    auto state = stateAt(streams, grid.state_joints, t, grid, tolerance_ns);
    std::optional<std::vector<float>> action;
    if (grid.derive_actions) {
      const auto now = stateAt(streams, grid.action_joints, t, grid, tolerance_ns);
      const auto next = stateAt(streams, grid.action_joints, timeOf(k + 1), grid, tolerance_ns);
      if (now && next) {
        // The difference of the float states, as the samples hold them.
        const std::vector<float> a = toFloat(*now), b = toFloat(*next);
        action.emplace(a.size());
        for (size_t j = 0; j < a.size(); ++j) {
          (*action)[j] = static_cast<float>((b[j] - a[j]) * grid.rate_hz);
        }
      }
    } else if (const auto a = nearestIndex(streams.action_times, t, tolerance_ns)) {
      action = streams.actions[*a];
    }
    if (!image || !state || !action) {
      ++out.steps_unsynced;
      continue;
    }
    Sample sample;
    sample.id.step = k;
    sample.obs.image = streams.images[*image];
    sample.obs.state = toFloat(*state);
    sample.action = std::move(*action);
    if (streams.object_poses) {
      sample.scene_state.objects = streams.object_poses->posesAt(t, tolerance_ns);
      sample.scene_state.joint_positions = std::move(*state);
    }
    out.samples.push_back(std::move(sample));
  }
  return out;
}

}  // namespace ftncfm::ingest
