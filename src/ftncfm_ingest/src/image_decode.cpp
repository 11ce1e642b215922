#include "ftncfm_ingest/image_decode.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

struct RawLayout {
  int channels;
  int to_rgb;  // cv::cvtColor code, or -1 for a plain copy
};

RawLayout rawLayout(const std::string& encoding) {
  if (encoding == "rgb8") return {3, -1};
  if (encoding == "bgr8") return {3, cv::COLOR_BGR2RGB};
  if (encoding == "rgba8") return {4, cv::COLOR_RGBA2RGB};
  if (encoding == "bgra8") return {4, cv::COLOR_BGRA2RGB};
  if (encoding == "mono8") return {1, cv::COLOR_GRAY2RGB};
  throw std::invalid_argument("unsupported image encoding '" + encoding +
                              "' (supported: rgb8, bgr8, rgba8, bgra8, mono8)");
}

Image fromRgbMat(const cv::Mat& rgb) {
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.rgb.resize(static_cast<size_t>(rgb.cols) * rgb.rows * 3);
  const size_t row_bytes = static_cast<size_t>(rgb.cols) * 3;
  for (int y = 0; y < rgb.rows; ++y) {
    std::memcpy(image.rgb.data() + y * row_bytes, rgb.ptr(y), row_bytes);
  }
  return image;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

}  // namespace

Image decodeRawImage(const std::string& encoding, uint32_t width, uint32_t height, uint32_t step,
                     const uint8_t* data, size_t size) {
  const RawLayout layout = rawLayout(encoding);
  if (width == 0 || height == 0) throw std::invalid_argument("image is empty (0 pixels)");
  const size_t row_bytes = static_cast<size_t>(width) * layout.channels;
  if (step < row_bytes || size != static_cast<size_t>(step) * height) {
    throw std::invalid_argument("image data is " + std::to_string(size) + " bytes, but " +
                                std::to_string(width) + "x" + std::to_string(height) + " " +
                                encoding + " with step " + std::to_string(step) + " needs " +
                                std::to_string(static_cast<size_t>(step) * height) +
                                " (and step >= " + std::to_string(row_bytes) + ")");
  }
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC(layout.channels),
                     const_cast<uint8_t*>(data), step);
  if (layout.to_rgb < 0) return fromRgbMat(view);
  cv::Mat rgb;
  cv::cvtColor(view, rgb, layout.to_rgb);
  return fromRgbMat(rgb);
}

Image decodeCompressedImage(const std::string& format, const uint8_t* data, size_t size) {
  const bool jpeg = size >= 2 && data[0] == 0xFF && data[1] == 0xD8;
  const bool png =
      size >= 4 && data[0] == 0x89 && data[1] == 'P' && data[2] == 'N' && data[3] == 'G';
  if (!jpeg && !png) {
    throw std::invalid_argument("compressed image (format '" + format +
                                "') is neither JPEG (FF D8) nor PNG (89 50 4E 47)");
  }
  // image_transport writes "<source encoding>; <codec> compressed <file encoding>".
  std::string source = trim(format.substr(0, format.find(';')));
  std::string packed;
  const auto compressed = format.find("compressed");
  if (compressed != std::string::npos) packed = trim(format.substr(compressed + 10));
  const bool mono = source == "mono8" || packed == "mono8";
  const cv::Mat buffer(1, static_cast<int>(size), CV_8UC1, const_cast<uint8_t*>(data));
  const cv::Mat decoded = cv::imdecode(buffer, mono ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (decoded.empty()) {
    throw std::invalid_argument(std::string("cannot decode the ") + (jpeg ? "JPEG" : "PNG") +
                                " data (format '" + format + "', " + std::to_string(size) +
                                " bytes): corrupt or truncated");
  }
  cv::Mat rgb;
  if (mono) {
    cv::cvtColor(decoded, rgb, cv::COLOR_GRAY2RGB);
  } else if (packed == "rgb8") {
    rgb = decoded;  // the file holds RGB in its BGR slots, so imdecode's "BGR" is RGB already
  } else {
    cv::cvtColor(decoded, rgb, cv::COLOR_BGR2RGB);
  }
  return fromRgbMat(rgb);
}

}  // namespace ftncfm::ingest
