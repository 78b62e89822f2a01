// JPEG through libjpeg (libjpeg-turbo, the library OpenImageIO itself decodes JPEG with), without
// OpenImageIO: glTF textures are PNG or JPEG, and loading OIIO costs ~0.4 s (image_io_module.h).
// Internal to image_data.cpp.
//
// Only what decodes to the same texels as OpenImageIO 2.4 gives is taken: 8-bit baseline or
// progressive files of one component (grey) or three (YCbCr or RGB, decoded to RGB) with
// libjpeg's default decoding (accurate integer IDCT, smooth chroma upsampling), which is what OIIO
// asks for. CMYK / YCCK and 12-bit files are left to OIIO.
#pragma once

#include <cstddef>
#include <span>

#include "image/image_data.h"

namespace wrinkle::jpeg {

/// Whether decode() takes these bytes (a JPEG whose frame header says 8 bits, 1 or 3 components).
bool decodable(std::span<const std::byte> bytes);

/// Decodes a whole JPEG held in memory to U8 grey or RGB. A file that ends early is an error
/// (libjpeg would fill the rest with grey and only warn); other warnings are dropped. Errors are
/// one line without a name: the caller starts the message with the file's or image's name.
Result<ImageData> decode(std::span<const std::byte> bytes);

}  // namespace wrinkle::jpeg
