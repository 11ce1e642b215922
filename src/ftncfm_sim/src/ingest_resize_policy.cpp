#include "ftncfm_sim/ingest_resize_policy.h"

#include "ftncfm_core/image_resize.h"

#include <stdexcept>
#include <utility>

namespace ftncfm {
namespace sim {

IngestResizePolicy::IngestResizePolicy(std::unique_ptr<Policy> inner, int width, int height)
    : inner_(std::move(inner)), width_(width), height_(height) {
  if (!inner_) throw std::invalid_argument("IngestResizePolicy: no inner policy");
}

std::vector<float> IngestResizePolicy::act(const Observation& obs) {
  if (obs.image.empty()) return inner_->act(obs);
  Observation resized = obs;
  resized.image = resizeImage(obs.image, width_, height_);
  return inner_->act(resized);
}

}  // namespace sim
}  // namespace ftncfm
