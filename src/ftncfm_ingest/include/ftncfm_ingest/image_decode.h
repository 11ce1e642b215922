// Decoding of recorded camera images into the RGB layout of ftncfm::Image, and resizing to the
// model's input. Throws std::invalid_argument describing the problem; callers add bag/topic/time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ftncfm_core/image_resize.h"  // resizeImage, shared with evaluation
#include "ftncfm_core/sample.h"

namespace ftncfm::ingest {

// sensor_msgs/Image: rgb8, bgr8, rgba8, bgra8, mono8. `step` is the row length in bytes.
Image decodeRawImage(const std::string& encoding, uint32_t width, uint32_t height, uint32_t step,
                     const uint8_t* data, size_t size);

// sensor_msgs/CompressedImage. The codec is detected from the content (JPEG FF D8, PNG 89 50 4E
// 47), not trusted from `format`. `format` ("rgb8; jpeg compressed bgr8", image_transport's
// convention) says the channel order inside the file ("compressed bgr8": normal file colors;
// "compressed rgb8": red and blue swapped in the file) and mono sources; "" or "jpeg" = normal.
Image decodeCompressedImage(const std::string& format, const uint8_t* data, size_t size);

}  // namespace ftncfm::ingest
