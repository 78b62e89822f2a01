// What an encoded PNG or JPEG holds (size, channels, bits), read from its header without decoding
// it and without OpenImageIO: `wrinkle info` reports the textures a render would decode, and
// loading OIIO alone costs ~0.4 s.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "core/error.h"

namespace wrinkle {

enum class ImageFormat { Png, Jpeg };

struct ImageHeader {
  ImageFormat format = ImageFormat::Png;
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 grey, 2 grey + alpha, 3 RGB (or YCbCr JPEG), 4 RGBA (or CMYK JPEG)
  int bits = 8;      // per channel
};

/// The format from the first bytes: PNG (its 8-byte signature) or JPEG (FF D8 FF); nullopt for
/// anything else.
std::optional<ImageFormat> sniffImageFormat(std::span<const std::byte> bytes);

/// The PNG IHDR chunk or the first JPEG frame header (SOFn); nullopt when the bytes are neither
/// format or the header is cut off or malformed.
std::optional<ImageHeader> readImageHeader(std::span<const std::byte> bytes);

/// The largest side wrinkle decodes: a texture's limit on lavapipe and most GPUs
/// (maxImageDimension2D), and bake's kMaxBakeSize.
constexpr int kMaxImageSide = 16384;

/// What decoding the image would claim, from its header alone: refused when a side is beyond
/// kMaxImageSide or the decoded pixels beyond the memory budget (core/memory_budget.h), naming
/// `nameForErrors`. Bytes that are not a PNG or JPEG header pass (the decoder reports them).
Status checkImageClaim(std::span<const std::byte> head, const std::string& nameForErrors);

/// "PNG" or "JPEG".
const char* imageFormatName(ImageFormat format);

}  // namespace wrinkle
