// The height-to-normal bake (wrinkle bake): finite differences against the analytic normal, the
// encodings (RGB8, RG8, RGB16, DirectX green), the mip chain, 16-bit input, and bad input.
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.h"
#include <glm/glm.hpp>

#include "geometry/bake.h"
#include "scene/height.h"
#include "image/image_data.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

constexpr float kPi = std::numbers::pi_v<float>;
// Rounding each of three channels to the nearest of 255 codes moves the decoded vector by at most
// |e| = sqrt(3)/255; normalizing moves it by at most |e| more (bake tests in test_height.cpp).
const float kRgb8Bound = 2.0f * std::sqrt(3.0f) / 255.0f;

using wrinkle::test::TempDir;

HeightField sampled(const HeightDesc& desc, int size) {
  Result<HeightField> field = sampleHeightField(desc, size);
  EXPECT_TRUE(field.ok()) << (field.ok() ? "" : field.error().message);
  return field.ok() ? *field : HeightField{};
}

TEST(BakeTest, CentralDifferencesOfSinesMatchAnalyticNormal) {
  // h = k (sin wu + sin wv + sin w(u + v)), k = a/3, w = 2 pi f, sampled every d = 1/N. The
  // central difference of sin(w u) is sin(w d)/(w d) times its derivative, so the baked gradient
  // (with s = N) is exactly sigma = sinc(w d) times the analytic one (float rounding aside).
  // Equivalently, by Taylor, |error| <= d^2/6 max|h'''| = (w d)^2/6 * 2 k w per component.
  // The tilt atan|g| changes by at most (1 - sigma) |g| <= (w d)^2/6 |g|, |g| <= sqrt(2) 2 k w.
  // N = 256, a = 0.08, f = 3: (w d)^2/6 = 9.0e-4, |g| <= 1.42: bound 1.3e-3, plus 8-bit 1.36e-2.
  const int n = 256;
  const HeightDesc desc{.function = HeightFunction::Sines, .amplitude = 0.08f, .frequency = 3.0f};
  const float w = 2.0f * kPi * desc.frequency, d = 1.0f / n;
  const float gMax = std::sqrt(2.0f) * 2.0f * desc.amplitude / 3.0f * w;
  const float fdBound = (w * d) * (w * d) / 6.0f * gMax;
  const NormalField normals =
      bakeNormals(sampled(desc, n), {.strength = float(n), .filter = BakeFilter::Central});
  const ImageData rgb8 = encodeNormals(normals, NormalMapFormat::Rgb8, NormalConvention::OpenGl);
  const ImageData rgb16 = encodeNormals(normals, NormalMapFormat::Rgb16, NormalConvention::OpenGl);
  ASSERT_EQ(rgb8.channels, 3);
  ASSERT_EQ(rgb16.type, PixelType::U16);
  const float sigma = std::sin(w * d) / (w * d);
  float largestFdError = 0.0f;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const glm::vec2 uv((x + 0.5f) / n, (y + 0.5f) / n);
      const HeightSample s = evaluateHeight(desc, uv);
      const glm::vec3 analytic = tangentSpaceNormal(s, 1.0f, 1.0f);
      const glm::vec3 decoded = glm::normalize(decodeNormal(rgb8, x, y, NormalConvention::OpenGl));
      EXPECT_LE(glm::length(decoded - analytic), kRgb8Bound + fdBound + 1e-5f) << x << "," << y;
      largestFdError = std::max(largestFdError, glm::length(normals.at(x, y) - analytic));
      // 16-bit is fine enough to see the sinc factor itself: within 2 sqrt(3)/65535 + rounding.
      const HeightSample scaled{.h = s.h, .dhdu = sigma * s.dhdu, .dhdv = sigma * s.dhdv};
      const glm::vec3 decoded16 =
          glm::normalize(decodeNormal(rgb16, x, y, NormalConvention::OpenGl));
      EXPECT_LE(glm::length(decoded16 - tangentSpaceNormal(scaled, 1.0f, 1.0f)), 1e-4f)
          << x << "," << y;
    }
  }
  EXPECT_LE(largestFdError, fdBound + 1e-5f);
  EXPECT_GT(largestFdError, 0.3f * fdBound) << "the bound should be close to the actual error";
}

TEST(BakeTest, SobelIsExactOnARamp) {
  // h = alpha x + beta y (y = row, down): every term is a dyadic fraction, so the arithmetic is
  // exact. dh/dx = alpha, dh/dy (image-up) = -beta, n = normalize(-s alpha, s beta, 1).
  const int width = 12, height = 9;
  const float alpha = 0.25f, beta = -0.125f, s = 2.0f;
  ImageData image = ImageData::make(width, height, 1, PixelType::F32);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) image.data<float>()[y * width + x] = alpha * x + beta * y;
  }
  Result<HeightField> field = heightFieldFromImage(image, "ramp");
  ASSERT_TRUE(field.ok()) << field.error().message;
  const glm::vec3 expected = glm::normalize(glm::vec3(-s * alpha, s * beta, 1.0f));
  for (BakeFilter filter : {BakeFilter::Sobel, BakeFilter::Central}) {
    const NormalField normals = bakeNormals(*field, {.strength = s, .filter = filter});
    for (int y = 1; y + 1 < height; ++y) {
      for (int x = 1; x + 1 < width; ++x) {
        EXPECT_LE(glm::length(normals.at(x, y) - expected), 1e-7f) << x << "," << y;
      }
    }
    // Differences wrap around: at the left column the neighbour is the far right one.
    EXPECT_GT(glm::length(normals.at(0, 4) - expected), 0.1f);
  }
}

TEST(BakeTest, DirectXFlipsGreenExactly) {
  const HeightDesc desc{.function = HeightFunction::Bricks, .amplitude = 0.01f, .frequency = 2.0f};
  const NormalField normals = bakeNormals(sampled(desc, 64), {.strength = 64.0f});
  for (NormalMapFormat format :
       {NormalMapFormat::Rgb8, NormalMapFormat::Rg8, NormalMapFormat::Rgb16}) {
    const ImageData gl = encodeNormals(normals, format, NormalConvention::OpenGl);
    const ImageData dx = encodeNormals(normals, format, NormalConvention::DirectX);
    const float maxCode = format == NormalMapFormat::Rgb16 ? 65535.0f : 255.0f;
    for (int y = 0; y < 64; ++y) {
      for (int x = 0; x < 64; ++x) {
        EXPECT_EQ(gl.at(x, y, 0), dx.at(x, y, 0));
        EXPECT_EQ(std::round(gl.at(x, y, 1) * maxCode),
                  maxCode - std::round(dx.at(x, y, 1) * maxCode));
        if (gl.channels == 3) {
          EXPECT_EQ(gl.at(x, y, 2), dx.at(x, y, 2));
        }
        EXPECT_EQ(decodeNormal(gl, x, y, NormalConvention::OpenGl),
                  decodeNormal(dx, x, y, NormalConvention::DirectX));
      }
    }
  }
}

TEST(BakeTest, Rg8RebuildsZWithinBound) {
  // x, y are each off by at most e1 = 1/255 after decoding, so the horizontal part h' by at most
  // e = sqrt(2)/255. z' = sqrt(max(0, 1 - |h'|^2)) against z = sqrt(1 - |h|^2):
  // |z' - z| = ||h'|^2 - |h|^2| / (z + z') <= (2|h| + e) e / z (also when the clamp hits).
  // So |n' - n| <= sqrt(e^2 + ((2|h| + e) e / z)^2): tight where the normal is steep.
  const HeightDesc desc{.function = HeightFunction::Sines, .amplitude = 0.1f, .frequency = 2.0f};
  const NormalField normals = bakeNormals(sampled(desc, 128), {.strength = 128.0f});
  const ImageData rg = encodeNormals(normals, NormalMapFormat::Rg8, NormalConvention::OpenGl);
  ASSERT_EQ(rg.channels, 2);
  ASSERT_EQ(rg.type, PixelType::U8);
  const float e = std::sqrt(2.0f) / 255.0f;
  float lowestZ = 1.0f;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) {
      const glm::vec3 n = normals.at(x, y);
      const float horizontal = std::hypot(n.x, n.y);
      const float dz = (2.0f * horizontal + e) * e / n.z;
      const glm::vec3 rebuilt = decodeNormal(rg, x, y, NormalConvention::OpenGl);
      EXPECT_LE(glm::length(rebuilt - n), std::sqrt(e * e + dz * dz) + 1e-6f) << x << "," << y;
      EXPECT_NEAR(glm::length(rebuilt), 1.0f, dz + e + 1e-6f);
      lowestZ = std::min(lowestZ, n.z);
    }
  }
  EXPECT_LT(lowestZ, 0.7f) << "test steep normals too";
}

TEST(BakeTest, MipLevelsAreUnitAfterDecode) {
  TempDir dir;
  const HeightDesc desc{.function = HeightFunction::Bumps, .amplitude = 0.02f, .frequency = 4.0f};
  const NormalField base = bakeNormals(sampled(desc, 64), {.strength = 64.0f});
  EXPECT_EQ(maxMipLevels(64, 64), 6);
  EXPECT_EQ(maxMipLevels(64, 48), 6);
  EXPECT_EQ(maxMipLevels(1, 1), 0);
  const fs::path out = dir.path() / "n.png";
  Result<std::vector<fs::path>> written =
      writeNormalMaps(out, base, 3, NormalMapFormat::Rgb8, NormalConvention::OpenGl);
  ASSERT_TRUE(written.ok()) << written.error().message;
  ASSERT_EQ(written->size(), 4u);
  EXPECT_EQ((*written)[2], dir.path() / "n-mip2.png");
  // Each level, read back from its file, decodes to a unit vector within sqrt(3)/255 (the
  // rounding alone; the stored vector was unit) and to the renormalized mean of the level above.
  NormalField expected = base;
  for (int k = 0; k <= 3; ++k) {
    if (k > 0) {
      const NormalField above = expected;
      expected = downsampleNormals(above);
      const glm::vec3 mean = above.at(2, 4) + above.at(3, 4) + above.at(2, 5) + above.at(3, 5);
      EXPECT_LE(glm::length(expected.at(1, 2) - glm::normalize(mean)), 1e-6f);
    }
    Result<ImageData> image = readImage((*written)[std::size_t(k)]);
    ASSERT_TRUE(image.ok()) << image.error().message;
    ASSERT_EQ(image->width, 64 >> k);
    ASSERT_EQ(image->height, 64 >> k);
    for (int y = 0; y < image->height; ++y) {
      for (int x = 0; x < image->width; ++x) {
        const glm::vec3 d = decodeNormal(*image, x, y, NormalConvention::OpenGl);
        EXPECT_NEAR(glm::length(d), 1.0f, std::sqrt(3.0f) / 255.0f + 1e-6f) << k;
        EXPECT_LE(glm::length(glm::normalize(d) - expected.at(x, y)), kRgb8Bound + 1e-6f) << k;
      }
    }
  }
  // Too many levels is an error naming the file; nothing is written.
  Result<std::vector<fs::path>> tooMany = writeNormalMaps(
      dir.path() / "m.png", base, 7, NormalMapFormat::Rgb8, NormalConvention::OpenGl);
  ASSERT_FALSE(tooMany.ok());
  EXPECT_NE(tooMany.error().message.find("m.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "m.png"));
  // Odd and non-square sizes halve rounding down, wrapping the last column into the first.
  const NormalField odd = downsampleNormals(bakeNormals(sampled(desc, 5), {.strength = 5.0f}));
  EXPECT_EQ(odd.width, 2);
  EXPECT_EQ(odd.height, 2);
}

// The largest jump of n.x between horizontal neighbours: a step in the normals shows here.
float largestJump(const NormalField& n) {
  float largest = 0.0f;
  for (int y = 0; y < n.height; ++y) {
    for (int x = 0; x + 1 < n.width; ++x) {
      largest = std::max(largest, std::abs(n.at(x + 1, y).x - n.at(x, y).x));
    }
  }
  return largest;
}

TEST(BakeTest, SixteenBitHeightKeepsItsPrecision) {
  // A smooth 16-bit height written to and read back from a PNG: h = 0.5 + 0.2 sin(2 pi x / W), a
  // slope of at most 0.2 * 2 pi / 256 = 4.9e-3 per texel, i.e. under 1.3 8-bit codes per texel.
  // Rounded to 8 bits it is a staircase: central differences are 0 or k/510, so where they change,
  // neighbouring normals jump by about s/510 = 0.125 (s = 64). With 16 bits the normals follow the
  // slope: |jump of n.x| <= s max|h''| + s (rounding of two codes, 1/65535 per difference)
  // = 64 * 0.2 (2 pi / 256)^2 + 64 / 65535 = 7.7e-3 + 1.0e-3.
  TempDir dir;
  const int w = 256, h = 64;
  ImageData image = ImageData::make(w, h, 1, PixelType::U16);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float value = 0.5f + 0.2f * std::sin(2.0f * kPi * x / w);
      image.data<std::uint16_t>()[y * w + x] =
          static_cast<std::uint16_t>(std::lround(value * 65535.0f));
    }
  }
  const fs::path path = dir.path() / "smooth16.png";
  ASSERT_TRUE(writeImage(path, image).ok());
  Result<HeightField> field = readHeightField(path);
  ASSERT_TRUE(field.ok()) << field.error().message;
  for (int x = 0; x < w; ++x) {
    EXPECT_EQ(field->at(x, 3), image.data<std::uint16_t>()[3 * w + x] / 65535.0f) << x;
  }
  HeightField coarse = *field;
  for (float& v : coarse.values) v = std::round(v * 255.0f) / 255.0f;
  const float s = 64.0f;
  const NormalField fine = bakeNormals(*field, {.strength = s});
  const float fineJump = largestJump(fine);
  const float coarseJump = largestJump(bakeNormals(coarse, {.strength = s}));
  EXPECT_LT(fineJump, 8.7e-3f + 1e-5f);
  EXPECT_GT(coarseJump, 0.1f);
  // And RGB16 keeps it (an 8-bit encoding would add steps of 2/255 of its own).
  const ImageData rgb16 = encodeNormals(fine, NormalMapFormat::Rgb16, NormalConvention::OpenGl);
  for (int x = 0; x < w; ++x) {
    const glm::vec3 d = glm::normalize(decodeNormal(rgb16, x, 10, NormalConvention::OpenGl));
    EXPECT_LE(glm::length(d - fine.at(x, 10)), 1e-4f);
  }
}

TEST(BakeTest, TerrainAssetIsReadAtSixteenBits) {
  // terrain_height_r16.png is a 16-bit PNG; its codes come through unchanged (no 8-bit detour).
  // (As shipped, its codes are all multiples of 257: 8-bit data widened to 16 bits, so the
  // asset itself cannot show 16-bit smoothness; SixteenBitHeightKeepsItsPrecision does.)
  const fs::path path = fs::path(WRINKLE_ASSETS_DIR) / "textures/terrain_height_r16.png";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not there";
  Result<ImageData> image = readImage(path);
  ASSERT_TRUE(image.ok()) << image.error().message;
  ASSERT_EQ(image->type, PixelType::U16);
  Result<HeightField> field = heightFieldFromImage(*image, path.string());
  ASSERT_TRUE(field.ok()) << field.error().message;
  std::size_t widened = 0;
  for (std::size_t i = 0; i < field->values.size(); ++i) {
    const std::uint16_t code = image->data<std::uint16_t>()[i];
    ASSERT_EQ(field->values[i], code / 65535.0f) << i;
    if (code % 257 == 0) ++widened;
  }
  RecordProperty("codes_that_are_multiples_of_257",
                 std::to_string(widened) + " of " + std::to_string(field->values.size()));
}

TEST(BakeTest, BadInputsReturnErrorsNamingThePath) {
  TempDir dir;
  const fs::path missing = dir.path() / "nope.png";
  Result<HeightField> a = readHeightField(missing);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find(missing.string()), std::string::npos) << a.error().message;

  const fs::path corrupt = dir.path() / "corrupt.png";
  std::ofstream(corrupt, std::ios::binary) << "\x89PNG\r\n\x1a\nthis is not really a png";
  Result<HeightField> b = readHeightField(corrupt);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find(corrupt.string()), std::string::npos) << b.error().message;

  ImageData nan = ImageData::make(2, 2, 1, PixelType::F32);
  nan.data<float>()[3] = std::nanf("");
  Result<HeightField> c = heightFieldFromImage(nan, "heights.exr");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("heights.exr"), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("(1, 1)"), std::string::npos) << c.error().message;

  const HeightDesc desc;
  EXPECT_FALSE(sampleHeightField(desc, 0).ok());
  EXPECT_FALSE(sampleHeightField(desc, kMaxBakeSize + 1).ok());
  EXPECT_TRUE(sampleHeightField(desc, 1).ok());

  const fs::path noFolder = dir.path() / "absent" / "out.png";
  const NormalField normals = bakeNormals(sampled(desc, 8), {.strength = 8.0f});
  Result<std::vector<fs::path>> d =
      writeNormalMaps(noFolder, normals, 2, NormalMapFormat::Rgb8, NormalConvention::OpenGl);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find(noFolder.string()), std::string::npos) << d.error().message;
  EXPECT_TRUE(fs::is_empty(dir.path()) || !fs::exists(noFolder));

  EXPECT_FALSE(parseBakeFilter("prewitt").ok());
  EXPECT_NE(parseBakeFilter("prewitt").error().message.find("sobel"), std::string::npos);
  EXPECT_FALSE(parseNormalConvention("vulkan").ok());
  EXPECT_FALSE(parseNormalMapFormat("bc5").ok());
  EXPECT_NE(parseNormalMapFormat("bc5").error().message.find("rg8"), std::string::npos);
  EXPECT_EQ(*parseNormalMapFormat("rgb16"), NormalMapFormat::Rgb16);
  EXPECT_EQ(*parseNormalConvention("directx"), NormalConvention::DirectX);
}

TEST(BakeTest, ColourHeightUsesLuminance) {
  ImageData rgb = ImageData::make(1, 1, 3, PixelType::U8);
  rgb.data<std::uint8_t>()[0] = 255;  // pure red
  Result<HeightField> field = heightFieldFromImage(rgb, "red.png");
  ASSERT_TRUE(field.ok());
  EXPECT_NEAR(field->values[0], 0.2126f, 1e-6f);
  ImageData greyAlpha = ImageData::make(1, 1, 2, PixelType::U16);
  greyAlpha.data<std::uint16_t>()[0] = 65535;
  greyAlpha.data<std::uint16_t>()[1] = 0;
  EXPECT_EQ(heightFieldFromImage(greyAlpha, "ga.png")->values[0], 1.0f);
}

}  // namespace
}  // namespace wrinkle
