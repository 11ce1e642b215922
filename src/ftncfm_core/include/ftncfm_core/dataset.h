// An in-memory data set: the samples of many episodes plus what every consumer needs to use
// them (joint/action names, scene specs for rebuilding, the train/validation split).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"

namespace ftncfm {

struct Dataset {
  std::vector<Sample> samples;            // ordered by (bag, episode, step)
  std::vector<std::string> state_names;   // meaning of Observation::state entries (joint names)
  std::vector<std::string> action_names;  // meaning of Sample::action entries
  double control_rate_hz = 0.0;           // action rate the samples were synchronized at
  // Scene spec (JSON text) per episode, keyed by "bag/episode"; only rebuildable episodes have one.
  std::map<std::string, std::string> scene_specs;
  // Indices into samples; validation holds whole held-out episodes of each task (docs/algorithm.md,
  // Data).
  std::vector<size_t> train_indices;
  std::vector<size_t> validation_indices;
};

}  // namespace ftncfm
