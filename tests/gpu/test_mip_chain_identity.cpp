// writeMipChain against its frozen pre-fast-path copy (mip_chain_reference.cpp): the same bytes,
// level 0 and every level below, for every format Texture::create accepts, both filters, the
// source channel counts that fit each format, and odd, single and non-square sides.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/texture.h"
#include "mip_chain_reference.h"

namespace wrinkle {
namespace {

// Random bytes (floats: random values in about [-0.25, 1.25], a few exactly 0 and 1).
ImageData randomImage(int width, int height, int channels, PixelType type, std::uint32_t seed) {
  ImageData image = ImageData::make(width, height, channels, type);
  const auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
  if (type == PixelType::F32) {
    float* p = image.data<float>();
    for (std::size_t i = 0; i < std::size_t(width) * height * channels; ++i) {
      const std::uint32_t r = next();
      p[i] = (r >> 28) == 0 ? float(r >> 27 & 1) : float(r >> 8) / 16777216.0f * 1.5f - 0.25f;
    }
    return image;
  }
  for (std::byte& b : image.pixels) b = std::byte(next() >> 24);
  return image;
}

// Unit vectors with z >= 0 (and a few opposite pairs, whose means have no direction) as 0.5 n +
// 0.5 in the first three (or two) channels, random alpha.
ImageData normalImage(int width, int height, int channels, std::uint32_t seed) {
  ImageData image = randomImage(width, height, channels, PixelType::U8, seed);
  std::uint8_t* p = image.data<std::uint8_t>();
  for (std::size_t i = 0; i < std::size_t(width) * height; ++i) {
    std::uint8_t* t = p + i * channels;
    const double x = t[0] / 255.0 - 0.5, y = t[1] / 255.0 - 0.5;
    if (channels >= 3)
      t[2] = std::uint8_t(std::lround(255 * (0.5 * std::sqrt(1 - x * x - y * y) + 0.5)));
    if (i % 7 == 3) t[0] = 255 - t[-int(channels)], t[1] = 255 - t[1 - channels];  // opposite
  }
  return image;
}

// The two chains' bytes, level by level (with the alignment between levels, which both leave as
// filled); names the first differing level.
void expectSameLevels(const std::vector<std::byte>& expected, const std::vector<std::byte>& actual,
                      const MipChainLayout& layout, const std::string& what) {
  for (std::size_t m = 0; m < layout.regions.size(); ++m) {
    const std::size_t begin = layout.regions[m].offset;
    const std::size_t end =
        m + 1 < layout.regions.size() ? layout.regions[m + 1].offset : layout.size;
    ASSERT_EQ(0, std::memcmp(expected.data() + begin, actual.data() + begin, end - begin))
        << what << ": level " << m << " (" << layout.regions[m].width << "x"
        << layout.regions[m].height << ") differs";
  }
}

// Compares writeMipChain's whole output with the reference's; names the first differing level.
void expectSameChain(const ImageData& image, const TextureDesc& desc, const std::string& what) {
  const MipChainLayout layout =
      mipChainLayout(std::uint32_t(image.width), std::uint32_t(image.height), desc.format, true);
  std::vector<std::byte> expected(layout.size, std::byte(0xcd)),
      actual(layout.size, std::byte(0xcd));
  reference::referenceWriteMipChain(image, desc, layout, expected);
  writeMipChain(image, desc, layout, actual);
  expectSameLevels(expected, actual, layout, what);
}

struct FormatCase {
  VkFormat format;
  PixelType type;
  std::vector<int> sourceChannels;
};

const std::vector<FormatCase>& formatCases() {
  static const std::vector<FormatCase> cases = {
      {VK_FORMAT_R8G8B8A8_SRGB, PixelType::U8, {3, 4}},
      {VK_FORMAT_R8G8B8A8_UNORM, PixelType::U8, {3, 4}},
      {VK_FORMAT_R8G8_UNORM, PixelType::U8, {2}},
      {VK_FORMAT_R8_UNORM, PixelType::U8, {1}},
      {VK_FORMAT_R16G16B16A16_UNORM, PixelType::U16, {3, 4}},
      {VK_FORMAT_R16_UNORM, PixelType::U16, {1}},
      {VK_FORMAT_R16G16B16A16_SFLOAT, PixelType::F32, {3, 4}},
      {VK_FORMAT_R32_SFLOAT, PixelType::F32, {1}},
  };
  return cases;
}

const int kSides[][2] = {{1, 1}, {1, 7},   {7, 1},   {2, 2},     {3, 5},
                         {5, 3}, {16, 16}, {33, 17}, {257, 129}, {64, 255}};

TEST(MipChainIdentityTest, BoxLevelsAreTheReferenceBytes) {
  std::uint32_t seed = 1;
  for (const FormatCase& f : formatCases())
    for (int channels : f.sourceChannels)
      for (const auto& side : kSides) {
        const std::string what = "format " + std::to_string(f.format) + ", " +
                                 std::to_string(channels) + " channels, " +
                                 std::to_string(side[0]) + "x" + std::to_string(side[1]);
        expectSameChain(randomImage(side[0], side[1], channels, f.type, ++seed),
                        {.format = f.format}, what);
      }
}

TEST(MipChainIdentityTest, NormalMapLevelsAreTheReferenceBytes) {
  std::uint32_t seed = 1000;
  for (const FormatCase& f : formatCases())
    for (int channels : f.sourceChannels)
      for (const auto& side : kSides) {
        if (f.format == VK_FORMAT_R8_UNORM || f.format == VK_FORMAT_R16_UNORM ||
            f.format == VK_FORMAT_R32_SFLOAT)
          continue;  // one channel: writeMipChain boxes it (tested above)
        const std::string what = "normal map, format " + std::to_string(f.format) + ", " +
                                 std::to_string(channels) + " channels, " +
                                 std::to_string(side[0]) + "x" + std::to_string(side[1]);
        const ImageData image = f.type == PixelType::U8
                                    ? normalImage(side[0], side[1], channels, ++seed)
                                    : randomImage(side[0], side[1], channels, f.type, ++seed);
        expectSameChain(image, {.format = f.format, .mipFilter = MipFilter::NormalMap}, what);
      }
}

// The sizes that take the multi-threaded row bands, as colour and normal maps load them.
TEST(MipChainIdentityTest, LargeMapsAreTheReferenceBytes) {
  for (int channels : {3, 4}) {
    expectSameChain(randomImage(2048, 2048, channels, PixelType::U8, 7u),
                    {.format = VK_FORMAT_R8G8B8A8_SRGB}, "2048^2 sRGB");
    expectSameChain(randomImage(1024, 2048, channels, PixelType::U8, 8u),
                    {.format = VK_FORMAT_R8G8B8A8_UNORM}, "1024x2048 UNORM");
    expectSameChain(normalImage(2048, 2048, channels, 9u),
                    {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipFilter = MipFilter::NormalMap},
                    "2048^2 normal map");
  }
  expectSameChain(normalImage(2048, 1024, 2, 10u),
                  {.format = VK_FORMAT_R8G8_UNORM, .mipFilter = MipFilter::NormalMap},
                  "2048x1024 two-channel normal map");
}

// A texture whose level 0 was decoded into place (decodeInto: RGB widened to RGBA8, alpha 255)
// gets its levels below from that level 0 where it lies: the same bytes, every level, as
// writeMipChain writes from the RGB image (tight rows, as lavapipe lays out a linear image whose
// width is a multiple of 16; tests/gpu/test_texture_upload.cpp reads back lavapipe's own).
void expectSameChainFromWidenedLevel0(const ImageData& rgb, const TextureDesc& desc,
                                      const std::string& what) {
  ASSERT_EQ(rgb.channels, 3);
  const MipChainLayout layout =
      mipChainLayout(std::uint32_t(rgb.width), std::uint32_t(rgb.height), desc.format, true);
  ASSERT_TRUE(mipLevelsFromWidenedLevel0(desc, layout)) << what;
  std::vector<std::byte> expected(layout.size, std::byte(0xcd)),
      actual(layout.size, std::byte(0xcd));
  writeMipChain(rgb, desc, layout, expected);
  // Level 0 as decodeInto writes it; the levels below still the fill bytes.
  std::byte* level0 = actual.data() + layout.regions[0].offset;
  for (std::size_t i = 0; i < std::size_t(rgb.width) * rgb.height; ++i) {
    std::memcpy(level0 + 4 * i, rgb.pixels.data() + 3 * i, 3);
    level0[4 * i + 3] = std::byte(0xff);
  }
  writeMipLevelsFromWidenedLevel0(desc, layout, actual);
  expectSameLevels(expected, actual, layout, what);
}

TEST(MipChainIdentityTest, LevelsFromAWidenedLevel0AreThoseOfTheRgbImage) {
  std::uint32_t seed = 2000;
  for (const auto& side : kSides) {
    const std::string size = std::to_string(side[0]) + "x" + std::to_string(side[1]);
    for (VkFormat format : {VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_R8G8B8A8_UNORM})
      expectSameChainFromWidenedLevel0(randomImage(side[0], side[1], 3, PixelType::U8, ++seed),
                                       {.format = format},
                                       "colour " + std::to_string(format) + ", " + size);
    expectSameChainFromWidenedLevel0(
        normalImage(side[0], side[1], 3, ++seed),
        {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipFilter = MipFilter::NormalMap},
        "normal map, " + size);
  }
  // The sizes of the row bands, as a load's base colour and normal map.
  expectSameChainFromWidenedLevel0(randomImage(2048, 2048, 3, PixelType::U8, 11u),
                                   {.format = VK_FORMAT_R8G8B8A8_SRGB}, "2048^2 sRGB");
  expectSameChainFromWidenedLevel0(
      normalImage(2048, 1024, 3, 12u),
      {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipFilter = MipFilter::NormalMap},
      "2048x1024 normal map");
}

TEST(MipChainIdentityTest, LevelsFromAWidenedLevel0NeedTightRowsAndAnRgba8Format) {
  const MipChainLayout tight = mipChainLayout(64, 32, VK_FORMAT_R8G8B8A8_UNORM, true);
  EXPECT_TRUE(mipLevelsFromWidenedLevel0({.format = VK_FORMAT_R8G8B8A8_UNORM}, tight));
  MipChainLayout padded = tight;
  padded.rowPitches[0] += 64;  // a linear image's rows with room after them
  EXPECT_FALSE(mipLevelsFromWidenedLevel0({.format = VK_FORMAT_R8G8B8A8_UNORM}, padded));
  const MipChainLayout rg = mipChainLayout(64, 32, VK_FORMAT_R8G8_UNORM, true);
  EXPECT_FALSE(mipLevelsFromWidenedLevel0(
      {.format = VK_FORMAT_R8G8_UNORM, .mipFilter = MipFilter::NormalMap}, rg));
  const MipChainLayout half = mipChainLayout(64, 32, VK_FORMAT_R16G16B16A16_SFLOAT, true);
  EXPECT_FALSE(mipLevelsFromWidenedLevel0({.format = VK_FORMAT_R16G16B16A16_SFLOAT}, half));
  // An sRGB normal map takes writeMipChain's general path, which reads no stride.
  EXPECT_FALSE(mipLevelsFromWidenedLevel0(
      {.format = VK_FORMAT_R8G8B8A8_SRGB, .mipFilter = MipFilter::NormalMap}, tight));
}

}  // namespace
}  // namespace wrinkle
