// The texels Texture::create uploads (texture.h: mipChainLayout, writeMipChain): level 0 as
// stored, each level below from the one above in float, rounded once. Each level's rows are
// written once, at the layout's row pitch (a staging buffer's tight rows or a linear image's
// rowPitch), in one row band per core where the level is large. The common maps (8-bit RGB or
// RGBA colour into RGBA8, 8-bit normal maps into UNORM8) take straight loops over levels held as
// planes (one channel's values after another's, per row), which the compiler vectorises where no
// table is read; they write the same bytes as the general path
// (tests/gpu/test_mip_chain_identity.cpp).
#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "core/huge_pages.h"
#include "core/workers.h"
#include "gpu/texture.h"
#include "gpu/texture_format.h"
#include "image/normal_map.h"

namespace wrinkle {
namespace {

// fn(y0, y1) over [0, rows) split into one band per core, run on the process's workers
// (core/workers.h): the first mips of a 2048^2 map are ~10^7 independent texel reductions. Small
// levels stay on this thread.
template <class Fn>
void forRowBands(std::uint32_t rows, std::size_t texels, const Fn& fn) {
  const auto cores = std::uint32_t(parallelThreads());
  const std::uint32_t bands = texels < (std::size_t(1) << 18) ? 1u : std::min(cores, rows);
  if (bands == 1) {
    fn(0, rows);
    return;
  }
  forEachInParallel(bands, [&](std::size_t b) {
    fn(std::uint32_t(rows * b / bands), std::uint32_t(rows * (b + 1) / bands));
  });
}

float srgbToLinear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

// 8-bit values both ways without a pow or a division per texel (2048^2 colour maps have 12M
// channels): the 256 decoded values (and 2 v - 1, a normal's component), and the linear values
// halfway between consecutive sRGB codes, so that encoding is round(255 * srgb(l)): the count of
// those at or below l, searched from where the bucket of l's float bits starts.
struct ByteTables {
  float decode[256];
  float unorm[256];                           // b / 255, the UNORM value
  float normalDecode[256], normalUnorm[256];  // 2 v - 1 of each
  float threshold[256];                       // [255]: +infinity, which no value reaches
  std::uint32_t firstKey = 0;
  std::vector<std::uint8_t> start;  // per key (float bits >> 16) from firstKey's
  static constexpr std::uint32_t kOneBits = 0x3f800000;  // 1.0f
  // The same per key from 0 (+0.0) to 1.0's; an array, not a vector, so that the encode's loops
  // need not reload where it lies after each store.
  std::array<std::uint8_t, (kOneBits >> 16) + 1> fromZero{};

  ByteTables() {
    for (int i = 0; i < 256; ++i) decode[i] = srgbToLinear(float(i) / 255.0f);
    for (int i = 0; i < 256; ++i) unorm[i] = float(i) / 255.0f;
    for (int i = 0; i < 256; ++i) normalDecode[i] = 2 * decode[i] - 1;
    for (int i = 0; i < 256; ++i) normalUnorm[i] = 2 * unorm[i] - 1;
    for (int i = 0; i < 255; ++i) threshold[i] = srgbToLinear((float(i) + 0.5f) / 255.0f);
    firstKey = std::bit_cast<std::uint32_t>(threshold[0]) >> 16;
    const std::uint32_t lastKey = std::bit_cast<std::uint32_t>(threshold[254]) >> 16;
    for (std::uint32_t key = firstKey; key <= lastKey; ++key) {
      const float lowest = std::bit_cast<float>(key << 16);
      start.push_back(
          std::uint8_t(std::upper_bound(threshold, threshold + 255, lowest) - threshold));
    }
    threshold[255] = std::numeric_limits<float>::infinity();
    for (std::uint32_t key = 0; key <= kOneBits >> 16; ++key) {
      const float lowest = std::bit_cast<float>(key << 16);
      fromZero[key] =
          std::uint8_t(std::upper_bound(threshold, threshold + 255, lowest) - threshold);
    }
    // encodeSrgbUnit takes one step from its bucket's code: no bucket holds two thresholds (one
    // spans 0.44 of a code at most, near 1). Checked here, as the tables are made.
    for (std::size_t key = 0; key + 1 < fromZero.size(); ++key)
      if (fromZero[key + 1] - fromZero[key] > 1)
        throw std::logic_error("mip chain: an sRGB encode bucket holds two thresholds");
  }
  // encodeSrgb(linear) with fewer steps for linear in [+0, 1] (a box mean of decoded values):
  // the count of thresholds at or below it, from its bucket's, where threshold[255] stops it.
  std::uint8_t encodeSrgbUnit(float linear) const {
    const auto bits = std::bit_cast<std::uint32_t>(linear);
    if (bits > kOneBits) return encodeSrgb(linear);  // above 1, negative (-0 too) or NaN
    const std::uint32_t code = fromZero[bits >> 16];
    return std::uint8_t(code + (threshold[code] <= linear ? 1u : 0u));
  }
  // The first threshold above `linear`: 0 below the first, 255 from the last on (and for NaN).
  std::uint8_t encodeSrgb(float linear) const {
    if (linear < threshold[0]) return 0;
    if (!(linear < threshold[254])) return 255;
    std::uint32_t code = start[(std::bit_cast<std::uint32_t>(linear) >> 16) - firstKey];
    code += threshold[code] <= linear
                ? 1u
                : 0u;  // a bucket spans less than a code (0.44 at most, near 1)
    while (threshold[code] <= linear)
      ++code;  // so never taken; stops by threshold[254] at the latest
    return std::uint8_t(code);
  }
};
const ByteTables& byteTables() {
  static const ByteTables tables;
  return tables;
}

// round(clamp(v, 0, 1) * maxValue), halves away from zero (std::lround) without its call: x - r
// is exact for x below 2^23.
std::uint32_t roundUnorm(float v, float maxValue) {
  const float x = std::clamp(v, 0.0f, 1.0f) * maxValue;
  const auto r = static_cast<std::uint32_t>(x);
  return r + (x - float(r) >= 0.5f ? 1u : 0u);
}

// Stores linear values as the format holds them.
struct Encoder {
  FormatInfo fi;
  bool srgb;
  const ByteTables& tables = byteTables();
  int channelBytes() const { return fi.bytesPerTexel / fi.channels; }
  void store(float v, int c, std::byte* dst) const {
    if (srgb && c != 3) {
      *dst = std::byte(tables.encodeSrgbUnit(v));
    } else if (fi.type == PixelType::U8) {
      *dst = std::byte(static_cast<std::uint8_t>(roundUnorm(v, 255.0f)));
    } else if (fi.type == PixelType::U16) {
      const auto u = static_cast<std::uint16_t>(roundUnorm(v, 65535.0f));
      std::memcpy(dst, &u, 2);
    } else if (channelBytes() == 4) {
      std::memcpy(dst, &v, 4);
    } else {
      const std::uint16_t h = glm::packHalf1x16(v);
      std::memcpy(dst, &h, 2);
    }
  }
};

// The texels the chain is made from, tight rows with channels interleaved: an ImageData's pixels,
// or level 0 as already written into the texture's memory (writeMipLevelsFromWidenedLevel0).
struct Pixels {
  int width, height, channels;
  PixelType type;
  const std::byte* bytes;
  // Samples from one texel to the next: `channels`, but 4 for RGB held as RGBA with alpha 1 (a
  // level 0 decoded into place), which only the 8-bit loops of 3-channel sources read.
  int stride = channels;
  template <class T>
  const T* data() const {
    return reinterpret_cast<const T*>(bytes);
  }
};
Pixels pixelsOf(const ImageData& image) {
  return {image.width, image.height,        image.channels,
          image.type,  image.pixels.data(), image.channels};
}

// Where a level's rows go: row y at base + y * pitch.
struct Rows {
  std::byte* base;
  std::size_t pitch;
  std::byte* row(std::uint32_t y) const { return base + std::size_t(y) * pitch; }
};
Rows rowsOf(const MipChainLayout& layout, std::size_t m, std::span<std::byte> out) {
  return {out.data() + layout.regions[m].offset, std::size_t(layout.rowPitches[m])};
}

// Level 0's texel bytes for `count` texels from texel `first` of `src`, written to `out`: widens
// RGB to RGBA (alpha = 1), converts float to half where the format holds half floats. Same
// channel count and an integer type: one copy.
void writeTexels0(const Pixels& src, const FormatInfo& fi, std::size_t first, std::size_t count,
                  std::byte* out) {
  assert(src.stride == src.channels);
  if (src.channels == fi.channels && fi.type != PixelType::F32) {
    std::memcpy(out, src.bytes + first * fi.bytesPerTexel, count * fi.bytesPerTexel);
    return;
  }
  if (src.channels == 3 && fi.channels == 4 && fi.type == PixelType::U8) {  // most colour maps
    const std::uint8_t* from = src.data<std::uint8_t>() + first * 3;
    auto* to = reinterpret_cast<std::uint8_t*>(out);
    // Four bytes at a time (the fourth, the next texel's red, replaced by alpha), but the last
    // texel, whose fourth byte may lie past the source.
    for (std::size_t i = 0; i + 1 < count; ++i, from += 3, to += 4) {
      std::uint8_t texel[4];
      std::memcpy(texel, from, 4);
      texel[3] = 0xff;
      std::memcpy(to, texel, 4);
    }
    if (count > 0) to[0] = from[0], to[1] = from[1], to[2] = from[2], to[3] = 0xff;
    return;
  }
  const std::size_t size = pixelTypeSize(src.type);
  const Encoder one{fi, false};  // 1.0 as each type holds it, for a missing alpha
  for (std::size_t i = 0; i < count; ++i) {
    for (int c = 0; c < fi.channels; ++c) {
      std::byte* dst = out + (i * fi.channels + c) * one.channelBytes();
      if (c >= src.channels) {
        one.store(1.0f, c, dst);
        continue;
      }
      const std::byte* s = src.bytes + ((first + i) * src.channels + c) * size;
      if (fi.type == PixelType::F32 && one.channelBytes() == 2) {
        float f;
        std::memcpy(&f, s, 4);
        const std::uint16_t h = glm::packHalf1x16(f);
        std::memcpy(dst, &h, 2);
      } else {
        std::memcpy(dst, s, size);
      }
    }
  }
}

void writeLevel0(const Pixels& src, const FormatInfo& fi, const Rows& rows) {
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  forRowBands(h, std::size_t(w) * h, [&](std::uint32_t y0, std::uint32_t y1) {
    for (std::uint32_t y = y0; y < y1; ++y)
      writeTexels0(src, fi, std::size_t(y) * w, w, rows.row(y));
  });
}

// Level `level` of the chain: halves each side (at least 1). Odd sides drop their last row or
// column into the clamped neighbour, which is what a 2x2 box does at the border. Holds the
// channels [0, channels) of the texture (or alpha alone for a normal map); the texture's channels
// the source lacks are 1 at every level and not held.
struct Level {
  std::uint32_t width, height;
  int channels;
  // channels x width x height, linear values; on huge pages and not zero-filled first (every
  // value is written): fresh 4 KiB pages cost ~5 ms per MB here (core/huge_pages.h).
  HugeVector<float> texels;
};

Level downsample(const Level& src) {
  const int n = src.channels;
  Level dst{std::max(1u, src.width / 2), std::max(1u, src.height / 2), n, {}};
  dst.texels.resize(std::size_t(dst.width) * dst.height * n);
  forRowBands(dst.height, dst.texels.size() / std::max(n, 1),
              [&](std::uint32_t y0, std::uint32_t y1) {
                for (std::uint32_t y = y0; y < y1; ++y)
                  for (std::uint32_t x = 0; x < dst.width; ++x) {
                    const std::uint32_t xs[2] = {std::min(2 * x, src.width - 1),
                                                 std::min(2 * x + 1, src.width - 1)};
                    const std::uint32_t ys[2] = {std::min(2 * y, src.height - 1),
                                                 std::min(2 * y + 1, src.height - 1)};
                    float* out = &dst.texels[(std::size_t(y) * dst.width + x) * n];
                    for (int c = 0; c < n; ++c) {
                      float sum = 0;
                      for (auto sy : ys)
                        for (auto sx : xs)
                          sum += src.texels[(std::size_t(sy) * src.width + sx) * n + c];
                      out[c] = sum * 0.25f;
                    }
                  }
              });
  return dst;
}

// Channel c of source texel i as the float level 0 holds it: 8/16-bit normalized (8-bit sRGB
// colour decoded to linear), float as is, a missing alpha 1.
float sourceValue(const Pixels& src, std::size_t i, int c, bool srgb) {
  assert(src.stride == src.channels);  // only the 8-bit loops read a widened level 0
  if (c >= src.channels) return 1.0f;
  const std::size_t k = i * std::size_t(src.channels) + std::size_t(c);
  if (src.type == PixelType::U8) {
    const std::uint8_t b = src.data<std::uint8_t>()[k];
    return srgb && c != 3 ? byteTables().decode[b] : byteTables().unorm[b];
  }
  if (src.type == PixelType::U16) return float(src.data<std::uint16_t>()[k]) / 65535.0f;
  return src.data<float>()[k];
}

// The tables of an 8-bit source's channels: decoded (sRGB colour) or UNORM, as 2 v - 1 for a
// normal map; alpha is never decoded.
std::array<const float*, 4> byteTablesFor(int channels, bool srgb, bool normal) {
  const ByteTables& t = byteTables();
  std::array<const float*, 4> table{};
  for (int c = 0; c < channels; ++c) {
    const bool decode = srgb && c != 3;
    table[std::size_t(c)] =
        normal ? (decode ? t.normalDecode : t.normalUnorm) : (decode ? t.decode : t.unorm);
  }
  return table;
}

// fn(value) with value(i, c) = sourceValue(src, i, c, srgb) (normal: 2 v - 1), for 8-bit
// sources one table look-up per channel.
template <class Fn>
void withSourceValues(const Pixels& src, bool srgb, bool normal, const Fn& fn) {
  assert(src.stride == src.channels);
  if (src.type != PixelType::U8) {
    fn([&](std::size_t i, int c) {
      const float v = sourceValue(src, i, c, srgb);
      return normal ? 2 * v - 1 : v;
    });
    return;
  }
  const std::array<const float*, 4> table = byteTablesFor(src.channels, srgb, normal);
  const std::uint8_t* p = src.data<std::uint8_t>();
  const std::size_t sc = std::size_t(src.channels);
  fn([&, p, sc](std::size_t i, int c) {
    return table[std::size_t(c)][p[i * sc + std::size_t(c)]];
  });
}

// The 2 x 2 block of level 1's texel (x, y) in a w x h level 0: source texel indices in the
// order downsample() adds them (rows, then columns; clamped at an odd or single border).
std::array<std::size_t, 4> sourceBlock(std::uint32_t x, std::uint32_t y, std::uint32_t w,
                                       std::uint32_t h) {
  const std::size_t x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
  const std::size_t y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
  return {y0 * w + x0, y0 * w + x1, y1 * w + x0, y1 * w + x1};
}

// Level m's texel bytes from value(i, c), the linear value of channel c of texel i.
template <class Value>
void encodeLevel(std::uint32_t width, std::uint32_t height, const Encoder& enc, const Rows& rows,
                 const Value& value) {
  const int channels = enc.fi.channels, bytes = enc.channelBytes();
  forRowBands(height, std::size_t(width) * height, [&](std::uint32_t y0, std::uint32_t y1) {
    for (std::uint32_t y = y0; y < y1; ++y) {
      std::byte* out = rows.row(y);
      for (std::uint32_t x = 0; x < width; ++x)
        for (int c = 0; c < channels; ++c, out += bytes)
          enc.store(value(std::size_t(y) * width + x, c), c, out);
    }
  });
}

// Levels 1 and 2 in one pass over level 1, two of its rows at a time in each band: level 1 is
// stored as its rows are made and never held whole (a 2048^2 map's would be 12 MB of fresh
// memory), level 2 is kept for the levels below. make(y, row) makes level 1's row y (`rowItems`
// values of T), store(y, row) stores it; reduce(y, a, b) makes level 2's row y from level 1's
// rows 2y and 2y + 1 (the same row twice where level 1 has one, the clamped border of a 2x2 box).
// Without a level 2 (a chain of two levels), level 1 alone.
template <class T, class Make, class Store, class Reduce>
void firstTwoLevels(std::uint32_t width1, std::uint32_t height1, std::size_t rowItems, bool level2,
                    const Make& make, const Store& store, const Reduce& reduce) {
  const std::uint32_t pairs = level2 ? std::max(1u, height1 / 2) : (height1 + 1) / 2;
  forRowBands(pairs, std::size_t(width1) * height1, [&](std::uint32_t p0, std::uint32_t p1) {
    std::vector<T> a(rowItems), b(rowItems);
    for (std::uint32_t p = p0; p < p1; ++p) {
      const std::uint32_t ya = 2 * p, yb = std::min(2 * p + 1, height1 - 1);
      make(ya, a.data());
      store(ya, a.data());
      if (yb != ya) {
        make(yb, b.data());
        store(yb, b.data());
      }
      if (level2) reduce(p, a.data(), yb != ya ? b.data() : a.data());
    }
    // The last band: an odd level 1's last row, which level 2's box leaves out.
    for (std::uint32_t y = 2 * pairs; p1 == pairs && y < height1; ++y) {
      make(y, a.data());
      store(y, a.data());
    }
  });
}

// The columns of level 1 that level 2's texel x reduces (clamped at an odd or single border).
std::array<std::uint32_t, 2> pairColumns(std::uint32_t x, std::uint32_t width1) {
  return {std::min(2 * x, width1 - 1), std::min(2 * x + 1, width1 - 1)};
}

// roundUnorm(v, 255) in int, which the compiler vectorises (no unsigned conversion): the same
// byte for every v but NaN, which the fast paths never hold (means of table values and their
// renormalized vectors are finite).
inline std::uint32_t roundUnorm8(float v) {
  const float x = std::clamp(v, 0.0f, 1.0f) * 255.0f;
  const auto r = static_cast<std::int32_t>(x);
  return std::uint32_t(r + (x - float(r) >= 0.5f ? 1 : 0));
}

// Four bytes as one RGBA8 texel in memory order, whatever the host's byte order.
inline std::uint32_t packBytes(std::uint32_t r, std::uint32_t g, std::uint32_t b, std::uint32_t a) {
  if constexpr (std::endian::native == std::endian::little)
    return r | g << 8 | b << 16 | a << 24;
  else
    return r << 24 | g << 16 | b << 8 | a;
}

// A level below 0 of the 8-bit fast paths as planes: plane p of row y holds `width` values from
// row(y) + p * width (a colour map's channels; a normal map's x, y, z and alpha), so that the
// loops over a row's texels are straight loops over floats, which the compiler vectorises.
struct Planes {
  std::uint32_t width = 0, height = 0;
  int planes = 0;
  HugeVector<float> values;  // not zero-filled: every value is written
  Planes(std::uint32_t w, std::uint32_t h, int p) : width(w), height(h), planes(p) {
    values.resize(std::size_t(w) * h * std::size_t(p));
  }
  float* row(std::uint32_t y) { return values.data() + std::size_t(y) * width * planes; }
  const float* row(std::uint32_t y) const {
    return values.data() + std::size_t(y) * width * planes;
  }
};

// Each plane's 2 x 2 sums of the planar rows a and b (the same row twice at a clamped border) of
// `width` texels into the row `out` of outWidth = max(1, width / 2) texels, added in
// downsample()'s order (a's two columns, then b's, from 0): 2 x + 1 < width but for a width of
// 1, whose one column is read twice.
void sumPlaneRows(const float* a, const float* b, std::uint32_t width, int planes,
                  std::uint32_t outWidth, float* out) {
  for (int p = 0; p < planes; ++p) {
    const float *pa = a + std::size_t(p) * width, *pb = b + std::size_t(p) * width;
    float* o = out + std::size_t(p) * outWidth;
    if (width == 1) {
      o[0] = 0.0f + pa[0] + pa[0] + pb[0] + pb[0];
      continue;
    }
    for (std::uint32_t x = 0; x < outWidth; ++x) {
      float sum = 0;
      sum += pa[2 * x];
      sum += pa[2 * x + 1];
      sum += pb[2 * x];
      sum += pb[2 * x + 1];
      o[x] = sum;
    }
  }
}

// `count` values times 0.25: the mean of sums of four.
void quarter(float* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) values[i] *= 0.25f;
}

// The level below `src`: sumPlaneRows() of each pair of its rows, then finish(row, width) on
// each new row (the box mean, or the renormalized mean of a normal map).
template <class Finish>
Planes downsamplePlanes(const Planes& src, const Finish& finish) {
  Planes dst(std::max(1u, src.width / 2), std::max(1u, src.height / 2), src.planes);
  forRowBands(dst.height, std::size_t(dst.width) * dst.height,
              [&](std::uint32_t y0, std::uint32_t y1) {
                for (std::uint32_t y = y0; y < y1; ++y) {
                  sumPlaneRows(src.row(std::min(2 * y, src.height - 1)),
                               src.row(std::min(2 * y + 1, src.height - 1)), src.width, src.planes,
                               dst.width, dst.row(y));
                  finish(dst.row(y), dst.width);
                }
              });
  return dst;
}

// store(row, width, to) for each row of a planar level.
template <class Store>
void storePlanes(const Planes& level, const Rows& rows, const Store& store) {
  forRowBands(level.height, std::size_t(level.width) * level.height,
              [&](std::uint32_t y0, std::uint32_t y1) {
                for (std::uint32_t y = y0; y < y1; ++y)
                  store(level.row(y), level.width, rows.row(y));
              });
}

// The levels below 0 of an 8-bit fast path, every level held as `planes` planes: level 1 made
// (make(y, row)) two rows at a time and stored (store(row, width, to)), level 2 summed from those
// rows (sumPlaneRows) and finished (finish(row, width): the box mean or the renormalized mean),
// each level below from the one above in the same way.
template <class Make, class Store, class Finish>
void writePlanarLevels(const MipChainLayout& layout, std::span<std::byte> out, int planes,
                       const Make& make, const Store& store, const Finish& finish) {
  const std::uint32_t w1 = layout.regions[1].width, h1 = layout.regions[1].height;
  const bool level2 = layout.regions.size() > 2;
  Planes below(level2 ? std::max(1u, w1 / 2) : 0, level2 ? std::max(1u, h1 / 2) : 0, planes);
  const Rows rows1 = rowsOf(layout, 1, out);
  firstTwoLevels<float>(
      w1, h1, std::size_t(w1) * planes, level2, make,
      [&](std::uint32_t y, const float* row) { store(row, w1, rows1.row(y)); },
      [&](std::uint32_t y, const float* a, const float* b) {
        sumPlaneRows(a, b, w1, planes, below.width, below.row(y));
        finish(below.row(y), below.width);
      });
  for (std::size_t m = 2; m < layout.regions.size(); ++m) {
    if (m > 2) below = downsamplePlanes(below, finish);
    storePlanes(below, rowsOf(layout, m, out), store);
  }
}

// Level 1's row y (SC planes of w1 values) from an 8-bit source of SC channels, ST bytes from one
// texel to the next (w x h): each channel's box mean of the decoded values, the four added in
// sourceBlock()'s order from 0 and times 0.25 as downsample() does, so the same bits as the
// general path, without its per-channel indirection.
template <int SC, int ST = SC>
void boxRow8(const std::uint8_t* src, std::uint32_t w, std::uint32_t h, std::uint32_t w1,
             std::uint32_t y, const std::array<const float*, 4>& table, float* row) {
  const std::uint8_t* r0 = src + std::size_t(std::min(2 * y, h - 1)) * w * ST;
  const std::uint8_t* r1 = src + std::size_t(std::min(2 * y + 1, h - 1)) * w * ST;
  for (std::uint32_t x = 0; x < w1; ++x) {
    const std::size_t a = std::size_t(std::min(2 * x, w - 1)) * ST;
    const std::size_t b = std::size_t(std::min(2 * x + 1, w - 1)) * ST;
    for (int c = 0; c < SC; ++c) {
      const float* t = table[std::size_t(c)];
      float sum = 0;
      sum += t[r0[a + c]];
      sum += t[r0[b + c]];
      sum += t[r1[a + c]];
      sum += t[r1[b + c]];
      row[std::size_t(c) * w1 + x] = sum * 0.25f;
    }
  }
}

// A planar row of `count` texels of SC linear channels as RGBA8 (sRGB colour or UNORM), rounded
// as Encoder::store rounds them; alpha 1 where SC is 3. Each channel's codes a block at a time,
// then whole texels.
template <int SC, bool Srgb>
void storeRgba8Row(const float* row, std::uint32_t count, std::byte* to) {
  const ByteTables& t = byteTables();
  constexpr std::uint32_t kBlock = 256;
  std::uint32_t codes[4][kBlock];
  std::uint32_t texels[kBlock];
  for (std::uint32_t x0 = 0; x0 < count; x0 += kBlock) {
    const std::uint32_t n = std::min(kBlock, count - x0);
    for (int c = 0; c < 3; ++c) {
      const float* from = row + std::size_t(c) * count + x0;
      std::uint32_t* code = codes[c];
      if constexpr (Srgb) {
        for (std::uint32_t i = 0; i < n; ++i) code[i] = t.encodeSrgbUnit(from[i]);
      } else {
        for (std::uint32_t i = 0; i < n; ++i) code[i] = roundUnorm8(from[i]);
      }
    }
    if constexpr (SC == 4) {
      const float* from = row + 3 * std::size_t(count) + x0;
      for (std::uint32_t i = 0; i < n; ++i) codes[3][i] = roundUnorm8(from[i]);
    } else {
      for (std::uint32_t i = 0; i < n; ++i) codes[3][i] = 255;
    }
    for (std::uint32_t i = 0; i < n; ++i)
      texels[i] = packBytes(codes[0][i], codes[1][i], codes[2][i], codes[3][i]);
    std::memcpy(to + std::size_t(x0) * 4, texels, std::size_t(n) * 4);
  }
}

// The levels below 0 of an 8-bit colour map of SC channels into RGBA8 (sRGB or UNORM), as planes
// (writePlanarLevels); the same bytes as the general path.
template <int SC, bool Srgb>
void writeBoxLevels8(const Pixels& src, const MipChainLayout& layout, std::span<std::byte> out) {
  const std::array<const float*, 4> table = byteTablesFor(SC, Srgb, false);
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  const std::uint32_t w1 = layout.regions[1].width;
  const std::uint8_t* p = src.data<std::uint8_t>();
  writePlanarLevels(
      layout, out, SC,
      [&](std::uint32_t y, float* row) {
        if (SC == 3 && src.stride == 4)
          boxRow8<SC, 4>(p, w, h, w1, y, table, row);
        else
          boxRow8<SC>(p, w, h, w1, y, table, row);
      },
      storeRgba8Row<SC, Srgb>,
      [](float* row, std::uint32_t width) { quarter(row, std::size_t(width) * SC); });
}

// The levels below 0 of a box-filtered texture: each level's channels as the source holds them
// (a missing alpha is 1 everywhere), the box mean of the level above, rounded once when stored.
void writeBoxLevels(const Pixels& src, const Encoder& enc, const MipChainLayout& layout,
                    std::span<std::byte> out) {
  const int n = std::min(enc.fi.channels, src.channels), channels = enc.fi.channels,
            bytes = enc.channelBytes();
  // The common colour maps (8-bit RGB or RGBA into RGBA8) by straight loops, the same bits.
  if (src.type == PixelType::U8 && enc.fi.type == PixelType::U8 && channels == 4) {
    if (n == 3)
      return enc.srgb ? writeBoxLevels8<3, true>(src, layout, out)
                      : writeBoxLevels8<3, false>(src, layout, out);
    if (n == 4)
      return enc.srgb ? writeBoxLevels8<4, true>(src, layout, out)
                      : writeBoxLevels8<4, false>(src, layout, out);
  }
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  const std::uint32_t w1 = layout.regions[1].width, h1 = layout.regions[1].height;
  const bool level2 = layout.regions.size() > 2;
  Level level{std::max(1u, w1 / 2), std::max(1u, h1 / 2), n, {}};
  if (level2) level.texels.resize(std::size_t(level.width) * level.height * n);
  const Rows rows1 = rowsOf(layout, 1, out);
  const auto reduce = [&](std::uint32_t y, const float* a, const float* b) {
    for (std::uint32_t x = 0; x < level.width; ++x) {
      const auto xs = pairColumns(x, w1);
      float* to = &level.texels[(std::size_t(y) * level.width + x) * n];
      for (int c = 0; c < n; ++c) {
        float sum = 0;
        for (const float* row : {a, b})
          for (std::uint32_t sx : xs) sum += row[sx * n + c];
        to[c] = sum * 0.25f;
      }
    }
  };
  withSourceValues(src, enc.srgb, false, [&](const auto& value) {
    const auto make = [&](std::uint32_t y, float* row) {
      for (std::uint32_t x = 0; x < w1; ++x) {
        const std::array<std::size_t, 4> block = sourceBlock(x, y, w, h);
        for (int c = 0; c < n; ++c) {
          float sum = 0;
          for (std::size_t i : block) sum += value(i, c);
          row[x * n + c] = sum * 0.25f;
        }
      }
    };
    const auto store = [&](std::uint32_t y, const float* row) {
      std::byte* to = rows1.row(y);
      for (std::uint32_t x = 0; x < w1; ++x)
        for (int c = 0; c < channels; ++c, to += bytes)
          enc.store(c < n ? row[x * n + c] : 1.0f, c, to);
    };
    firstTwoLevels<float>(w1, h1, std::size_t(w1) * n, level2, make, store, reduce);
  });
  for (std::size_t m = 2; m < layout.regions.size(); ++m) {
    if (m > 2) level = downsample(level);
    encodeLevel(level.width, level.height, enc, rowsOf(layout, m, out), [&](std::size_t i, int c) {
      return c < n ? level.texels[i * std::size_t(n) + std::size_t(c)] : 1.0f;
    });
  }
}

// A texel of a normal map's level 1: the renormalized mean vector and the box alpha.
struct NormalTexel {
  glm::vec3 n;
  float alpha;
};

// Level 1's vector from the source: downsampleNormals() of the decoded level 0 (n = 2 rgb - 1;
// two channels: x, y, and z >= 0 rebuilt, as the shader does), without it.
template <class Value>
glm::vec3 firstNormal(const Value& value, const std::array<std::size_t, 4>& block, int channels) {
  glm::vec3 sum(0.0f);
  for (std::size_t i : block) {
    glm::vec3 n(value(i, 0), value(i, 1), 0.0f);
    n.z = channels == 2 ? std::sqrt(std::max(0.0f, 1.0f - n.x * n.x - n.y * n.y)) : value(i, 2);
    sum += n;
  }
  return blockMeanNormal(sum);
}

// blockMeanNormal() of `count` sums, x, y and z in separate arrays, in place: the same operations
// (0.25 times the sum; the length as glm::length adds the squares, x then y then z; divided by
// it unless not above kMinNormalLength, where dividing by 1 keeps the mean as it is), as a loop
// the compiler vectorises.
void blockMeanNormals(float* x, float* y, float* z, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    const float mx = 0.25f * x[i], my = 0.25f * y[i], mz = 0.25f * z[i];
    const float length = std::sqrt(mx * mx + my * my + mz * mz);
    const float divisor = length > kMinNormalLength ? length : 1.0f;
    x[i] = mx / divisor, y[i] = my / divisor, z[i] = mz / divisor;
  }
}

// Level 1's row y (planes of w1 values) from an 8-bit source of SC channels (ST bytes apart) for
// a target of TC channels: firstNormal() of each 2 x 2 block, x, y and z added in sourceBlock()'s
// order from 0 (z rebuilt as the shader does for two channels), renormalized as blockMeanNormal()
// does (blockMeanNormals); the box alpha where both have 4 channels.
template <int SC, int TC, int ST = SC>
void normalRow8(const std::uint8_t* src, std::uint32_t w, std::uint32_t h, std::uint32_t w1,
                std::uint32_t y, const std::array<const float*, 4>& table, float* row) {
  const std::uint8_t* r0 = src + std::size_t(std::min(2 * y, h - 1)) * w * ST;
  const std::uint8_t* r1 = src + std::size_t(std::min(2 * y + 1, h - 1)) * w * ST;
  const float* unorm = byteTables().unorm;
  float *sx = row, *sy = row + w1, *sz = row + 2 * std::size_t(w1), *sa = row + 3 * std::size_t(w1);
  for (std::uint32_t x = 0; x < w1; ++x) {
    const std::size_t a = std::size_t(std::min(2 * x, w - 1)) * ST;
    const std::size_t b = std::size_t(std::min(2 * x + 1, w - 1)) * ST;
    float nx = 0, ny = 0, nz = 0, alphaSum = 0;
    for (const std::uint8_t* t : {r0 + a, r0 + b, r1 + a, r1 + b}) {
      const float tx = table[0][t[0]], ty = table[1][t[1]];
      nx += tx, ny += ty;
      if constexpr (TC == 2)
        nz += std::sqrt(std::max(0.0f, 1.0f - tx * tx - ty * ty));
      else
        nz += table[2][t[2]];
      if constexpr (SC == 4 && TC == 4) alphaSum += unorm[t[3]];
    }
    sx[x] = nx, sy[x] = ny, sz[x] = nz;
    if constexpr (SC == 4 && TC == 4) sa[x] = alphaSum * 0.25f;
  }
  blockMeanNormals(sx, sy, sz, w1);
}

// A planar row of `count` texels (x, y, z and alpha planes) as TC-channel UNORM8: Encoder::store's
// rounding of 0.5 n + 0.5 and of the alpha (255 where none is held), whole texels a block at a
// time.
template <int TC>
void storeNormalRow8(const float* row, std::uint32_t count, bool alphaHeld, std::byte* to) {
  const float *nx = row, *ny = row + count, *nz = row + 2 * std::size_t(count),
              *na = row + 3 * std::size_t(count);
  using Texel = std::conditional_t<TC == 4, std::uint32_t, std::uint16_t>;
  constexpr std::uint32_t kBlock = 256;
  Texel texels[kBlock];
  for (std::uint32_t x0 = 0; x0 < count; x0 += kBlock) {
    const std::uint32_t n = std::min(kBlock, count - x0);
    const float *bx = nx + x0, *by = ny + x0, *bz = nz + x0, *ba = na + x0;
    if constexpr (TC == 4) {
      if (alphaHeld) {
        for (std::uint32_t i = 0; i < n; ++i)
          texels[i] = packBytes(roundUnorm8(0.5f * bx[i] + 0.5f), roundUnorm8(0.5f * by[i] + 0.5f),
                                roundUnorm8(0.5f * bz[i] + 0.5f), roundUnorm8(ba[i]));
      } else {
        for (std::uint32_t i = 0; i < n; ++i)
          texels[i] = packBytes(roundUnorm8(0.5f * bx[i] + 0.5f), roundUnorm8(0.5f * by[i] + 0.5f),
                                roundUnorm8(0.5f * bz[i] + 0.5f), 255);
      }
    } else {
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint8_t pair[2] = {std::uint8_t(roundUnorm8(0.5f * bx[i] + 0.5f)),
                                      std::uint8_t(roundUnorm8(0.5f * by[i] + 0.5f))};
        std::memcpy(&texels[i], pair, 2);
      }
    }
    std::memcpy(to + std::size_t(x0) * TC, texels, std::size_t(n) * TC);
  }
}

// blockMeanNormal() of a planar row's sums (x, y, z) and the box mean of its alpha sums.
void meanNormalRow(float* row, std::uint32_t width, int planes) {
  blockMeanNormals(row, row + width, row + 2 * std::size_t(width), width);
  if (planes == 4) quarter(row + 3 * std::size_t(width), width);
}

// The levels below 0 of an 8-bit normal map of SC channels into TC-channel UNORM8 (RGB or RGBA
// into RGBA8, RG into RG8), as planes (writePlanarLevels: x, y, z and alpha where held); the same
// bytes as the general path.
template <int SC, int TC>
void writeNormalLevels8(const Pixels& src, const MipChainLayout& layout, std::span<std::byte> out) {
  const std::array<const float*, 4> table = byteTablesFor(SC, false, true);
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  const std::uint32_t w1 = layout.regions[1].width;
  const std::uint8_t* p = src.data<std::uint8_t>();
  constexpr bool kAlphaHeld = SC == 4 && TC == 4;
  constexpr int kPlanes = kAlphaHeld ? 4 : 3;
  writePlanarLevels(
      layout, out, kPlanes,
      [&](std::uint32_t y, float* row) {
        if (SC == 3 && src.stride == 4)
          normalRow8<SC, TC, 4>(p, w, h, w1, y, table, row);
        else
          normalRow8<SC, TC>(p, w, h, w1, y, table, row);
      },
      [](const float* row, std::uint32_t width, std::byte* to) {
        storeNormalRow8<TC>(row, width, kAlphaHeld, to);
      },
      [](float* row, std::uint32_t width) { meanNormalRow(row, width, kPlanes); });
}

// The levels below 0 of a normal map: rgb = 0.5 n + 0.5 of the renormalized means
// (downsampleNormals(); x, y for two channels), alpha its box average (1 where the source has
// none).
void writeNormalLevels(const Pixels& src, const Encoder& enc, const MipChainLayout& layout,
                       std::span<std::byte> out) {
  const int channels = enc.fi.channels, bytes = enc.channelBytes();
  // 8-bit normal maps into UNORM8 (RGB or RGBA into RGBA8, RG into RG8) by straight loops.
  const bool bytes8 = src.type == PixelType::U8 && enc.fi.type == PixelType::U8 && !enc.srgb;
  if (bytes8 && channels == 4 && src.channels == 3)
    return writeNormalLevels8<3, 4>(src, layout, out);
  if (bytes8 && channels == 4 && src.channels == 4)
    return writeNormalLevels8<4, 4>(src, layout, out);
  if (bytes8 && channels == 2 && src.channels == 2)
    return writeNormalLevels8<2, 2>(src, layout, out);
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  const bool alphaHeld = channels == 4 && src.channels == 4;
  const std::uint32_t w1 = layout.regions[1].width, h1 = layout.regions[1].height;
  const bool level2 = layout.regions.size() > 2;
  NormalField normals{int(std::max(1u, w1 / 2)), int(std::max(1u, h1 / 2)), {}};
  Level alpha{std::uint32_t(normals.width), std::uint32_t(normals.height), alphaHeld ? 1 : 0, {}};
  if (level2) {
    reserveHuge(normals.normals, std::size_t(normals.width) * normals.height);
    normals.normals.resize(std::size_t(normals.width) * normals.height);
    alpha.texels.resize(alphaHeld ? normals.normals.size() : 0);
  }
  const Rows rows1 = rowsOf(layout, 1, out);
  const auto reduce = [&](std::uint32_t y, const NormalTexel* a, const NormalTexel* b) {
    for (std::uint32_t x = 0; x < alpha.width; ++x) {
      const auto xs = pairColumns(x, w1);
      glm::vec3 sum(0.0f);
      float alphaSum = 0;
      for (const NormalTexel* row : {a, b})
        for (std::uint32_t sx : xs) sum += row[sx].n, alphaSum += row[sx].alpha;
      const std::size_t i = std::size_t(y) * alpha.width + x;
      normals.normals[i] = blockMeanNormal(sum);
      if (alphaHeld) alpha.texels[i] = alphaSum * 0.25f;
    }
  };
  withSourceValues(src, enc.srgb, true, [&](const auto& value) {
    const auto make = [&](std::uint32_t y, NormalTexel* row) {
      for (std::uint32_t x = 0; x < w1; ++x) {
        const std::array<std::size_t, 4> block = sourceBlock(x, y, w, h);
        float sum = 0;
        if (alphaHeld)
          for (std::size_t i : block) sum += sourceValue(src, i, 3, enc.srgb);
        row[x] = {firstNormal(value, block, channels), alphaHeld ? sum * 0.25f : 1.0f};
      }
    };
    const auto store = [&](std::uint32_t y, const NormalTexel* row) {
      std::byte* to = rows1.row(y);
      for (std::uint32_t x = 0; x < w1; ++x)
        for (int c = 0; c < channels; ++c, to += bytes)
          enc.store(c < 3 ? 0.5f * row[x].n[c] + 0.5f : row[x].alpha, c, to);
    };
    firstTwoLevels<NormalTexel>(w1, h1, w1, level2, make, store, reduce);
  });
  for (std::size_t m = 2; m < layout.regions.size(); ++m) {
    if (m > 2) {
      alpha = downsample(alpha);
      normals = downsampleNormals(normals);
    }
    encodeLevel(alpha.width, alpha.height, enc, rowsOf(layout, m, out), [&](std::size_t i, int c) {
      if (c < 3) return 0.5f * normals.normals[i][c] + 0.5f;
      return alphaHeld ? alpha.texels[i] : 1.0f;
    });
  }
}

}  // namespace

MipChainLayout mipChainLayout(std::uint32_t width, std::uint32_t height, VkFormat format,
                              bool mipmaps) {
  FormatInfo fi{};
  formatInfo(format, fi);
  const std::uint32_t mips = mipmaps ? std::bit_width(std::max(width, height)) : 1;
  MipChainLayout layout;
  for (std::uint32_t m = 0; m < mips; ++m) {
    layout.size = (layout.size + 7) / 8 * 8;
    const VkDeviceSize pitch = VkDeviceSize(width) * fi.bytesPerTexel;
    layout.regions.push_back({layout.size, m, width, height});
    layout.rowPitches.push_back(pitch);
    layout.size += pitch * height;
    width = std::max(1u, width / 2);
    height = std::max(1u, height / 2);
  }
  return layout;
}

namespace {

void writeLevelsBelow0(const Pixels& src, const FormatInfo& fi, const TextureDesc& desc,
                       const MipChainLayout& layout, std::span<std::byte> out) {
  if (layout.regions.size() < 2) return;
  const Encoder enc{fi, desc.format == VK_FORMAT_R8G8B8A8_SRGB};
  if (desc.mipFilter == MipFilter::NormalMap && fi.channels >= 2) {
    writeNormalLevels(src, enc, layout, out);
  } else {
    writeBoxLevels(src, enc, layout, out);
  }
}

}  // namespace

void writeMipChain(const ImageData& pixels, const TextureDesc& desc, const MipChainLayout& layout,
                   std::span<std::byte> out) {
  FormatInfo fi{};
  formatInfo(desc.format, fi);
  writeLevel0(pixelsOf(pixels), fi, rowsOf(layout, 0, out));  // as stored (bit-exact)
  writeLevelsBelow0(pixelsOf(pixels), fi, desc, layout, out);
}

bool mipLevelsFromWidenedLevel0(const TextureDesc& desc, const MipChainLayout& layout) {
  FormatInfo fi{};
  formatInfo(desc.format, fi);
  // The 8-bit loops of an RGB source (the only ones that read a stride): RGBA8 UNORM or sRGB
  // colour, UNORM normal maps.
  const bool rgba8 = fi.type == PixelType::U8 && fi.channels == 4;
  const bool srgb = desc.format == VK_FORMAT_R8G8B8A8_SRGB;
  return rgba8 && !(srgb && desc.mipFilter == MipFilter::NormalMap) &&
         layout.rowPitches[0] == VkDeviceSize(layout.regions[0].width) * 4;
}

void writeMipLevelsFromWidenedLevel0(const TextureDesc& desc, const MipChainLayout& layout,
                                     std::span<std::byte> out) {
  FormatInfo fi{};
  formatInfo(desc.format, fi);
  const UploadBatch::ImageRegion& level0 = layout.regions[0];
  // Level 0 read where it lies, as the RGB image it widens (alpha is 1 everywhere): the 3-channel
  // loops writeMipChain takes for that image, so the same bytes.
  const Pixels rgb{int(level0.width), int(level0.height),         3,
                   PixelType::U8,     out.data() + level0.offset, 4};
  writeLevelsBelow0(rgb, fi, desc, layout, out);
}

}  // namespace wrinkle
