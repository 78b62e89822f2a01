// What compareImages (image_compare.cpp) and compareImagesWithImageIo (image_data.cpp) both check
// before comparing. Internal: not part of the engine's API.
#pragma once

#include "image/image_data.h"

namespace wrinkle {

/// Both images of one size, channel count and pixel type, each holding its bytes.
Status checkComparable(const ImageData& a, const ImageData& b);

}  // namespace wrinkle
