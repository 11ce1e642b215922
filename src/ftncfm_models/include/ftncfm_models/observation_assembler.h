// Observations from live streams, for a policy running on topics (policy_node): camera images and
// joint states arrive separately, each with its stamp, the instruction once (latched). Torch-free,
// ROS-free: stamps are nanoseconds, joint states are name/position lists.
//
// Two ways to pair them:
//  - by stamp (lockstep with the simulator, which stamps the image and the joint states of one
//    step alike): takeComplete() gives each stamp's observation once, when its image, its joint
//    state and the instruction are all known;
//  - newest of each (a robot, whose camera and joint states have their own clocks): latest().
// The state is the joint positions in the checkpoint's state order, looked up by name and cast to
// float as SimEnv::state() and ingest make it, so a policy sees the numbers it was trained on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"

namespace ftncfm::models {

struct StampedObservation {
  uint64_t stamp_ns = 0;
  Observation observation;
};

class ObservationAssembler {
 public:
  // state_names: the checkpoint's state order (ModelMetadata::state_names), not empty.
  // max_pending: images and states kept per stream while their partner is missing (oldest dropped).
  explicit ObservationAssembler(std::vector<std::string> state_names, size_t max_pending = 16);

  void setInstruction(const std::string& instruction);
  void addImage(uint64_t stamp_ns, Image image);
  // Throws std::invalid_argument naming the joint when a state joint is missing, or on a names /
  // positions size mismatch.
  void addJointState(uint64_t stamp_ns, const std::vector<std::string>& names,
                     const std::vector<double>& positions);

  // The oldest stamp that has image, state and instruction; it and everything older are dropped,
  // so every stamp is acted on at most once. A stamp older than the last one taken means the
  // source restarted (a new episode's clock): everything older is forgotten and pairing restarts.
  std::optional<StampedObservation> takeComplete();
  // The newest image with the newest state (stamp: the newer of the two); nullopt until both and
  // the instruction have arrived.
  std::optional<StampedObservation> latest() const;

  const std::vector<std::string>& stateNames() const { return state_names_; }

 private:
  void restartIfOlder(uint64_t stamp_ns);
  template <typename T>
  void keep(std::map<uint64_t, T>& pending, uint64_t stamp_ns, T value);

  std::vector<std::string> state_names_;
  size_t max_pending_;
  std::optional<std::string> instruction_;
  std::map<uint64_t, Image> images_;
  std::map<uint64_t, std::vector<float>> states_;
  std::optional<uint64_t> last_taken_;
};

}  // namespace ftncfm::models
