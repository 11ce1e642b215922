// The one image resize of the project: ingest makes training images with it and closed-loop
// evaluation feeds policies camera frames made the same way, so both see identical pixels.
#pragma once

#include "ftncfm_core/sample.h"

namespace ftncfm {

// Area averaging when shrinking in both directions, bilinear otherwise; the same size returns a copy.
// Throws std::invalid_argument on a non-positive size or a buffer that does not match the image.
Image resizeImage(const Image& image, int width, int height);

}  // namespace ftncfm
