// Height functions, the tangent-space normal and the normal-map bake.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "image/normal_map.h"
#include "scene/height.h"

namespace wrinkle {
namespace {

constexpr HeightFunction kFunctions[] = {HeightFunction::Sines, HeightFunction::Bumps,
                                         HeightFunction::Bricks};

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
  ASSERT_TRUE(parseHeightFunction("bricks").ok());
  EXPECT_EQ(*parseHeightFunction("bricks"), HeightFunction::Bricks);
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
  EXPECT_NE(message.find("bricks"), std::string::npos) << message;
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
        // uv + shift rounds to the float grid near the shifted value (half an ulp is 2.4e-7 at
        // 2..4), which moves h by up to 2 * 2.4e-7 * slope: 9e-5 for the steep brick bevels.
        EXPECT_NEAR(s.h, t.h, std::max(1e-5f, 5e-7f * slopeScale)) << heightFunctionName(f);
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

// blinn-height's central differences, taken once: half the neighbours' difference along x (columns)
// and y (rows), the height itself, 1; wrapping or clamping at the borders as the sampler does.
TEST(HeightGradientImageTest, HalfTheNeighboursDifferenceWrappedOrClamped) {
  ImageData h = ImageData::make(4, 3, 1, PixelType::U16);
  auto set = [&](int x, int y, double v) { h.data<std::uint16_t>()[y * 4 + x] = std::uint16_t(std::lround(v * 65535)); };
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) set(x, y, 0.1 * x + 0.01 * y * y);
  const ImageData wrapped = heightGradientImage(h, true, true);
  const ImageData clamped = heightGradientImage(h, false, false);
  ASSERT_EQ(wrapped.channels, 4);
  ASSERT_EQ(wrapped.type, PixelType::F32);
  auto at = [](const ImageData& img, int x, int y, int c) { return img.data<float>()[(y * 4 + x) * 4 + c]; };
  const float code = 1.0f / 65535;  // the stored heights' rounding
  EXPECT_NEAR(at(wrapped, 1, 1, 0), 0.5f * (0.2f - 0.0f), code);
  EXPECT_NEAR(at(wrapped, 1, 1, 1), 0.5f * (0.04f - 0.0f), code);
  EXPECT_NEAR(at(wrapped, 2, 1, 2), 0.2f + 0.01f, code);
  EXPECT_EQ(at(wrapped, 2, 1, 3), 1.0f);
  // Column 0: wrapped, its left neighbour is column 3; clamped, column 0 itself.
  EXPECT_NEAR(at(wrapped, 0, 0, 0), 0.5f * (0.1f - 0.3f), code);
  EXPECT_NEAR(at(clamped, 0, 0, 0), 0.5f * (0.1f - 0.0f), code);
  // Row 2 (the last): wrapped, its lower neighbour is row 0; clamped, row 2 itself.
  EXPECT_NEAR(at(wrapped, 0, 2, 1), 0.5f * (0.0f - 0.01f), code);
  EXPECT_NEAR(at(clamped, 0, 2, 1), 0.5f * (0.04f - 0.01f), code);
}

// The definition point by point, through ImageData::at: what the row-wise version must give bit for
// bit.
ImageData heightGradientByTexel(const ImageData& heights, bool wrapU, bool wrapV) {
  const int w = heights.width, h = heights.height;
  ImageData out = ImageData::make(w, h, 4, PixelType::F32);
  const auto neighbour = [](int i, int n, bool wrap) {
    return wrap ? (i + n) % n : std::clamp(i, 0, n - 1);
  };
  float* o = out.data<float>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, o += 4) {
      const int xl = neighbour(x - 1, w, wrapU), xr = neighbour(x + 1, w, wrapU);
      const int yu = neighbour(y - 1, h, wrapV), yd = neighbour(y + 1, h, wrapV);
      o[0] = 0.5f * (heights.at(xr, y, 0) - heights.at(xl, y, 0));
      o[1] = 0.5f * (heights.at(x, yd, 0) - heights.at(x, yu, 0));
      o[2] = heights.at(x, y, 0);
      o[3] = 1.0f;
    }
  return out;
}

TEST(HeightGradientImageTest, EqualsTheTexelByTexelDefinitionBitForBit) {
  std::mt19937 rng(12);
  for (PixelType type : {PixelType::U8, PixelType::U16, PixelType::F32}) {
    for (auto [w, h] : {std::pair{37, 23}, std::pair{1, 1}, std::pair{1, 9}, std::pair{8, 1},
                        std::pair{64, 64}}) {
      for (int channels : {1, 2}) {
        ImageData img = ImageData::make(w, h, channels, type);
        for (std::byte& b : img.pixels) b = std::byte(rng() & 0xff);
        if (type == PixelType::F32)  // finite floats
          for (std::size_t i = 0; i < std::size_t(w) * h * channels; ++i)
            img.data<float>()[i] = float(rng() % 100000) / 997.0f - 50.0f;
        for (bool wrapU : {false, true})
          for (bool wrapV : {false, true})
            EXPECT_TRUE(heightGradientImage(img, wrapU, wrapV).pixels ==
                        heightGradientByTexel(img, wrapU, wrapV).pixels)
                << pixelTypeName(type) << " " << w << "x" << h << "x" << channels << " wrap "
                << wrapU << wrapV;
      }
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

// The bake encodes in bands of rows (so that the whole float field is never held): the same bytes
// as encoding the whole field at once, in every format, for a height that is not a whole number
// of bands and a map of one row.
// Bit for bit: h, dh/du and dh/dv as float bits.
bool sameBits(const HeightSample& a, const HeightSample& b) {
  return std::bit_cast<std::uint32_t>(a.h) == std::bit_cast<std::uint32_t>(b.h) &&
         std::bit_cast<std::uint32_t>(a.dhdu) == std::bit_cast<std::uint32_t>(b.dhdu) &&
         std::bit_cast<std::uint32_t>(a.dhdv) == std::bit_cast<std::uint32_t>(b.dhdv);
}

TEST(HeightGridTest, RowsAreEvaluateHeightBitForBit) {
  // Texel centres of odd and even sizes, a mesh row's 0 .. 1, and values outside [0, 1) (negative,
  // large: fract's reduction) where u + v is not exact in float.
  std::vector<float> us = texelCentres(37);
  for (int i = 0; i <= 24; ++i) us.push_back(static_cast<float>(double(i) / 24));
  for (float u : {-0.3f, -1.0f / 3.0f, 1.7f, 123.456f, 1e-7f, 0.999999f}) us.push_back(u);
  std::vector<float> vs = texelCentres(29);
  for (float v : {0.0f, 1.0f, -2.25f, 77.77f, 1.0f / 3.0f}) vs.push_back(v);
  for (HeightFunction f : kFunctions) {
    for (auto [amplitude, frequency] :
         {std::pair{0.05f, 3.0f}, std::pair{0.02f, 12.0f}, std::pair{0.3f, 2.5f}}) {
      const HeightDesc desc{.function = f, .amplitude = amplitude, .frequency = frequency};
      const HeightGrid grid(desc, us);
      std::vector<HeightSample> row(us.size());
      int differ = 0;
      for (float v : vs) {
        grid.row(v, row);
        for (std::size_t i = 0; i < us.size(); ++i)
          differ += sameBits(row[i], evaluateHeight(desc, {us[i], v})) ? 0 : 1;
      }
      EXPECT_EQ(differ, 0) << heightFunctionName(f) << " amplitude " << amplitude << " frequency "
                           << frequency;
    }
  }
}

TEST(HeightGridTest, TexelCentresAreTheBakesSamplePoints) {
  const std::vector<float> c = texelCentres(5);
  ASSERT_EQ(c.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c[std::size_t(i)], (static_cast<float>(i) + 0.5f) / 5.0f);
  EXPECT_TRUE(texelCentres(0).empty());
}

TEST(BakeNormalMapTest, BandsGiveTheBytesOfTheWholeField) {
  const HeightDesc desc{.function = HeightFunction::Bricks, .amplitude = 0.03f, .frequency = 5.0f};
  for (NormalMapFormat format : {NormalMapFormat::Rgb8, NormalMapFormat::Rg8, NormalMapFormat::Rgb16}) {
    for (auto [w, h] : {std::pair{37, 53}, std::pair{64, 16}, std::pair{9, 1}}) {
      const ImageData banded = bakeNormalMap(desc, w, h, 1.5f, 0.75f, format);
      const ImageData whole = encodeNormals(sampleNormals(desc, w, h, 1.5f, 0.75f), format,
                                            NormalConvention::OpenGl, NormalMapAlpha::Opaque);
      EXPECT_EQ(banded.width, whole.width);
      EXPECT_EQ(banded.height, whole.height);
      EXPECT_EQ(banded.channels, whole.channels);
      EXPECT_EQ(banded.type, whole.type);
      EXPECT_TRUE(banded.pixels == whole.pixels) << w << "x" << h << " format " << int(format);
    }
  }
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

// RG8 keeps the x and y codes of the RGB8 bake (same rounding) and nothing else.
TEST(BakeNormalMapTest, Rg8HoldsTheRgb8BakesXAndY) {
  const HeightDesc desc{.function = HeightFunction::Bumps, .amplitude = 0.05f, .frequency = 3.0f};
  const ImageData rgb = bakeNormalMap(desc, 24, 16, 1.0f, 0.5f, NormalMapFormat::Rgb8);
  const ImageData rg = bakeNormalMap(desc, 24, 16, 1.0f, 0.5f, NormalMapFormat::Rg8);
  ASSERT_EQ(rg.channels, 2);
  ASSERT_EQ(rg.type, PixelType::U8);
  ASSERT_EQ(rg.pixels.size(), 24u * 16u * 2u);
  int tilted = 0;
  for (std::size_t i = 0; i < 24u * 16u; ++i) {
    EXPECT_EQ(rg.data<std::uint8_t>()[2 * i], rgb.data<std::uint8_t>()[4 * i]);
    EXPECT_EQ(rg.data<std::uint8_t>()[2 * i + 1], rgb.data<std::uint8_t>()[4 * i + 1]);
    tilted += rg.data<std::uint8_t>()[2 * i] != 128;
  }
  EXPECT_GT(tilted, 0) << "the bumps must tilt some normals";
}

TEST(NormalMapFormatTest, NamesRoundTripAndMapToVulkanFormats) {
  for (NormalMapFormat f : {NormalMapFormat::Rgb8, NormalMapFormat::Rg8, NormalMapFormat::Rgb16}) {
    auto parsed = parseNormalMapFormat(normalMapFormatName(f));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, f);
  }
  EXPECT_EQ(normalMapVkFormat(NormalMapFormat::Rg8), VK_FORMAT_R8G8_UNORM);
  EXPECT_EQ(normalMapVkFormat(NormalMapFormat::Rgb16), VK_FORMAT_R16G16B16A16_UNORM);
  auto bad = parseNormalMapFormat("bc5");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'bc5'"), std::string::npos);
}

TEST(HeightFunctionTest, BricksRunningBondLayout) {
  // f = 4: bricks 0.25 wide in u, rows 0.125 high in v; odd rows shifted by half a brick.
  const float a = 0.03f;
  const HeightDesc desc{.function = HeightFunction::Bricks, .amplitude = a, .frequency = 4.0f};
  const auto h = [&](float u, float v) { return evaluateHeight(desc, {u, v}).h; };
  EXPECT_FLOAT_EQ(h(0.125f, 0.0625f), a);     // centre of the first brick: the brick face
  EXPECT_FLOAT_EQ(h(0.0f, 0.0625f), 0.0f);    // vertical joint of row 0 at u = 0
  EXPECT_FLOAT_EQ(h(0.125f, 0.125f), 0.0f);   // horizontal joint between rows 0 and 1
  EXPECT_FLOAT_EQ(h(0.125f, 0.1875f), 0.0f);  // row 1: its joint is where row 0 has a centre
  EXPECT_FLOAT_EQ(h(0.0f, 0.1875f), a);       // ... and its brick centre above row 0's joint
  EXPECT_FLOAT_EQ(h(0.0f, 0.3125f), 0.0f);    // row 2 is like row 0 again
  // Between mortar and face the height is strictly in between (the rounded edge), and rises
  // monotonically from the joint to the face.
  float previous = -1.0f;
  for (int i = 0; i <= 20; ++i) {
    const float u = 0.25f * 0.5f * i / 20.0f;  // joint to mid-brick
    const float value = h(u, 0.0625f);
    EXPECT_GE(value, previous) << u;
    previous = value;
  }
  const float edge = h(0.25f * 0.5f * 0.1f, 0.0625f);  // 0.1 row from the joint: mid bevel
  EXPECT_GT(edge, 0.0f);
  EXPECT_LT(edge, a);
}

TEST(HeightFunctionTest, BricksAreSmoothAcrossRowBorders) {
  // At a row border the vertical joints jump by half a brick, but h and its gradient vanish there
  // on both sides, so h stays C1 (C2 in fact).
  const HeightDesc desc{.function = HeightFunction::Bricks, .amplitude = 1.0f, .frequency = 3.0f};
  const float border = 1.0f / 6.0f;  // rows are 1/(2f) high
  for (int i = 0; i < 50; ++i) {
    const float u = i / 50.0f;
    for (float v : {std::nextafter(border, 0.0f), std::nextafter(border, 1.0f)}) {
      const HeightSample s = evaluateHeight(desc, {u, v});
      EXPECT_LT(std::abs(s.h), 1e-6f) << u << ", " << v;
      EXPECT_LT(std::abs(s.dhdu), 1e-4f) << u << ", " << v;
      EXPECT_LT(std::abs(s.dhdv), 1e-4f) << u << ", " << v;
    }
  }
}

// The angle between two unit vectors, accurate also when it is tiny (acos is not).
float angleBetween(glm::vec3 a, glm::vec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

using EvaluateShape = SurfacePoint (*)(glm::vec2);

SurfacePoint unitPlane(glm::vec2 uv) { return evaluatePlane({.width = 2.0f, .height = 1.5f}, uv); }
SurfacePoint unitSphere(glm::vec2 uv) { return evaluateSphere({.radius = 1.0f}, uv); }
SurfacePoint defaultTorus(glm::vec2 uv) { return evaluateTorus({}, uv); }

TEST(DisplacedNormalTest, MatchesFiniteDifferencesOfDisplacedSurface) {
  // g = f + phi n, differentiated numerically (eps = 1e-3; the step actually taken is used).
  // Error budget per component of g_u: float rounding 1.2e-7 / 2e-3 ~ 6e-5 and truncation
  // eps^2/6 (|f'''| + |phi'''| + ...) ~ 1e-4, against |g_u|, |g_v| >= 2 pi 0.35 (1 - phi/r) ~ 2 on
  // the torus: about 1e-4 in the normal; 5e-4 leaves room. Blinn's normal is at least 4x further
  // off somewhere on the curved shapes (checked below), so the test can tell the two apart.
  const HeightDesc height{.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 3.0f};
  const struct {
    const char* name;
    EvaluateShape evaluate;
    float vMin, vMax;
  } shapes[] = {{"plane", unitPlane, 0.0f, 1.0f},
                {"sphere", unitSphere, 0.1f, 0.9f},
                {"torus", defaultTorus, 0.0f, 1.0f}};
  for (const auto& shape : shapes) {
    const auto displaced = [&](glm::vec2 uv) {
      const SurfacePoint p = shape.evaluate(uv);
      return p.position + evaluateHeight(height, uv).h * p.normal;
    };
    std::mt19937 rng(78);
    std::uniform_real_distribution<float> uDist(0.0f, 1.0f), vDist(shape.vMin, shape.vMax);
    float largestBlinnError = 0.0f, largestError = 0.0f;
    for (int i = 0; i < 300; ++i) {
      const glm::vec2 uv(uDist(rng), vDist(rng));
      constexpr float kEps = 1e-3f;
      const glm::vec2 u0 = uv - glm::vec2(kEps, 0), u1 = uv + glm::vec2(kEps, 0);
      const glm::vec2 v0 = uv - glm::vec2(0, kEps), v1 = uv + glm::vec2(0, kEps);
      const glm::vec3 gu = (displaced(u1) - displaced(u0)) / (u1.x - u0.x);
      const glm::vec3 gv = (displaced(v1) - displaced(v0)) / (v1.y - v0.y);
      const glm::vec3 reference = glm::normalize(glm::cross(gv, gu));
      const SurfacePoint p = shape.evaluate(uv);
      const HeightSample h = evaluateHeight(height, uv);
      const glm::vec3 exact = displacedNormal(p, h);
      EXPECT_NEAR(glm::length(exact), 1.0f, 1e-6f);
      EXPECT_LE(glm::length(exact - reference), 5e-4f)
          << shape.name << " at " << uv.x << ", " << uv.y;
      largestBlinnError = std::max(largestBlinnError, angleBetween(blinnNormal(p, h), exact));
      largestError = std::max(largestError, glm::length(exact - reference));
    }
    RecordProperty(std::string(shape.name) + "_fd_error", std::to_string(largestError));
    RecordProperty(std::string(shape.name) + "_blinn_error", std::to_string(largestBlinnError));
    if (shape.evaluate != unitPlane) {
      EXPECT_GT(largestBlinnError, 2e-3f) << shape.name;
    }
  }
}

TEST(BlinnNormalTest, EqualsDisplacedNormalOnPlane) {
  // n_u = n_v = 0 on a plane: the terms Blinn drops are zero, so N + D is exact.
  for (HeightFunction f : kFunctions) {
    const HeightDesc height{.function = f, .amplitude = 0.1f, .frequency = 3.0f};
    std::mt19937 rng(1978);
    std::uniform_real_distribution<float> dist(0.0f, 1.0f);
    for (int i = 0; i < 500; ++i) {
      const glm::vec2 uv(dist(rng), dist(rng));
      const SurfacePoint p = unitPlane(uv);
      const HeightSample h = evaluateHeight(height, uv);
      EXPECT_LE(angleBetween(blinnNormal(p, h), displacedNormal(p, h)), 1e-5f)
          << heightFunctionName(f) << " at " << uv.x << ", " << uv.y;
      // And both are the tangent-space normal mapped through (T, B, N) with B = -f_v/|f_v|:
      // the bake (tangentSpaceNormal) and the analytic bump agree on a plane.
      const glm::vec3 t = tangentSpaceNormal(h, 2.0f, 1.5f);
      const glm::vec3 world = t.x * glm::vec3(1, 0, 0) + t.y * glm::vec3(0, 1, 0) + t.z * p.normal;
      EXPECT_LE(angleBetween(blinnNormal(p, h), world), 1e-5f);
    }
  }
}

TEST(BlinnNormalTest, ErrorOnSphereGrowsWithAmplitude) {
  // On a sphere of radius r, n_u = f_u / r, so the exact tangents are (1 + phi/r) f_u + phi_u n and
  // the exact normal is along N + D / (1 + phi/r) while Blinn's is along N + D (D tangent). With
  // t = |D|/|N| (the tilt) the angle between them is atan(t) - atan(t / (1 + phi/r)) ~ t phi / r:
  // for phi = a g, both t and phi grow with a, so the angle grows like a^2, and the error relative
  // to the tilt (the bump itself) grows like a: ratios 4 and 2 per doubling, to first order.
  // Amplitudes small enough that the next order (t^2, phi/r ~ 1e-2) stays under 10%.
  const float amplitudes[] = {0.005f, 0.01f, 0.02f};
  float absolute[3] = {}, relative[3] = {};
  for (int k = 0; k < 3; ++k) {
    const HeightDesc height{
        .function = HeightFunction::Sines, .amplitude = amplitudes[k], .frequency = 4.0f};
    double sumError = 0.0, sumTilt = 0.0;
    for (int j = 0; j < 30; ++j) {
      for (int i = 0; i < 30; ++i) {
        const glm::vec2 uv((i + 0.5f) / 30.0f, 0.2f + 0.6f * (j + 0.5f) / 30.0f);
        const SurfacePoint p = unitSphere(uv);
        const HeightSample h = evaluateHeight(height, uv);
        const glm::vec3 exact = displacedNormal(p, h);
        sumError += angleBetween(blinnNormal(p, h), exact);
        sumTilt += angleBetween(exact, p.normal);
      }
    }
    absolute[k] = static_cast<float>(sumError);
    relative[k] = static_cast<float>(sumError / sumTilt);
  }
  for (int k = 0; k + 1 < 3; ++k) {
    EXPECT_NEAR(relative[k + 1] / relative[k], 2.0f, 0.2f) << "amplitude " << amplitudes[k];
    EXPECT_NEAR(absolute[k + 1] / absolute[k], 4.0f, 0.4f) << "amplitude " << amplitudes[k];
  }
}

}  // namespace
}  // namespace wrinkle
