// CPU-side pixel data and image files (OpenImageIO).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "error.h"

namespace wrinkle {

enum class PixelType { U8, U16, F32 };

std::size_t pixelTypeSize(PixelType type);

/// Tightly packed pixels, row 0 at the top of the image, channels interleaved.
struct ImageData {
  int width = 0;
  int height = 0;
  int channels = 0;
  PixelType type = PixelType::U8;
  std::vector<std::byte> pixels;

  std::size_t rowBytes() const { return std::size_t(width) * channels * pixelTypeSize(type); }
  std::size_t byteSize() const { return rowBytes() * std::size_t(height); }
  /// Allocates zeroed pixels.
  static ImageData make(int width, int height, int channels, PixelType type);

  template <class T>
  T* data() { return reinterpret_cast<T*>(pixels.data()); }
  template <class T>
  const T* data() const { return reinterpret_cast<const T*>(pixels.data()); }
  /// Channel c of pixel (x, y) as a float: U8/U16 normalized to [0, 1], F32 as stored.
  float at(int x, int y, int c) const;
};

struct ImageReadOptions {
  // OpenImageIO premultiplies colour by alpha when reading RGBA PNGs unless told not to; data
  // textures that pack values in alpha must be read unassociated. Default: keep values as stored.
  bool unassociatedAlpha = true;
};

/// Reads any format OpenImageIO knows. 8-bit files give U8, 16-bit U16, anything else F32.
Result<ImageData> readImage(const std::filesystem::path& path, ImageReadOptions options = {});

/// The same from encoded bytes in memory (a glTF data URI or bufferView image). The format is
/// found from the bytes; `nameForErrors` (e.g. "scene.glb: images[2]") starts every message.
Result<ImageData> readImageFromMemory(std::span<const std::byte> bytes,
                                      const std::string& nameForErrors,
                                      ImageReadOptions options = {});

/// Writes by extension (.png for U8/U16, .exr for F32, others as OpenImageIO allows). The data goes
/// to a temporary name in the same folder first, then is renamed, so a failure never leaves a
/// half-written file. Fails with a clear message if the folder does not exist.
Status writeImage(const std::filesystem::path& path, const ImageData& image);

}  // namespace wrinkle
