#include "ftncfm_models/observation_assembler.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace ftncfm::models {

ObservationAssembler::ObservationAssembler(std::vector<std::string> state_names,
                                           size_t max_pending)
    : state_names_(std::move(state_names)), max_pending_(max_pending) {
  if (state_names_.empty())
    throw std::invalid_argument("ObservationAssembler: the checkpoint names no state joints");
  if (max_pending_ == 0) throw std::invalid_argument("ObservationAssembler: max_pending is 0");
}

void ObservationAssembler::setInstruction(const std::string& instruction) {
  instruction_ = instruction;
}

void ObservationAssembler::restartIfOlder(uint64_t stamp_ns) {
  if (last_taken_ && stamp_ns < *last_taken_) {
    images_.clear();
    states_.clear();
    last_taken_.reset();
  }
}

template <typename T>
void ObservationAssembler::keep(std::map<uint64_t, T>& pending, uint64_t stamp_ns, T value) {
  restartIfOlder(stamp_ns);
  if (last_taken_ && stamp_ns == *last_taken_) return;  // that stamp was acted on already
  pending[stamp_ns] = std::move(value);
  while (pending.size() > max_pending_) pending.erase(pending.begin());
}

void ObservationAssembler::addImage(uint64_t stamp_ns, Image image) {
  keep(images_, stamp_ns, std::move(image));
}

void ObservationAssembler::addJointState(uint64_t stamp_ns, const std::vector<std::string>& names,
                                         const std::vector<double>& positions) {
  if (names.size() != positions.size())
    throw std::invalid_argument("joint state with " + std::to_string(names.size()) +
                                " names and " + std::to_string(positions.size()) + " positions");
  std::vector<float> state;
  state.reserve(state_names_.size());
  for (const std::string& joint : state_names_) {
    size_t i = 0;
    while (i < names.size() && names[i] != joint) ++i;
    if (i == names.size())
      throw std::invalid_argument("joint state lacks joint '" + joint +
                                  "' of the checkpoint's state");
    state.push_back(static_cast<float>(positions[i]));
  }
  keep(states_, stamp_ns, std::move(state));
}

std::optional<StampedObservation> ObservationAssembler::takeComplete() {
  if (!instruction_) return std::nullopt;
  for (auto image = images_.begin(); image != images_.end(); ++image) {
    const auto state = states_.find(image->first);
    if (state == states_.end()) continue;
    StampedObservation out;
    out.stamp_ns = image->first;
    out.observation.image = std::move(image->second);
    out.observation.state = std::move(state->second);
    out.observation.instruction = *instruction_;
    images_.erase(images_.begin(), std::next(image));
    states_.erase(states_.begin(), std::next(state));
    last_taken_ = out.stamp_ns;
    return out;
  }
  return std::nullopt;
}

std::optional<StampedObservation> ObservationAssembler::latest() const {
  if (!instruction_ || images_.empty() || states_.empty()) return std::nullopt;
  StampedObservation out;
  const auto& image = *images_.rbegin();
  const auto& state = *states_.rbegin();
  out.stamp_ns = std::max(image.first, state.first);
  out.observation.image = image.second;
  out.observation.state = state.second;
  out.observation.instruction = *instruction_;
  return out;
}

}  // namespace ftncfm::models
