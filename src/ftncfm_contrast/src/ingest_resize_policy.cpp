#include "ftncfm_contrast/ingest_resize_policy.h"

#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace ftncfm {
namespace sim {

Image ingestResize(const Image& image, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("ingestResize: non-positive size");
  if (image.width == width && image.height == height) return image;
  if (image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw std::invalid_argument("ingestResize: image buffer does not match its size");
  const cv::Mat in(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.resize(static_cast<size_t>(width) * height * 3);
  cv::Mat resized(height, width, CV_8UC3, out.rgb.data());
  const bool shrinking = width <= image.width && height <= image.height;  // as ingest decides
  cv::resize(in, resized, cv::Size(width, height), 0, 0,
             shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

IngestResizePolicy::IngestResizePolicy(std::unique_ptr<Policy> inner, int width, int height)
    : inner_(std::move(inner)), width_(width), height_(height) {
  if (!inner_) throw std::invalid_argument("IngestResizePolicy: no inner policy");
}

std::vector<float> IngestResizePolicy::act(const Observation& obs) {
  if (obs.image.empty()) return inner_->act(obs);
  Observation resized = obs;
  resized.image = ingestResize(obs.image, width_, height_);
  return inner_->act(resized);
}

}  // namespace sim
}  // namespace ftncfm
