#include "scene/normal_map_file.h"

#include <cmath>
#include <cstdio>

namespace wrinkle {
namespace {

// The two-channel layout written as RGB(A): the third channel is 0 everywhere.
bool thirdChannelIsZero(const ImageData& image) {
  if (image.type != PixelType::U8 || image.channels < 3) return false;
  const std::uint8_t* p = image.data<std::uint8_t>();
  const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t i = 0; i < texels; ++i)
    if (p[i * std::size_t(image.channels) + 2] != 0) return false;
  return true;
}

ImageData firstTwoChannels(const ImageData& image) {
  ImageData rg = ImageData::make(image.width, image.height, 2, PixelType::U8);
  const std::uint8_t* src = image.data<std::uint8_t>();
  std::uint8_t* dst = rg.data<std::uint8_t>();
  const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t i = 0; i < texels; ++i) {
    dst[2 * i] = src[i * std::size_t(image.channels)];
    dst[2 * i + 1] = src[i * std::size_t(image.channels) + 1];
  }
  return rg;
}

}  // namespace

Result<NormalMapFile> readNormalMapFile(const std::filesystem::path& path) {
  auto img = readImage(path);
  if (!img) return img.error();
  NormalMapFile out;
  const bool eightBit = img->type == PixelType::U8;
  if (img->channels == 2 && eightBit) {
    out.twoChannel = true;
  } else if (img->channels >= 3 && thirdChannelIsZero(*img)) {
    out.twoChannel = true;
    *img = firstTwoChannels(*img);
  } else if (img->channels < 3) {
    return Error{path.string() +
                 ": a normal map needs x, y, z in 3 or 4 channels (or x, y in 8-bit " +
                 "R, G with B = 0, as `wrinkle bake --format rg8` writes), it has " +
                 std::to_string(img->channels) + (img->channels == 1 ? " channel" : " channels")};
  }
  out.format = out.twoChannel                ? VK_FORMAT_R8G8_UNORM
               : img->type == PixelType::U8  ? VK_FORMAT_R8G8B8A8_UNORM
               : img->type == PixelType::U16 ? VK_FORMAT_R16G16B16A16_UNORM
                                             : VK_FORMAT_R16G16B16A16_SFLOAT;
  out.warning = normalLengthWarning(*img, out.twoChannel);
  if (out.warning) out.warning = path.string() + ": " + *out.warning;
  out.image = std::make_shared<ImageData>(std::move(*img));
  return out;
}

std::optional<std::string> normalLengthWarning(const ImageData& image, bool twoChannel) {
  const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
  if (texels == 0) return std::nullopt;
  std::size_t far = 0;
  double sumLength = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double nx = 2.0 * image.at(x, y, 0) - 1.0, ny = 2.0 * image.at(x, y, 1) - 1.0;
      double length;
      if (twoChannel) {
        // z is rebuilt, so the length is 1 wherever x^2 + y^2 <= 1; beyond, what is left over.
        length = std::max(1.0, std::sqrt(nx * nx + ny * ny));
      } else {
        const double nz = 2.0 * image.at(x, y, 2) - 1.0;
        length = std::sqrt(nx * nx + ny * ny + nz * nz);
      }
      sumLength += length;
      if (std::abs(length - 1.0) > 0.1) ++far;
    }
  const double share = double(far) / double(texels);
  if (share <= 0.1) return std::nullopt;
  char text[200];
  std::snprintf(
      text, sizeof text,
      "%.0f%% of the texels decode (2 rgb - 1) to vectors more than 0.1 from unit length (mean "
      "length %.2f; a normal map's is 1): is this a tangent-space normal map?",
      100.0 * share, sumLength / double(texels));
  return std::string(text);
}

}  // namespace wrinkle
