#include "ftncfm_core/image_resize.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ftncfm {

Image resizeImage(const Image& image, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("resize to a non-positive size");
  if (image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("resize: image buffer does not match its size");
  }
  if (image.width == width && image.height == height) return image;
  const cv::Mat in(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.resize(static_cast<size_t>(width) * height * 3);
  cv::Mat resized(height, width, CV_8UC3, out.rgb.data());
  const bool shrinking = width <= image.width && height <= image.height;
  cv::resize(in, resized, cv::Size(width, height), 0, 0,
             shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

}  // namespace ftncfm
