// The glTF normal-texture encoding rgb = 0.5 n + 0.5 (the lecture's), its decode, and the
// renormalized 2 x 2 mip reduction.
#include "image/normal_map.h"

#include "core/huge_pages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/enum_names.h"

namespace wrinkle {
namespace {

constexpr std::pair<NormalMapFormat, const char*> kNormalMapFormats[] = {
    {NormalMapFormat::Rgb8, "rgb8"},
    {NormalMapFormat::Rg8, "rg8"},
    {NormalMapFormat::Rgb16, "rgb16"}};
constexpr std::pair<NormalConvention, const char*> kConventions[] = {
    {NormalConvention::OpenGl, "opengl"}, {NormalConvention::DirectX, "directx"}};

std::uint16_t encodeComponent(float c, float maxValue) {
  const float e = std::round(maxValue * (0.5f * c + 0.5f));
  return static_cast<std::uint16_t>(std::clamp(e, 0.0f, maxValue));
}

}  // namespace

Result<NormalMapFormat> parseNormalMapFormat(std::string_view name) {
  return parseEnum<NormalMapFormat>(kNormalMapFormats, "normal-map format", name);
}
const char* normalMapFormatName(NormalMapFormat format) {
  return enumName<NormalMapFormat>(kNormalMapFormats, format);
}

Result<NormalConvention> parseNormalConvention(std::string_view name) {
  return parseEnum<NormalConvention>(kConventions, "normal-map convention", name);
}

NormalField downsampleNormals(const NormalField& level) {
  NormalField out{std::max(level.width / 2, 1), std::max(level.height / 2, 1), {}};
  reserveHuge(out.normals, std::size_t(out.width) * std::size_t(out.height));
  out.normals.resize(std::size_t(out.width) * std::size_t(out.height));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      glm::vec3 sum(0.0f);
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          // min(): a side of 1 reads its one texel twice; otherwise 2x + 1 <= width - 1 always.
          sum += level.at(std::min(2 * x + dx, level.width - 1),
                          std::min(2 * y + dy, level.height - 1));
        }
      }
      out.normals[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] = blockMeanNormal(sum);
    }
  }
  return out;
}

int maxMipLevels(int width, int height) {
  int levels = 0;
  while (width > 1 || height > 1) {
    width = std::max(width / 2, 1);
    height = std::max(height / 2, 1);
    ++levels;
  }
  return levels;
}

ImageData encodeNormals(const NormalField& field, NormalMapFormat format,
                        NormalConvention convention, NormalMapAlpha alpha) {
  const bool wide = format == NormalMapFormat::Rgb16;
  const int stored = format == NormalMapFormat::Rg8 ? 2 : 3;
  const int channels = stored + (alpha == NormalMapAlpha::Opaque && stored == 3 ? 1 : 0);
  ImageData image =
      ImageData::make(field.width, field.height, channels, wide ? PixelType::U16 : PixelType::U8);
  const float maxValue = wide ? 65535.0f : 255.0f;
  const auto maxCode = static_cast<std::uint16_t>(maxValue);
  for (int y = 0; y < field.height; ++y) {
    for (int x = 0; x < field.width; ++x) {
      const glm::vec3 n = field.at(x, y);
      std::array<std::uint16_t, 4> code = {encodeComponent(n.x, maxValue),
                                           encodeComponent(n.y, maxValue),
                                           encodeComponent(n.z, maxValue), maxCode};
      // DirectX stores -y. max - code (not the rounding of -y) makes the flip exact: the decode
      // 2 (max - c) / max - 1 is exactly minus the OpenGL decode, ties included.
      if (convention == NormalConvention::DirectX) code[1] = maxCode - code[1];
      const std::size_t base =
          (std::size_t(y) * std::size_t(field.width) + std::size_t(x)) * std::size_t(channels);
      for (int c = 0; c < channels; ++c) {
        if (wide) {
          image.data<std::uint16_t>()[base + std::size_t(c)] = code[std::size_t(c)];
        } else {
          image.data<std::uint8_t>()[base + std::size_t(c)] =
              static_cast<std::uint8_t>(code[std::size_t(c)]);
        }
      }
    }
  }
  return image;
}

glm::vec3 decodeNormal(const ImageData& image, int x, int y, NormalConvention convention) {
  glm::vec3 n(0.0f);
  const int stored = std::min(image.channels, 3);
  // (2 code - max) / max is 2 rgb - 1 computed from the integer code: exact in float up to the
  // final division, so the DirectX code max - c decodes to exactly minus the OpenGL one.
  const float maxCode = image.type == PixelType::U8 ? 255.0f : 65535.0f;
  for (int c = 0; c < stored; ++c) {
    n[c] = image.type == PixelType::F32
               ? 2.0f * image.at(x, y, c) - 1.0f
               : (2.0f * std::round(image.at(x, y, c) * maxCode) - maxCode) / maxCode;
  }
  if (convention == NormalConvention::DirectX) n.y = -n.y;
  // RG: the normal is unit with z >= 0, so z = sqrt(1 - x^2 - y^2); rounding can push x^2 + y^2
  // just over 1 at grazing angles, hence the clamp.
  if (stored == 2) n.z = std::sqrt(std::max(0.0f, 1.0f - n.x * n.x - n.y * n.y));
  return n;
}

}  // namespace wrinkle
