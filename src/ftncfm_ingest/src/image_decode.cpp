#include "ftncfm_ingest/image_decode.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <stdexcept>

namespace ftncfm::ingest {
namespace {

struct RawLayout {
  int channels;
  int depth;   // CV_8U or CV_16U
  int to_rgb;  // cv::cvtColor code, or -1 for a plain copy
};

// Encodings that hold distances, disparities or other single-channel measurements, not what a
// colour camera sees: V must be the colour camera, so these are refused rather than shown as grey.
bool isMeasurementEncoding(const std::string& encoding) {
  static const char* kMeasurement[] = {"16UC1", "16SC1", "32FC1", "32SC1", "64FC1", "8SC1",
                                       "8UC1",  "16UC2", "32FC2", "32FC3", "32FC4"};
  for (const char* name : kMeasurement) {
    if (encoding == name) return true;
  }
  return false;
}

RawLayout rawLayout(const std::string& encoding) {
  if (encoding == "rgb8") return {3, CV_8U, -1};
  if (encoding == "bgr8") return {3, CV_8U, cv::COLOR_BGR2RGB};
  if (encoding == "rgba8") return {4, CV_8U, cv::COLOR_RGBA2RGB};
  if (encoding == "bgra8") return {4, CV_8U, cv::COLOR_BGRA2RGB};
  if (encoding == "mono8") return {1, CV_8U, cv::COLOR_GRAY2RGB};
  // 16-bit intensities: scaled to 8 bits (x / 257, so 65535 -> 255).
  if (encoding == "rgb16") return {3, CV_16U, -1};
  if (encoding == "bgr16") return {3, CV_16U, cv::COLOR_BGR2RGB};
  if (encoding == "rgba16") return {4, CV_16U, cv::COLOR_RGBA2RGB};
  if (encoding == "bgra16") return {4, CV_16U, cv::COLOR_BGRA2RGB};
  if (encoding == "mono16") return {1, CV_16U, cv::COLOR_GRAY2RGB};
  if (isMeasurementEncoding(encoding)) {
    throw std::invalid_argument("image encoding '" + encoding +
                                "' is a depth or measurement image, not a colour camera image: "
                                "point image_topic at the colour camera");
  }
  if (encoding.rfind("bayer_", 0) == 0) {
    throw std::invalid_argument("image encoding '" + encoding +
                                "' is a raw Bayer mosaic: debayer it first (image_proc's "
                                "image_color topic) and ingest that");
  }
  throw std::invalid_argument("unsupported image encoding '" + encoding +
                              "' (supported: rgb8, bgr8, rgba8, bgra8, mono8, rgb16, bgr16, "
                              "rgba16, bgra16, mono16)");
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

// A few kilobytes of PNG or JPEG can claim a picture of gigabytes: the size in the file's header
// is checked before anything is decoded. 2^25 pixels is more than an 8K camera gives.
constexpr uint64_t kMaxCompressedPixels = uint64_t{1} << 25;

uint32_t bigEndian(const uint8_t* p, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// Width x height from a PNG IHDR or a JPEG start-of-frame marker; 0 when not found (then the
// decoder itself will refuse the data).
uint64_t headerPixels(const uint8_t* data, size_t size, bool png) {
  if (png) return size >= 24 ? uint64_t{bigEndian(data + 16, 4)} * bigEndian(data + 20, 4) : 0;
  size_t at = 2;
  while (at + 4 <= size && data[at] == 0xFF) {
    const uint8_t marker = data[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD9)) {  // markers without a length
      at += 2;
      continue;
    }
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
                       marker != 0xCC;
    if (frame) {
      return at + 9 <= size ? uint64_t{bigEndian(data + at + 5, 2)} * bigEndian(data + at + 7, 2)
                            : 0;
    }
    at += 2 + bigEndian(data + at + 2, 2);
  }
  return 0;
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
  const size_t row_bytes =
      static_cast<size_t>(width) * layout.channels * (layout.depth == CV_16U ? 2 : 1);
  if (step < row_bytes || size != static_cast<size_t>(step) * height) {
    throw std::invalid_argument("image data is " + std::to_string(size) + " bytes, but " +
                                std::to_string(width) + "x" + std::to_string(height) + " " +
                                encoding + " with step " + std::to_string(step) + " needs " +
                                std::to_string(static_cast<size_t>(step) * height) +
                                " (and step >= " + std::to_string(row_bytes) + ")");
  }
  cv::Mat view(static_cast<int>(height), static_cast<int>(width),
               CV_MAKETYPE(layout.depth, layout.channels), const_cast<uint8_t*>(data), step);
  if (layout.depth == CV_16U) {
    // ROS 16-bit images are little-endian on every platform this runs on (is_bigendian = 0).
    cv::Mat eight;
    view.convertTo(eight, CV_8U, 1.0 / 257.0);
    view = eight;
  }
  if (layout.to_rgb < 0) return fromRgbMat(view);
  cv::Mat rgb;
  cv::cvtColor(view, rgb, layout.to_rgb);
  return fromRgbMat(rgb);
}

Image decodeCompressedImage(const std::string& format, const uint8_t* data, size_t size) {
  // compressed_depth_image_transport: "<encoding>; compressedDepth [png|rvl]", a depth map.
  if (format.find("compressedDepth") != std::string::npos) {
    throw std::invalid_argument("compressed image format '" + format +
                                "' is a depth map (compressedDepth), not a colour camera image: "
                                "point compressed_image_topic at the colour camera");
  }
  // image_transport writes "<source encoding>; <codec> compressed <file encoding>".
  std::string source = trim(format.substr(0, format.find(';')));
  std::string packed;
  const auto compressed = format.find("compressed");
  if (compressed != std::string::npos) packed = trim(format.substr(compressed + 10));
  if (isMeasurementEncoding(source) || isMeasurementEncoding(packed)) {
    throw std::invalid_argument("compressed image format '" + format +
                                "' holds a depth or measurement image (" +
                                (isMeasurementEncoding(source) ? source : packed) +
                                "), not a colour camera image: point compressed_image_topic at "
                                "the colour camera");
  }
  const bool jpeg = size >= 2 && data[0] == 0xFF && data[1] == 0xD8;
  const bool png =
      size >= 4 && data[0] == 0x89 && data[1] == 'P' && data[2] == 'N' && data[3] == 'G';
  if (!jpeg && !png) {
    // Name the codec the format claims (e.g. "rgb8; qoi compressed rgb8" or plain "qoi").
    std::string codec = format.find(';') == std::string::npos
                            ? trim(format)
                            : trim(format.substr(format.find(';') + 1));
    if (codec.find(' ') != std::string::npos) codec = codec.substr(0, codec.find(' '));
    const bool claims_known = codec.empty() || codec == "jpeg" || codec == "jpg" || codec == "png";
    throw std::invalid_argument(
        "compressed image (format '" + format + "') is neither JPEG (FF D8) nor PNG (89 50 4E 47)" +
        (claims_known ? std::string()
                      : ": codec '" + codec + "' is not supported (JPEG and PNG are)"));
  }
  const uint64_t pixels = headerPixels(data, size, png);
  if (pixels > kMaxCompressedPixels) {
    throw std::invalid_argument(std::string(jpeg ? "JPEG" : "PNG") + " header (format '" + format +
                                "') claims " + std::to_string(pixels) + " pixels, more than " +
                                std::to_string(kMaxCompressedPixels) + ": corrupt");
  }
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
