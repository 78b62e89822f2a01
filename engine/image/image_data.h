// CPU-side pixel data and image files: PNG through libpng, JPEG through libjpeg, other formats
// through OpenImageIO, loaded on first use (image_io_module.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"

namespace wrinkle {

enum class PixelType { U8, U16, F32 };

// Inline, as is ImageData::make: the OpenImageIO module (image_io_oiio.cpp) uses them and must need
// no symbol from the executable that loads it.
inline std::size_t pixelTypeSize(PixelType type) {
  switch (type) {
    case PixelType::U8:
      return 1;
    case PixelType::U16:
      return 2;
    case PixelType::F32:
      return 4;
  }
  return 0;
}

/// "8-bit", "16-bit" or "32-bit float", for messages.
const char* pixelTypeName(PixelType type);

/// An image still encoded: what deferImageDecode() keeps for decodeInto() (the bytes of an 8-bit
/// RGB JPEG), the name its errors start with and, where set, who uses it (a glTF material's
/// texture: "materials[0].normalTexture"), which they end with.
struct EncodedImage {
  std::vector<std::byte> bytes;
  std::string nameForErrors;
  std::string usedBy;
};

/// Tightly packed pixels, row 0 at the top of the image, channels interleaved.
struct ImageData {
  int width = 0;
  int height = 0;
  int channels = 0;
  PixelType type = PixelType::U8;
  std::vector<std::byte> pixels;
  /// Set when the pixels are not decoded yet (deferImageDecode): `pixels` is then empty, and
  /// width, height, channels and type are what the file's header says the decode gives. Only
  /// decodeInto() and decodeImage() read such an image.
  std::shared_ptr<const EncodedImage> encoded;

  std::size_t rowBytes() const { return std::size_t(width) * channels * pixelTypeSize(type); }
  std::size_t byteSize() const { return rowBytes() * std::size_t(height); }
  /// Allocates zeroed pixels.
  static ImageData make(int width, int height, int channels, PixelType type) {
    ImageData image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.type = type;
    image.pixels.assign(image.byteSize(), std::byte{0});
    return image;
  }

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

/// OpenImageIO is not linked into the engine: its ~250 libraries cost ~0.4 s of process start-up.
/// PNG and (8-bit grey or colour) JPEG never need it: libpng and libjpeg read them, libpng writes
/// PNG, and compareImages needs it not at all. So a render or a golden run loads it only for an
/// EXR file (or another format but PNG and JPEG). The first image call that needs it loads it
/// (libwrinkle-oiio.so: named by WRINKLE_OIIO_MODULE, else an installed wrinkle's
/// (core/install_dirs.h), else <exe dir>/../lib as in the build tree, else the path it was built
/// at) and returns an Error naming the file if it cannot.
/// preloadImageIo() starts that load on a background thread now, so that it overlaps other work;
/// image calls wait for it. Call it after the Vulkan instance exists (glibc serializes dlopen, and
/// the Vulkan loader's own dlopen of the driver should not queue behind OpenImageIO's).
void preloadImageIo();

/// Loads the module now (or waits for preloadImageIo's load) and says why it cannot be loaded.
/// Image calls do this themselves; callers that time their decoding call it first.
Status loadImageIo();
/// Loads the module now if it is not loaded yet (or waits for preloadImageIo()'s load) and
/// returns the file it loaded, or the Error every image call would return (naming each place
/// tried). For diagnostics: which OpenImageIO module a program uses.
Result<std::filesystem::path> imageIoModulePath();

/// Whether decoding an image that starts with `head` needs OpenImageIO: false for PNG (8 bytes
/// are enough) and for 8-bit grey or colour JPEG (up to its frame header; a JPEG cut short of it
/// counts as needing OIIO). For callers that time the module's load apart from the decoding.
bool decodingNeedsImageIo(std::span<const std::byte> head);

/// Reads any format OpenImageIO knows. 8-bit files give U8, 16-bit U16, anything else F32.
/// PNG (as OpenImageIO would read it: palette and tRNS expanded, no gamma change) through libpng
/// and 8-bit grey or colour JPEG through libjpeg (the same texels as OIIO's reader), except with
/// unassociatedAlpha = false, which OpenImageIO's premultiplication serves.
Result<ImageData> readImage(const std::filesystem::path& path, ImageReadOptions options = {});

/// The same from encoded bytes in memory (a glTF data URI or bufferView image), which must be PNG
/// or JPEG (glTF's formats, found from the bytes; anything else is an Error before OpenImageIO).
/// `nameForErrors` (e.g. "scene.glb: images[2]") starts every message.
Result<ImageData> readImageFromMemory(std::span<const std::byte> bytes,
                                      const std::string& nameForErrors,
                                      ImageReadOptions options = {});

/// Whether deferImageDecode() defers an image that starts with `head` (up to its frame header):
/// an 8-bit RGB JPEG.
bool decodeCanBeDeferred(std::span<const std::byte> head);

/// The image of `bytes` (a glTF image in memory, named as readImageFromMemory names it) with its
/// decoding left for later, where the pixels can go straight into their destination (a texture's
/// own memory: Texture::create, through decodeInto): a copy of the bytes and the header's size.
/// Only for 8-bit RGB JPEG (libjpeg's path of readImageFromMemory); nullopt for anything else,
/// which the caller decodes now. A header past the memory budget or the size limits is an Error,
/// as readImageFromMemory's. `usedBy` (EncodedImage::usedBy) ends the decode's errors.
Result<std::optional<ImageData>> deferImageDecode(std::span<const std::byte> bytes,
                                                  const std::string& nameForErrors,
                                                  const std::string& usedBy = "");

/// Decodes a deferred image (ImageData::encoded) as RGBA8 with alpha 255 into `rows` (row y at
/// y * pitch, pitch >= 4 * width): the texels readImageFromMemory would give, widened. The errors
/// are readImageFromMemory's (a corrupt or truncated JPEG), naming the image.
Status decodeInto(const ImageData& image, std::byte* rows, std::size_t pitch);

/// `image`'s pixels: itself where decoded, else decoded now as readImageFromMemory would.
Result<ImageData> decodeImage(const ImageData& image);

/// Writes by extension (.png for U8/U16 through libpng, .exr for F32, others as OpenImageIO allows). The data goes
/// to a temporary name in the same folder first, then is renamed, so a failure never leaves a
/// half-written file. Fails with a clear message if the folder does not exist.
Status writeImage(const std::filesystem::path& path, const ImageData& image);

/// Two images compared channel by channel in [0, 1] units (8-bit codes / 255), with the figures of
/// OpenImageIO 2.4's ImageBufAlgo::compare, computed without loading OpenImageIO.
struct ImageComparison {
  double meanError = 0;
  double rmsError = 0;
  double psnr = 0;
  double maxError = 0;            // the largest per-channel difference
  std::size_t failPixels = 0;     // pixels with a channel differing by more than the threshold
  std::size_t pixels = 0;
  int maxX = 0, maxY = 0, maxChannel = 0;  // where maxError is
};

/// Compares `a` with `b` (same size, channel count and pixel type); `failThreshold` in [0, 1]
/// units. With `diff`, also writes |a - b| of the colour channels, scaled by `diffGain`, as RGB8
/// (a grey image's to all three). The figures, the verdict and the difference image are those of
/// OpenImageIO's compare, absdiff and mul, value for value (compareImagesWithImageIo).
Result<ImageComparison> compareImages(const ImageData& a, const ImageData& b, double failThreshold,
                                      ImageData* diff = nullptr, float diffGain = 8.0f);

/// The same through OpenImageIO itself (loading it): the reference compareImages is tested against.
Result<ImageComparison> compareImagesWithImageIo(const ImageData& a, const ImageData& b, double failThreshold,
                                                 ImageData* diff = nullptr, float diffGain = 8.0f);

}  // namespace wrinkle
