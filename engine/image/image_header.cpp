// PNG: signature, then IHDR (PNG specification 11.2.2). JPEG: markers up to the first start of
// frame (ITU T.81 B.2.2), skipping the segments before it (APPn, DQT, DHT...) by their lengths.
#include "image/image_header.h"

#include <cstdint>
#include <initializer_list>

#include "core/memory_budget.h"

namespace wrinkle {
namespace {

unsigned byteAt(std::span<const std::byte> b, std::size_t i) {
  return std::to_integer<unsigned>(b[i]);
}

std::uint32_t bigEndian32(std::span<const std::byte> b, std::size_t i) {
  return (std::uint32_t(byteAt(b, i)) << 24) | (std::uint32_t(byteAt(b, i + 1)) << 16) |
         (std::uint32_t(byteAt(b, i + 2)) << 8) | std::uint32_t(byteAt(b, i + 3));
}

unsigned bigEndian16(std::span<const std::byte> b, std::size_t i) {
  return (byteAt(b, i) << 8) | byteAt(b, i + 1);
}

bool startsWith(std::span<const std::byte> bytes, std::initializer_list<unsigned> magic) {
  if (bytes.size() < magic.size()) return false;
  std::size_t i = 0;
  for (unsigned m : magic) {
    if (byteAt(bytes, i++) != m) return false;
  }
  return true;
}

std::optional<ImageHeader> pngHeader(std::span<const std::byte> b) {
  // Signature (8), IHDR length (4) and type (4), width, height, bit depth, colour type.
  if (b.size() < 26 || bigEndian32(b, 12) != 0x49484452u) return std::nullopt;
  ImageHeader h;
  h.format = ImageFormat::Png;
  const std::uint32_t width = bigEndian32(b, 16), height = bigEndian32(b, 20);
  if (width == 0 || height == 0 || width > 0x7FFFFFFFu || height > 0x7FFFFFFFu) return std::nullopt;
  h.width = int(width);
  h.height = int(height);
  h.bits = int(byteAt(b, 24));
  switch (byteAt(b, 25)) {
    case 0:
      h.channels = 1;
      break;
    case 2:
      h.channels = 3;
      break;
    case 3:
      h.channels = 3;  // palette: RGB once expanded
      h.bits = 8;
      break;
    case 4:
      h.channels = 2;
      break;
    case 6:
      h.channels = 4;
      break;
    default:
      return std::nullopt;
  }
  return h;
}

std::optional<ImageHeader> jpegHeader(std::span<const std::byte> b) {
  std::size_t at = 2;  // after SOI
  while (at + 4 <= b.size()) {
    if (byteAt(b, at) != 0xFF) return std::nullopt;
    const unsigned marker = byteAt(b, at + 1);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    const unsigned length = bigEndian16(b, at + 2);
    if (length < 2) return std::nullopt;
    // SOF0-SOF15 except DHT (C4), JPG (C8) and DAC (CC): precision, height, width, components.
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (at + 10 > b.size() || length < 8) return std::nullopt;
      ImageHeader h;
      h.format = ImageFormat::Jpeg;
      h.bits = int(byteAt(b, at + 4));
      h.height = int(bigEndian16(b, at + 5));
      h.width = int(bigEndian16(b, at + 7));
      h.channels = int(byteAt(b, at + 9));
      if (h.width == 0 || h.height == 0 || h.channels == 0) return std::nullopt;
      return h;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // end or scan before any frame
    at += 2 + length;
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageFormat> sniffImageFormat(std::span<const std::byte> bytes) {
  if (startsWith(bytes, {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A})) return ImageFormat::Png;
  if (startsWith(bytes, {0xFF, 0xD8, 0xFF})) return ImageFormat::Jpeg;
  return std::nullopt;
}

std::optional<ImageHeader> readImageHeader(std::span<const std::byte> bytes) {
  const std::optional<ImageFormat> format = sniffImageFormat(bytes);
  if (!format) return std::nullopt;
  return *format == ImageFormat::Png ? pngHeader(bytes) : jpegHeader(bytes);
}

const char* imageFormatName(ImageFormat format) {
  return format == ImageFormat::Png ? "PNG" : "JPEG";
}

Status checkImageClaim(std::span<const std::byte> head, const std::string& nameForErrors) {
  const std::optional<ImageHeader> h = readImageHeader(head);
  if (!h) return {};
  const std::string what = nameForErrors + ": a " + imageFormatName(h->format) + " of " + std::to_string(h->width) +
                           "x" + std::to_string(h->height);
  if (h->width > kMaxImageSide || h->height > kMaxImageSide)
    return Error{what + " is more than the " + std::to_string(kMaxImageSide) +
                 " pixels per side wrinkle decodes (refused before decoding)"};
  // Decoded as stored, then expanded to four channels for a texture.
  const std::uint64_t bytes = std::uint64_t(h->width) * std::uint64_t(h->height) * 4 * std::uint64_t((h->bits + 7) / 8);
  return checkMemoryClaim(what, bytes);
}

}  // namespace wrinkle
