#include "ftncfm_core/sample.h"

#include <stdexcept>
#include <tuple>

namespace ftncfm {

std::string SampleId::str() const {
  return bag + "/" + std::to_string(episode) + "/" + std::to_string(step);
}

SampleId SampleId::parse(const std::string& text) {
  const auto last = text.rfind('/');
  const auto mid = last == std::string::npos || last == 0 ? std::string::npos
                                                          : text.rfind('/', last - 1);
  if (mid == std::string::npos || mid == 0) {
    throw std::invalid_argument("sample id '" + text + "' is not of the form bag/episode/step");
  }
  SampleId id;
  id.bag = text.substr(0, mid);
  try {
    size_t used = 0;
    const std::string episode = text.substr(mid + 1, last - mid - 1);
    const std::string step = text.substr(last + 1);
    id.episode = static_cast<uint32_t>(std::stoul(episode, &used));
    if (used != episode.size()) throw std::invalid_argument("episode");
    id.step = static_cast<uint32_t>(std::stoul(step, &used));
    if (used != step.size()) throw std::invalid_argument("step");
  } catch (const std::exception&) {
    throw std::invalid_argument("sample id '" + text + "' has a non-numeric episode or step");
  }
  return id;
}

bool SampleId::operator<(const SampleId& o) const {
  return std::tie(bag, episode, step) < std::tie(o.bag, o.episode, o.step);
}

}  // namespace ftncfm
