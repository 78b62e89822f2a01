// The texels Texture::create uploads (writeMipChain), against a reference built independently in
// double precision: level 0 as stored, each level below the 2 x 2 box mean of the level above
// (clamped at odd and single borders), in linear light for sRGB, renormalized vectors for normal
// maps, rounded once. Float against double may differ by one code where a value falls on or next
// to a rounding boundary; nothing more.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/texture.h"

namespace wrinkle {
namespace {

// channels x width x height values, double.
struct RefLevel {
  std::uint32_t width, height;
  int channels;
  std::vector<double> v;
  double at(std::uint32_t x, std::uint32_t y, int c) const {
    return v[(std::size_t(y) * width + x) * channels + c];
  }
};

RefLevel refDownsample(const RefLevel& src) {
  RefLevel dst{std::max(1u, src.width / 2), std::max(1u, src.height / 2), src.channels, {}};
  dst.v.resize(std::size_t(dst.width) * dst.height * dst.channels);
  for (std::uint32_t y = 0; y < dst.height; ++y)
    for (std::uint32_t x = 0; x < dst.width; ++x)
      for (int c = 0; c < dst.channels; ++c) {
        double sum = 0;
        for (std::uint32_t dy = 0; dy < 2; ++dy)
          for (std::uint32_t dx = 0; dx < 2; ++dx)
            sum += src.at(std::min(2 * x + dx, src.width - 1), std::min(2 * y + dy, src.height - 1),
                          c);
        dst.v[(std::size_t(y) * dst.width + x) * dst.channels + c] = sum / 4;
      }
  return dst;
}

// Renormalizes the first three channels (the vector), as a normal map's levels are.
void renormalize(RefLevel& level) {
  for (std::size_t i = 0; i < level.v.size(); i += level.channels) {
    const double x = 2 * level.v[i] - 1, y = 2 * level.v[i + 1] - 1, z = 2 * level.v[i + 2] - 1;
    const double length = std::sqrt(x * x + y * y + z * z);
    if (length <= 0.03) continue;
    level.v[i] = 0.5 * x / length + 0.5;
    level.v[i + 1] = 0.5 * y / length + 0.5;
    level.v[i + 2] = 0.5 * z / length + 0.5;
  }
}

double srgbDecode(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
double srgbEncode(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

ImageData noise(int width, int height, int channels, std::uint32_t seed) {
  ImageData image = ImageData::make(width, height, channels, PixelType::U8);
  for (std::byte& b : image.pixels) {
    seed = seed * 1664525u + 1013904223u;
    b = std::byte(seed >> 24);
  }
  return image;
}

// A normal map's texels: unit vectors (z > 0) encoded as 0.5 n + 0.5.
ImageData normalNoise(int width, int height, std::uint32_t seed) {
  ImageData image = ImageData::make(width, height, 3, PixelType::U8);
  std::uint8_t* p = image.data<std::uint8_t>();
  for (int i = 0; i < width * height; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const double x = double(seed >> 16 & 0xff) / 255.0 - 0.5, y = double(seed >> 24) / 255.0 - 0.5;
    const double z = std::sqrt(1 - x * x - y * y);
    const double n[3] = {x, y, z};
    for (int c = 0; c < 3; ++c) p[3 * i + c] = std::uint8_t(std::lround(255 * (0.5 * n[c] + 0.5)));
  }
  return image;
}

struct Comparison {
  int maxCodes = 0;
  std::size_t differing = 0, total = 0;
};

// Builds the reference chain of `image` (RGBA texels: 3 channels get alpha 1) and compares every
// level below 0 with what writeMipChain wrote; level 0 must be the source itself.
Comparison compareChain(const ImageData& image, const TextureDesc& desc) {
  const auto w = std::uint32_t(image.width), h = std::uint32_t(image.height);
  const MipChainLayout layout = mipChainLayout(w, h, desc.format, true);
  std::vector<std::byte> out(layout.size);
  writeMipChain(image, desc, layout, out);
  const bool srgb = desc.format == VK_FORMAT_R8G8B8A8_SRGB;
  RefLevel level{w, h, 4, std::vector<double>(std::size_t(w) * h * 4, 1.0)};
  const std::uint8_t* src = image.data<std::uint8_t>();
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i)
    for (int c = 0; c < image.channels; ++c) {
      const double v = src[i * image.channels + c] / 255.0;
      level.v[i * 4 + c] = srgb && c < 3 ? srgbDecode(v) : v;
      EXPECT_EQ(std::to_integer<int>(out[i * 4 + c]), src[i * image.channels + c]) << "level 0";
    }
  Comparison cmp;
  for (std::size_t m = 1; m < layout.regions.size(); ++m) {
    level = refDownsample(level);
    if (desc.mipFilter == MipFilter::NormalMap) renormalize(level);
    const UploadBatch::ImageRegion& r = layout.regions[m];
    EXPECT_EQ(r.width, level.width);
    EXPECT_EQ(r.height, level.height);
    EXPECT_EQ(r.offset % 8, 0u);
    for (std::size_t i = 0; i < level.v.size(); ++i) {
      const double v = srgb && i % 4 != 3 ? srgbEncode(level.v[i]) : level.v[i];
      const int expected = int(std::lround(std::clamp(v, 0.0, 1.0) * 255));
      const int actual = std::to_integer<int>(out[r.offset + i]);
      cmp.maxCodes = std::max(cmp.maxCodes, std::abs(actual - expected));
      cmp.differing += actual != expected;
      ++cmp.total;
    }
  }
  return cmp;
}

TEST(MipChainTest, LayoutAlignsEveryLevelAndEndsAtOneTexel) {
  const MipChainLayout layout = mipChainLayout(37, 20, VK_FORMAT_R8_UNORM, true);
  ASSERT_EQ(layout.regions.size(), 6u);                 // 37x20, 18x10, 9x5, 4x2, 2x1, 1x1
  EXPECT_EQ(layout.regions[1].offset, 37u * 20u + 4u);  // 740 rounded up to 744
  EXPECT_EQ(layout.regions[5].width, 1u);
  EXPECT_EQ(layout.regions[5].height, 1u);
  EXPECT_EQ(layout.size, layout.regions[5].offset + 1);
  EXPECT_EQ(mipChainLayout(37, 20, VK_FORMAT_R8_UNORM, false).regions.size(), 1u);
}

TEST(MipChainTest, BoxLevelsMatchADoubleReferenceWithinOneCode) {
  for (const auto& [w, h, channels] :
       {std::array{37, 20, 4}, std::array{64, 64, 3}, std::array{1, 9, 4}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(channels));
    const Comparison cmp =
        compareChain(noise(w, h, channels, 7u * w + h), {.format = VK_FORMAT_R8G8B8A8_UNORM});
    EXPECT_LE(cmp.maxCodes, 1);
    // UNORM means hit exact ties often (four codes summing to 2 mod 4 give x.5): float's rounding
    // error sends those either way. A wrong filter would differ in most texels.
    EXPECT_LT(double(cmp.differing), 0.10 * double(cmp.total))
        << cmp.differing << " of " << cmp.total;
  }
}

TEST(MipChainTest, SrgbLevelsAverageInLinearLight) {
  const Comparison cmp = compareChain(noise(33, 17, 4, 3u), {.format = VK_FORMAT_R8G8B8A8_SRGB});
  EXPECT_LE(cmp.maxCodes, 1);
  EXPECT_LT(double(cmp.differing), 0.01 * double(cmp.total))
      << cmp.differing << " of " << cmp.total;
  // A gamma-space average would be off by many codes: black and white average to 188, not 128.
  ImageData halves = ImageData::make(2, 1, 4, PixelType::U8);
  std::uint8_t* p = halves.data<std::uint8_t>();
  for (int c = 0; c < 4; ++c) p[c] = 0, p[4 + c] = 255;
  const TextureDesc desc{.format = VK_FORMAT_R8G8B8A8_SRGB};
  const MipChainLayout layout = mipChainLayout(2, 1, desc.format, true);
  std::vector<std::byte> out(layout.size);
  writeMipChain(halves, desc, layout, out);
  const int grey = std::to_integer<int>(out[layout.regions[1].offset]);
  EXPECT_GE(grey, 187);  // round(255 srgb(0.5)) = 187.5, either side in float
  EXPECT_LE(grey, 188);
}

TEST(MipChainTest, NormalMapLevelsAreRenormalizedMeans) {
  const Comparison cmp =
      compareChain(normalNoise(40, 24, 11u),
                   {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipFilter = MipFilter::NormalMap});
  EXPECT_LE(cmp.maxCodes, 1);
  EXPECT_LT(double(cmp.differing), 0.01 * double(cmp.total))
      << cmp.differing << " of " << cmp.total;
}

}  // namespace
}  // namespace wrinkle
