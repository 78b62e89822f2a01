// compareImages without OpenImageIO: the figures of OpenImageIO 2.4's ImageBufAlgo::compare and
// the difference image its absdiff and mul give, computed here so that a golden run never loads
// OIIO's ~250 libraries (~0.4 s) for PNG goldens. Each rule below is OIIO's, so that verdicts and
// figures stay what they were: tests/image/test_image_compare.cpp checks them against OIIO's own
// (compareImagesWithImageIo) on every pixel type and channel count.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "image/image_data.h"
#include "image/image_compare.h"

namespace wrinkle {
namespace {

// A stored value as OIIO's iterators read it: integer codes times the reciprocal of the largest
// code, in float (not divided: x * (1 / 255.0f) differs from x / 255.0f for some codes).
template <class T>
float toFloat(T v) {
  if constexpr (std::is_same_v<T, float>) {
    return v;
  } else {
    constexpr float kScale = 1.0f / float(std::numeric_limits<T>::max());
    return float(v) * kScale;
  }
}

// A float stored into an integer image as OIIO does: times the largest code, plus a half away from
// zero, clamped, truncated.
template <class T>
T fromFloat(float v) {
  if constexpr (std::is_same_v<T, float>) {
    return v;
  } else {
    constexpr float kMax = float(std::numeric_limits<T>::max());
    float s = v * kMax;
    s += s < 0 ? -0.5f : 0.5f;
    return T(std::clamp(s, 0.0f, kMax));
  }
}

// kIntegers: values of an integer image, all finite and in [0, 1], which lets OIIO's special
// cases go: the PSNR peak stays 1, and a difference over the threshold always has a non-zero mean
// magnitude (the relative test passes exactly when the difference is not 0).
template <bool kIntegers>
struct Accumulator {
  ImageComparison out;
  double batchError = 0, batchSquared = 0;
  float maxValue = 1.0f;  // PSNR's peak: 1, or the largest magnitude seen
  bool failed = false;    // the current pixel already counted
  double failThreshold = 0;
  std::size_t maxAt = 0;  // the value index of maxError

  // One channel of one pixel, value index `at` (OIIO's compare_value). NaN matches NaN and Inf
  // matches Inf; any other non-finite pair makes the largest error infinite, once.
  void value(float a, float b, std::size_t at) {
    if constexpr (!kIntegers) {
      if (!std::isfinite(a) || !std::isfinite(b)) {
        if (std::isnan(a) == std::isnan(b) && std::isinf(a) == std::isinf(b)) return;
        if (std::isfinite(out.maxError)) {
          out.maxError = std::numeric_limits<float>::infinity();
          maxAt = at;
          return;
        }
      }
    }
    if constexpr (!kIntegers) maxValue = std::max(maxValue, std::max(std::fabs(a), std::fabs(b)));  // NaN stays out
    const double f = std::fabs(a - b);  // the difference in float, as OIIO takes it
    batchError += f;
    batchSquared += f * f;
    // !(f <= m) rather than f > m: a NaN difference counts.
    if (!(f <= out.maxError)) out.maxError = f, maxAt = at;
    if (failed || f <= failThreshold) return;
    if constexpr (kIntegers) {
      if (f > 0) ++out.failPixels, failed = true;
    } else {
      const float aAbs = std::fabs(a), bAbs = std::fabs(b);
      const float meanAbs = float(double(aAbs) * 0.5 + double(bAbs) * 0.5);
      // OIIO also asks the difference relative to the mean magnitude to pass a threshold, 0 here:
      // which only leaves out a NaN or zero mean (NaN against Inf does not fail).
      const double relative = meanAbs > 0.0f ? f / meanAbs : 0.0;
      if (!(relative <= 0.0)) ++out.failPixels, failed = true;
    }
  }
};

template <class T>
ImageComparison compareTyped(const ImageData& a, const ImageData& b, double failThreshold) {
  Accumulator<!std::is_same_v<T, float>> acc;
  acc.failThreshold = double(float(failThreshold));  // OIIO takes the threshold as a float
  const T* pa = a.data<T>();
  const T* pb = b.data<T>();
  const std::size_t n = std::size_t(a.channels);
  const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
  // OIIO sums in batches of 4096 pixels (less cancellation): the same order gives the same sums.
  constexpr std::size_t kBatch = 4096;
  double total = 0, totalSquared = 0;
  for (std::size_t start = 0; start < pixels; start += kBatch) {
    acc.batchError = acc.batchSquared = 0;
    const std::size_t end = std::min(pixels, start + kBatch) * n;
    for (std::size_t i = start * n; i < end; i += n) {
      // An integer pixel stored alike adds +0 to every sum and neither a maximum nor a failure:
      // skipping it changes no bit of the figures (most pixels of a passing golden).
      if constexpr (!std::is_same_v<T, float>)
        if (std::memcmp(pa + i, pb + i, n * sizeof(T)) == 0) continue;
      acc.failed = false;
      for (std::size_t c = 0; c < n; ++c) acc.value(toFloat(pa[i + c]), toFloat(pb[i + c]), i + c);
    }
    total += acc.batchError;
    totalSquared += acc.batchSquared;
  }
  const double values = double(pixels) * double(n);
  ImageComparison& out = acc.out;
  out.meanError = total / values;
  out.rmsError = std::sqrt(totalSquared / values);
  out.psnr = 20.0 * std::log10(acc.maxValue / out.rmsError);
  out.pixels = pixels;
  out.maxChannel = int(acc.maxAt % n);
  out.maxX = int(acc.maxAt / n % std::size_t(a.width));
  out.maxY = int(acc.maxAt / n / std::size_t(a.width));
  return out;
}

// |a - b| of the first three channels stored in the images' type, times `gain` stored again, then
// as 8 bits (OIIO's absdiff, mul and get_pixels); a grey image's first channel goes to all three.
template <class T>
ImageData diffTyped(const ImageData& a, const ImageData& b, float gain) {
  ImageData out = ImageData::make(a.width, a.height, 3, PixelType::U8);
  const T* pa = a.data<T>();
  const T* pb = b.data<T>();
  const int n = a.channels;
  const int colour = std::min(n, 3);
  std::uint8_t* po = out.data<std::uint8_t>();
  const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
  for (std::size_t i = 0; i < pixels; ++i) {
    std::array<std::uint8_t, 3> rgb{};
    for (int c = 0; c < colour; ++c) {
      const T d = fromFloat<T>(std::fabs(toFloat(pa[i * n + c]) - toFloat(pb[i * n + c])));
      rgb[c] = fromFloat<std::uint8_t>(toFloat(fromFloat<T>(toFloat(d) * gain)));
    }
    if (colour < 3) rgb[1] = rgb[2] = rgb[0];
    std::copy(rgb.begin(), rgb.end(), po + 3 * i);
  }
  return out;
}

}  // namespace

Status checkComparable(const ImageData& a, const ImageData& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.type != b.type)
    return Error{"the images differ in layout: " + std::to_string(a.width) + "x" + std::to_string(a.height) + "x" +
                 std::to_string(a.channels) + " " + pixelTypeName(a.type) + " against " + std::to_string(b.width) +
                 "x" + std::to_string(b.height) + "x" + std::to_string(b.channels) + " " + pixelTypeName(b.type)};
  if (a.pixels.size() != a.byteSize() || b.pixels.size() != b.byteSize() || a.pixels.empty())
    return Error{"an image to compare holds no pixels or the wrong number of bytes"};
  return {};
}

Result<ImageComparison> compareImages(const ImageData& a, const ImageData& b, double failThreshold,
                                      ImageData* diff, float diffGain) {
  if (Status s = checkComparable(a, b); !s) return s.error();
  switch (a.type) {
    case PixelType::U8:
      if (diff) *diff = diffTyped<std::uint8_t>(a, b, diffGain);
      return compareTyped<std::uint8_t>(a, b, failThreshold);
    case PixelType::U16:
      if (diff) *diff = diffTyped<std::uint16_t>(a, b, diffGain);
      return compareTyped<std::uint16_t>(a, b, failThreshold);
    case PixelType::F32:
      if (diff) *diff = diffTyped<float>(a, b, diffGain);
      return compareTyped<float>(a, b, failThreshold);
  }
  return Error{"unknown pixel type"};
}

}  // namespace wrinkle
