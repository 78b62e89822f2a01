// ImageData::make on huge pages (core/huge_pages.h), for the large images the engine fills at
// once: decoded textures, readbacks. A 2048^2 RGB texture is 12 MB of fresh pages, ~5 ms per MB
// in 4 KiB faults here; one fault per 2 MiB with huge pages. Internal.
#pragma once

#include "core/huge_pages.h"
#include "image/image_data.h"

namespace wrinkle {

/// As ImageData::make (zeroed pixels), with the pixels on huge pages from 2 MiB up.
inline ImageData makeImageOnHugePages(int width, int height, int channels, PixelType type) {
  ImageData image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.type = type;
  reserveHuge(image.pixels, image.byteSize());
  image.pixels.resize(image.byteSize());
  return image;
}

}  // namespace wrinkle
