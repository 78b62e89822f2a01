// PNG through libpng, without OpenImageIO: every render, golden image and normal map is a PNG,
// and loading OIIO costs ~0.4 s (image_io_module.h). Internal to image_data.cpp.
//
// Reads as OpenImageIO 2.4 does (same values for the same file): palette expanded to RGB, grey
// below 8 bits expanded to 8, a tRNS chunk turned into an alpha channel, 16-bit samples kept as 16,
// no gamma conversion, alpha as stored (unassociated). Writes as image_data.cpp asked of OIIO:
// 8 or 16 bits, grey / grey + alpha / RGB / RGBA by channel count, no interlace, and no colour
// chunk (sRGB, gAMA, iCCP), as OIIO writes none for an ImageSpec without a colour
// space.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

#include "image/image_data.h"

namespace wrinkle::png {

/// Decodes a whole PNG held in memory. Errors say what is wrong (truncated, corrupt chunk, ...)
/// in one line, without a name: the caller starts the message with the file's or image's name.
Result<ImageData> decode(std::span<const std::byte> bytes);

/// Writes `image` (U8 or U16, 1 to 4 channels: checked by the caller) to `path`.
Status writeFile(const std::filesystem::path& path, const ImageData& image);

}  // namespace wrinkle::png
