// compareImages computes OpenImageIO's figures itself (image/image_compare.cpp): here it must give
// the very numbers, verdicts and difference images of OIIO's own compare (compareImagesWithImageIo),
// for every pixel type and channel count, over several 4096-pixel batches, with and without
// failing pixels, ties for the largest error, values above 1 and non-finite floats.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "image/image_data.h"

namespace wrinkle {
namespace {

// A pseudo-random image and a copy of it changed in about `changed` of its values by up to
// `spread` (in [0, 1] units; clamped to the type's range for integers).
struct Pair {
  ImageData a, b;
};

template <class T>
void fill(ImageData& a, ImageData& b, std::mt19937& rng, double changed, double spread) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  T* pa = a.data<T>();
  T* pb = b.data<T>();
  const std::size_t n = a.byteSize() / sizeof(T);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = unit(rng);
    const double d = unit(rng) < changed ? (unit(rng) * 2 - 1) * spread : 0.0;
    if constexpr (std::is_same_v<T, float>) {
      pa[i] = float(v * 2.5 - 1.25);  // some magnitudes above 1: PSNR's peak follows them
      pb[i] = float(v * 2.5 - 1.25 + d);
    } else {
      constexpr double kMax = std::numeric_limits<T>::max();
      pa[i] = T(std::lround(v * kMax));
      pb[i] = T(std::lround(std::clamp(v + d, 0.0, 1.0) * kMax));
    }
  }
}

Pair makePair(PixelType type, int channels, unsigned seed, double changed, double spread) {
  Pair p{ImageData::make(67, 71, channels, type), ImageData::make(67, 71, channels, type)};  // 4757 pixels
  std::mt19937 rng(seed);
  if (type == PixelType::U8) fill<std::uint8_t>(p.a, p.b, rng, changed, spread);
  if (type == PixelType::U16) fill<std::uint16_t>(p.a, p.b, rng, changed, spread);
  if (type == PixelType::F32) fill<float>(p.a, p.b, rng, changed, spread);
  return p;
}

// Every figure bit for bit (NaN equal to NaN), and the difference image byte for byte.
void expectSameAsImageIo(const ImageData& a, const ImageData& b, double threshold, const std::string& what) {
  SCOPED_TRACE(what);
  ImageData diff, diffIo;
  auto ours = compareImages(a, b, threshold, &diff, 8.0f);
  auto theirs = compareImagesWithImageIo(a, b, threshold, &diffIo, 8.0f);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  ASSERT_TRUE(theirs.ok()) << theirs.error().message;
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_PRED2(same, ours->meanError, theirs->meanError);
  EXPECT_PRED2(same, ours->rmsError, theirs->rmsError);
  EXPECT_PRED2(same, ours->psnr, theirs->psnr);
  EXPECT_PRED2(same, ours->maxError, theirs->maxError);
  EXPECT_EQ(ours->failPixels, theirs->failPixels);
  EXPECT_EQ(ours->pixels, theirs->pixels);
  EXPECT_EQ(ours->maxX, theirs->maxX);
  EXPECT_EQ(ours->maxY, theirs->maxY);
  EXPECT_EQ(ours->maxChannel, theirs->maxChannel);
  EXPECT_EQ(diff.width, diffIo.width);
  EXPECT_EQ(diff.channels, diffIo.channels);
  EXPECT_TRUE(diff.pixels == diffIo.pixels) << "difference images differ";
}

TEST(ImageCompareTest, FiguresAndDiffAreOpenImageIosForEveryLayout) {
  unsigned seed = 1;
  for (PixelType type : {PixelType::U8, PixelType::U16, PixelType::F32})
    for (int channels = 1; channels <= 4; ++channels)
      for (double spread : {0.004, 0.02, 0.3})
        for (double threshold : {0.0, 2.5 / 255.0, 0.01}) {
          const Pair p = makePair(type, channels, seed++, 0.05, spread);
          expectSameAsImageIo(p.a, p.b, threshold,
                              std::string(pixelTypeName(type)) + ", " + std::to_string(channels) + " channels, spread " +
                                  std::to_string(spread) + ", threshold " + std::to_string(threshold));
        }
}

TEST(ImageCompareTest, IdenticalImagesMatchOpenImageIo) {
  const Pair p = makePair(PixelType::U8, 4, 7, 0.0, 0.0);
  expectSameAsImageIo(p.a, p.a, 0.5 / 255.0, "identical (infinite PSNR)");
  auto r = compareImages(p.a, p.a, 0.5 / 255.0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->failPixels, 0u);
  EXPECT_EQ(r->maxError, 0.0);
}

// A golden's layout (8-bit RGBA) with a few pixels off by exactly the threshold's codes and one
// more: the verdict turns on "at most N codes" under OIIO's float rounding.
TEST(ImageCompareTest, CodesAtTheThresholdCountAsOpenImageIoCountsThem) {
  Pair p = makePair(PixelType::U8, 4, 11, 0.0, 0.0);
  auto* b = p.b.data<std::uint8_t>();
  for (int i = 0; i < 40; ++i) b[i * 97] = std::uint8_t(b[i * 97] >= 128 ? b[i * 97] - (i % 5) : b[i * 97] + (i % 5));
  for (int codes = 0; codes <= 4; ++codes) expectSameAsImageIo(p.a, p.b, (codes + 0.5) / 255.0, std::to_string(codes) + " codes");
  auto r = compareImages(p.a, p.b, 2.5 / 255.0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->failPixels, 16u);  // the 3- and 4-code changes (i % 5 in {3, 4}, 8 each)
  EXPECT_EQ(std::lround(r->maxError * 255), 4);
}

TEST(ImageCompareTest, NonFiniteFloatsMatchOpenImageIo) {
  Pair p = makePair(PixelType::F32, 4, 13, 0.1, 0.05);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  float* a = p.a.data<float>();
  float* b = p.b.data<float>();
  a[10] = b[10] = nan;  // NaN matches NaN
  a[20] = b[20] = inf;  // Inf matches Inf
  expectSameAsImageIo(p.a, p.b, 0.01, "matching NaN and Inf");
  a[5000] = nan;  // against a finite value: the largest error becomes infinite
  expectSameAsImageIo(p.a, p.b, 0.01, "one NaN against a value");
  b[9000] = inf;
  a[12000] = -inf;
  expectSameAsImageIo(p.a, p.b, 0.01, "NaN and Infs against values");
  a[13000] = nan;  // NaN against Inf once the largest error is infinite: OIIO's NaN difference
  b[13000] = inf;
  expectSameAsImageIo(p.a, p.b, 0.01, "NaN against Inf");
}

TEST(ImageCompareTest, LayoutsThatDifferAreAnError) {
  const ImageData a = ImageData::make(4, 4, 4, PixelType::U8);
  const ImageData b = ImageData::make(4, 4, 3, PixelType::U8);
  auto r = compareImages(a, b, 0.01);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("differ in layout: 4x4x4 8-bit against 4x4x3 8-bit"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(compareImages(ImageData{}, ImageData{}, 0.01).ok());
}

}  // namespace
}  // namespace wrinkle
