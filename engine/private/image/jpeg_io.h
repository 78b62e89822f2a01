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
#include <vector>

#include "image/image_data.h"

namespace wrinkle::jpeg {

/// Whether decode() takes these bytes (a JPEG whose frame header says 8 bits, 1 or 3 components).
bool decodable(std::span<const std::byte> bytes);

/// Decodes a whole JPEG held in memory to U8 grey or RGB. A file that ends early is an error
/// (libjpeg would fill the rest with grey and only warn); other warnings are dropped. Errors are
/// one line without a name: the caller starts the message with the file's or image's name.
Result<ImageData> decode(std::span<const std::byte> bytes);

/// The same texels as decode() of a 3-component JPEG, as RGBA with alpha 255, written into `rows`
/// (row y at y * pitch) for an image of width x height (its frame header's, which the decode
/// checks), through libjpeg-turbo's RGBA output (the same colour conversion as its RGB output).
Status decodeRgba(std::span<const std::byte> bytes, int width, int height, std::byte* rows,
                  std::size_t pitch);

/// The bytes for OpenImageIO's JPEG reader with every APP13 segment (Photoshop's IPTC records)
/// turned into APP15, which OIIO saves but never parses: OIIO 2.4's IPTC parser reads past the end
/// of a malformed record (a heap overflow fuzz_image found; tests/fuzz/regressions/fuzz_image).
/// The APP13 segments are the ones libjpeg itself finds, read the way OIIO's reader reads (stray
/// bytes, fill bytes and false markers between segments, markers in and between scans included);
/// only each marker's code byte changes, so libjpeg walks the new bytes segment for segment as the
/// old. Empty when there is no APP13 (use the bytes as they are); an Error where a code could not
/// be placed (never seen: a guard).
Result<std::vector<std::byte>> withoutIptc(std::span<const std::byte> bytes);

}  // namespace wrinkle::jpeg
