// Height functions, the tangent-space normal and the normal-map bake.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "height.h"

namespace wrinkle {
namespace {

constexpr HeightFunction kFunctions[] = {HeightFunction::Sines, HeightFunction::Bumps};

// The largest |dh/du|, |dh/dv| over a fine grid of one period: the scale for slope tolerances.
float maxSlope(const HeightDesc& desc) {
  float m = 0.0f;
  for (int j = 0; j < 200; ++j) {
    for (int i = 0; i < 200; ++i) {
      const HeightSample s = evaluateHeight(desc, {(i + 0.5f) / 200.0f, (j + 0.5f) / 200.0f});
      m = std::max({m, std::abs(s.dhdu), std::abs(s.dhdv)});
    }
  }
  return m;
}

TEST(HeightFunctionTest, NamesRoundTrip) {
  ASSERT_TRUE(parseHeightFunction("sines").ok());
  EXPECT_EQ(*parseHeightFunction("sines"), HeightFunction::Sines);
  ASSERT_TRUE(parseHeightFunction("bumps").ok());
  EXPECT_EQ(*parseHeightFunction("bumps"), HeightFunction::Bumps);
  for (HeightFunction f : kFunctions) {
    const Result<HeightFunction> parsed = parseHeightFunction(heightFunctionName(f));
    ASSERT_TRUE(parsed.ok()) << heightFunctionName(f);
    EXPECT_EQ(*parsed, f);
  }
}

TEST(HeightFunctionTest, UnknownNameListsValidNames) {
  const Result<HeightFunction> parsed = parseHeightFunction("ripples");
  ASSERT_FALSE(parsed.ok());
  const std::string& message = parsed.error().message;
  EXPECT_NE(message.find("ripples"), std::string::npos) << message;
  EXPECT_NE(message.find("sines"), std::string::npos) << message;
  EXPECT_NE(message.find("bumps"), std::string::npos) << message;
  EXPECT_FALSE(parseHeightFunction("").ok());
  EXPECT_FALSE(parseHeightFunction("Sines").ok());
}

TEST(HeightFunctionTest, DerivativesMatchCentralDifferences) {
  for (HeightFunction f : kFunctions) {
    const HeightDesc desc{.function = f, .amplitude = 0.5f, .frequency = 3.0f};
    const float slopeScale = maxSlope(desc);
    ASSERT_GT(slopeScale, 0.0f);
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<float> dist(-1.0f, 2.0f);
    for (int i = 0; i < 1000; ++i) {
      const glm::vec2 uv(dist(rng), dist(rng));
      const HeightSample s = evaluateHeight(desc, uv);
      // The step actually taken is the difference of the rounded float arguments. Truncation error
      // eps^2/6 |h'''| is ~1e-5 of the slope scale for these widths; float rounding of h adds
      // ~1e-7 / 2e-4 relative; 2e-3 of the slope scale leaves room for both.
      constexpr float kEps = 1e-4f;
      const float u0 = uv.x - kEps, u1 = uv.x + kEps, v0 = uv.y - kEps, v1 = uv.y + kEps;
      const float fdU =
          (evaluateHeight(desc, {u1, uv.y}).h - evaluateHeight(desc, {u0, uv.y}).h) / (u1 - u0);
      const float fdV =
          (evaluateHeight(desc, {uv.x, v1}).h - evaluateHeight(desc, {uv.x, v0}).h) / (v1 - v0);
      EXPECT_NEAR(s.dhdu, fdU, 2e-3f * slopeScale)
          << heightFunctionName(f) << " at " << uv.x << ", " << uv.y;
      EXPECT_NEAR(s.dhdv, fdV, 2e-3f * slopeScale)
          << heightFunctionName(f) << " at " << uv.x << ", " << uv.y;
    }
  }
}

TEST(HeightFunctionTest, TilesForWholeFrequencies) {
  for (HeightFunction f : kFunctions) {
    const HeightDesc desc{.function = f, .amplitude = 1.0f, .frequency = 5.0f};
    const float slopeScale = maxSlope(desc);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> dist(0.0f, 1.0f);
    for (int i = 0; i < 200; ++i) {
      const glm::vec2 uv(dist(rng), dist(rng));
      const HeightSample s = evaluateHeight(desc, uv);
      for (glm::vec2 shift : {glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(-2, 3)}) {
        const HeightSample t = evaluateHeight(desc, uv + shift);
        // uv + shift rounds to the float grid near the shifted value (ulp 1.2e-7 at 1..2).
        EXPECT_NEAR(s.h, t.h, 1e-5f) << heightFunctionName(f);
        EXPECT_NEAR(s.dhdu, t.dhdu, 1e-4f * slopeScale) << heightFunctionName(f);
        EXPECT_NEAR(s.dhdv, t.dhdv, 1e-4f * slopeScale) << heightFunctionName(f);
      }
    }
  }
  // The check can tell: with a fractional frequency the sines do not repeat over one unit.
  const HeightDesc half{.function = HeightFunction::Sines, .amplitude = 1.0f, .frequency = 2.5f};
  float largestChange = 0.0f;
  for (int i = 0; i < 100; ++i) {
    const glm::vec2 uv(i * 0.0101f, i * 0.0073f);
    largestChange = std::max(largestChange, std::abs(evaluateHeight(half, uv).h -
                                                     evaluateHeight(half, uv + glm::vec2(1, 0)).h));
  }
  EXPECT_GT(largestChange, 0.1f);
}

TEST(HeightFunctionTest, SinesStayWithinAmplitude) {
  const HeightDesc desc{.function = HeightFunction::Sines, .amplitude = 0.3f, .frequency = 2.0f};
  float lo = 0.0f, hi = 0.0f;
  for (int j = 0; j < 100; ++j) {
    for (int i = 0; i < 100; ++i) {
      const float h = evaluateHeight(desc, {i / 100.0f, j / 100.0f}).h;
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  EXPECT_LE(hi, 0.3f + 1e-6f);
  EXPECT_GE(lo, -0.3f - 1e-6f);
  EXPECT_GT(hi - lo, 0.3f);  // not flat
}

TEST(HeightFunctionTest, BumpsVanishAtCellBorders) {
  const HeightDesc desc{.function = HeightFunction::Bumps, .amplitude = 1.0f, .frequency = 4.0f};
  const float peak = evaluateHeight(desc, {0.125f, 0.125f}).h;  // a cell centre
  const float slopeScale = maxSlope(desc);
  ASSERT_GT(peak, 0.0f);
  for (int i = 0; i <= 40; ++i) {
    const float t = i / 40.0f;
    // u = 0.25 and v = 0.5 are cell borders for 4 cells per unit.
    for (glm::vec2 uv : {glm::vec2(0.25f, t), glm::vec2(t, 0.5f)}) {
      const HeightSample s = evaluateHeight(desc, uv);
      EXPECT_LT(std::abs(s.h) / peak, 1e-4f) << uv.x << ", " << uv.y;
      EXPECT_LT(std::abs(s.dhdu) / slopeScale, 1e-4f) << uv.x << ", " << uv.y;
      EXPECT_LT(std::abs(s.dhdv) / slopeScale, 1e-4f) << uv.x << ", " << uv.y;
    }
  }
}

TEST(TangentSpaceNormalTest, ZeroSlopeIsUp) {
  EXPECT_EQ(tangentSpaceNormal({.h = 0.7f}, 1.0f, 1.0f), glm::vec3(0, 0, 1));
  EXPECT_EQ(tangentSpaceNormal({.h = -2.0f}, 3.0f, 0.5f), glm::vec3(0, 0, 1));
}

TEST(TangentSpaceNormalTest, HeightRisingWithUTiltsTowardsMinusX) {
  // Rising by 0.5 per unit u over uSize = 2 surface units is a slope of 0.25: tilt atan(0.25).
  const glm::vec3 n = tangentSpaceNormal({.dhdu = 0.5f}, 2.0f, 1.0f);
  EXPECT_LT(n.x, 0.0f);
  EXPECT_EQ(n.y, 0.0f);
  EXPECT_NEAR(std::atan2(-n.x, n.z), std::atan(0.25f), 1e-6f);
  EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

TEST(TangentSpaceNormalTest, HeightRisingWithVTiltsTowardsPlusY) {
  // v grows downward in the image and y is image-up, so a height rising with v rises towards -y
  // and the normal leans towards +y.
  const glm::vec3 n = tangentSpaceNormal({.dhdv = 0.5f}, 1.0f, 0.25f);
  EXPECT_GT(n.y, 0.0f);
  EXPECT_EQ(n.x, 0.0f);
  EXPECT_NEAR(std::atan2(n.y, n.z), std::atan(2.0f), 1e-6f);
}

TEST(TangentSpaceNormalTest, PerpendicularToDisplacedPatch) {
  // The displaced patch g(u, v) = (u uSize, -v vSize, h(u, v)) in (T, B, N) coordinates has
  // tangents g_u = (uSize, 0, h_u) and g_v = (0, -vSize, h_v); the normal is orthogonal to both.
  const float uSize = 1.5f, vSize = 0.75f;
  const HeightDesc desc{.function = HeightFunction::Sines, .amplitude = 0.2f, .frequency = 2.0f};
  for (int i = 0; i < 50; ++i) {
    const glm::vec2 uv(i * 0.0193f, 1.0f - i * 0.0171f);
    const HeightSample s = evaluateHeight(desc, uv);
    const glm::vec3 n = tangentSpaceNormal(s, uSize, vSize);
    EXPECT_NEAR(glm::dot(n, glm::vec3(uSize, 0.0f, s.dhdu)), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(n, glm::vec3(0.0f, -vSize, s.dhdv)), 0.0f, 1e-6f);
    EXPECT_GT(n.z, 0.0f);
  }
}

glm::vec3 decodeTexel(const ImageData& image, int x, int y) {
  return 2.0f * glm::vec3(image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)) - 1.0f;
}

// The analytic normal at texel (x, y), sampled at the texel centre with row 0 at v = 0.
glm::vec3 expectedNormal(const HeightDesc& desc, const ImageData& image, int x, int y, float uSize,
                         float vSize) {
  const glm::vec2 uv((x + 0.5f) / image.width, (y + 0.5f) / image.height);
  return tangentSpaceNormal(evaluateHeight(desc, uv), uSize, vSize);
}

TEST(BakeNormalMapTest, FlatHeightIsTheFlatCode) {
  // 0.5 * 0 + 0.5 = 0.5 -> round(255 * 0.5) = round(127.5) = 128; z = 1 -> 255.
  const HeightDesc flat{.function = HeightFunction::Sines, .amplitude = 0.0f, .frequency = 4.0f};
  const ImageData image = bakeNormalMap(flat, 16, 8, 1.0f, 1.0f, NormalMapFormat::Rgb8);
  ASSERT_EQ(image.width, 16);
  ASSERT_EQ(image.height, 8);
  ASSERT_EQ(image.channels, 4);
  ASSERT_EQ(image.type, PixelType::U8);
  ASSERT_EQ(image.pixels.size(), 16u * 8u * 4u);
  const std::uint8_t* p = image.data<std::uint8_t>();
  for (std::size_t i = 0; i < 16 * 8; ++i) {
    EXPECT_EQ(p[4 * i], 128);
    EXPECT_EQ(p[4 * i + 1], 128);
    EXPECT_EQ(p[4 * i + 2], 255);
    EXPECT_EQ(p[4 * i + 3], 255);
  }
  // 16-bit: round(65535 * 0.5) = round(32767.5) = 32768.
  const ImageData wide = bakeNormalMap(flat, 4, 4, 1.0f, 1.0f, NormalMapFormat::Rgb16);
  ASSERT_EQ(wide.type, PixelType::U16);
  const std::uint16_t* q = wide.data<std::uint16_t>();
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(q[4 * i], 32768);
    EXPECT_EQ(q[4 * i + 1], 32768);
    EXPECT_EQ(q[4 * i + 2], 65535);
    EXPECT_EQ(q[4 * i + 3], 65535);
  }
}

TEST(BakeNormalMapTest, Rgb8IsWithinQuantisationBound) {
  // Encoding rounds 255 (0.5 n + 0.5) to the nearest integer: each channel is off by at most
  // 0.5/255, so each decoded component 2 rgb - 1 is off by at most 1/255 before normalization.
  // The decoded vector d = n + e with |e| <= sqrt(3)/255; normalizing moves it by ||d| - 1| <= |e|,
  // so |normalize(d) - n| <= 2 sqrt(3)/255 (about 0.39 degrees at most).
  // A non-square texture, uSize != vSize and a height that changes under v -> 1 - v: a transposed
  // or vertically flipped bake fails.
  const HeightDesc desc{.function = HeightFunction::Sines, .amplitude = 0.08f, .frequency = 3.0f};
  const float uSize = 2.0f, vSize = 1.0f;
  const ImageData image = bakeNormalMap(desc, 48, 32, uSize, vSize, NormalMapFormat::Rgb8);
  ASSERT_EQ(image.type, PixelType::U8);
  const float componentBound = 1.0f / 255.0f + 1e-6f;  // + float rounding of the reference
  const float vectorBound = 2.0f * std::sqrt(3.0f) / 255.0f + 1e-6f;
  float largestTilt = 0.0f;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const glm::vec3 n = expectedNormal(desc, image, x, y, uSize, vSize);
      const glm::vec3 d = decodeTexel(image, x, y);
      for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(d[c] - n[c]), componentBound) << x << "," << y;
      EXPECT_LE(glm::length(glm::normalize(d) - n), vectorBound) << x << "," << y;
      EXPECT_EQ(image.at(x, y, 3), 1.0f);
      largestTilt = std::max(largestTilt, 1.0f - n.z);
    }
  }
  EXPECT_GT(largestTilt, 0.05f) << "the bake should not be nearly flat";
}

TEST(BakeNormalMapTest, Rgb16DecodesWithin1e4) {
  // Same argument with 65535: 2 sqrt(3)/65535 = 5.3e-5 < 1e-4.
  const HeightDesc desc{.function = HeightFunction::Bumps, .amplitude = 0.01f, .frequency = 4.0f};
  const ImageData image = bakeNormalMap(desc, 40, 24, 1.0f, 0.5f, NormalMapFormat::Rgb16);
  ASSERT_EQ(image.type, PixelType::U16);
  ASSERT_EQ(image.channels, 4);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const glm::vec3 n = expectedNormal(desc, image, x, y, 1.0f, 0.5f);
      EXPECT_LE(glm::length(glm::normalize(decodeTexel(image, x, y)) - n), 1e-4f) << x << "," << y;
      EXPECT_EQ(image.data<std::uint16_t>()[(y * image.width + x) * 4 + 3], 65535);
    }
  }
}

TEST(ConstantNormalMapTest, EveryTexelHoldsTheCode) {
  const ImageData a = constantNormalMap(5, 3, {10, 200, 255}, NormalMapFormat::Rgb8);
  ASSERT_EQ(a.type, PixelType::U8);
  ASSERT_EQ(a.pixels.size(), 5u * 3u * 4u);
  for (std::size_t i = 0; i < 15; ++i) {
    EXPECT_EQ(a.data<std::uint8_t>()[4 * i], 10);
    EXPECT_EQ(a.data<std::uint8_t>()[4 * i + 1], 200);
    EXPECT_EQ(a.data<std::uint8_t>()[4 * i + 2], 255);
    EXPECT_EQ(a.data<std::uint8_t>()[4 * i + 3], 255);
  }
  const ImageData b = constantNormalMap(2, 7, {1000, 32768, 65535}, NormalMapFormat::Rgb16);
  ASSERT_EQ(b.type, PixelType::U16);
  ASSERT_EQ(b.width, 2);
  ASSERT_EQ(b.height, 7);
  for (std::size_t i = 0; i < 14; ++i) {
    EXPECT_EQ(b.data<std::uint16_t>()[4 * i], 1000);
    EXPECT_EQ(b.data<std::uint16_t>()[4 * i + 1], 32768);
    EXPECT_EQ(b.data<std::uint16_t>()[4 * i + 2], 65535);
    EXPECT_EQ(b.data<std::uint16_t>()[4 * i + 3], 65535);
  }
}

TEST(ConstantNormalMapTest, EightBitClampsOutOfRangeCodes) {
  const ImageData a = constantNormalMap(1, 1, {300, 0, 65535}, NormalMapFormat::Rgb8);
  EXPECT_EQ(a.data<std::uint8_t>()[0], 255);
  EXPECT_EQ(a.data<std::uint8_t>()[1], 0);
  EXPECT_EQ(a.data<std::uint8_t>()[2], 255);
}

}  // namespace
}  // namespace wrinkle
