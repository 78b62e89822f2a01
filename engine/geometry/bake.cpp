// The height-to-normal bake: finite differences on the texel grid, the lecture's encoding
// rgb = 0.5 n + 0.5, and a renormalized mip chain.
#include "geometry/bake.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <system_error>
#include <utility>

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

template <class E, std::size_t N>
Result<E> parseName(std::string_view what, std::string_view name,
                    const std::array<std::pair<const char*, E>, N>& table) {
  std::string valid;
  for (const auto& [text, value] : table) {
    if (name == text) return value;
    valid += valid.empty() ? "" : ", ";
    valid += text;
  }
  std::string message = "unknown ";
  message.append(what).append(" '").append(name).append("' (valid: ").append(valid).append(")");
  return Error{message};
}

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

bool sizeOk(int width, int height) {
  return width >= 1 && height >= 1 && width <= kMaxBakeSize && height <= kMaxBakeSize;
}

int wrap(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

std::uint16_t encodeComponent(float c, float maxValue) {
  const float e = std::round(maxValue * (0.5f * c + 0.5f));
  return static_cast<std::uint16_t>(std::clamp(e, 0.0f, maxValue));
}

}  // namespace

Result<BakeFilter> parseBakeFilter(std::string_view name) {
  static constexpr std::array<std::pair<const char*, BakeFilter>, 2> kTable = {
      {{"central", BakeFilter::Central}, {"sobel", BakeFilter::Sobel}}};
  return parseName("filter", name, kTable);
}

Result<NormalConvention> parseNormalConvention(std::string_view name) {
  static constexpr std::array<std::pair<const char*, NormalConvention>, 2> kTable = {
      {{"opengl", NormalConvention::OpenGl}, {"directx", NormalConvention::DirectX}}};
  return parseName("normal-map convention", name, kTable);
}

Result<BakeFormat> parseBakeFormat(std::string_view name) {
  static constexpr std::array<std::pair<const char*, BakeFormat>, 3> kTable = {
      {{"rgb8", BakeFormat::Rgb8}, {"rg8", BakeFormat::Rg8}, {"rgb16", BakeFormat::Rgb16}}};
  return parseName("normal-map format", name, kTable);
}

float HeightField::at(int x, int y) const {
  return values[std::size_t(wrap(y, height)) * std::size_t(width) + std::size_t(wrap(x, width))];
}

Result<HeightField> heightFieldFromImage(const ImageData& image, const std::string& nameForErrors) {
  if (!sizeOk(image.width, image.height)) {
    return Error{nameForErrors + ": image size " + sizeText(image.width, image.height) +
                 " is outside 1x1 .. " + sizeText(kMaxBakeSize, kMaxBakeSize)};
  }
  if (image.channels < 1) return Error{nameForErrors + ": image has no channels"};
  HeightField field{image.width, image.height, {}};
  field.values.resize(std::size_t(image.width) * std::size_t(image.height));
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      // Grey (+ alpha): the grey; colour: Rec. 709 luminance of the stored values (a height
      // painted in colour is read as its brightness, no sRGB decode: the numbers are heights).
      const float h = image.channels < 3
                          ? image.at(x, y, 0)
                          : 0.2126f * image.at(x, y, 0) + 0.7152f * image.at(x, y, 1) +
                                0.0722f * image.at(x, y, 2);
      if (!std::isfinite(h)) {
        return Error{nameForErrors + ": texel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") is not a finite number"};
      }
      field.values[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] = h;
    }
  }
  return field;
}

Result<HeightField> readHeightField(const fs::path& path) {
  Result<ImageData> image = readImage(path);
  if (!image) return image.error();  // readImage's messages start with the path
  return heightFieldFromImage(*image, path.string());
}

Result<HeightField> sampleHeightField(const HeightDesc& desc, int size) {
  if (!sizeOk(size, size)) {
    return Error{"size " + std::to_string(size) + " is outside 1 .. " +
                 std::to_string(kMaxBakeSize)};
  }
  HeightField field{size, size, {}};
  field.values.resize(std::size_t(size) * std::size_t(size));
  const float n = static_cast<float>(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::vec2 uv((static_cast<float>(x) + 0.5f) / n, (static_cast<float>(y) + 0.5f) / n);
      field.values[std::size_t(y) * std::size_t(size) + std::size_t(x)] =
          evaluateHeight(desc, uv).h;
    }
  }
  return field;
}

NormalField bakeNormals(const HeightField& heights, const BakeOptions& options) {
  NormalField out{heights.width, heights.height, {}};
  out.normals.resize(heights.values.size());
  const float s = options.strength;
  for (int y = 0; y < heights.height; ++y) {
    for (int x = 0; x < heights.width; ++x) {
      // Row y - 1 is above (image-up = +y of the tangent frame), row y + 1 below (larger v).
      const auto ddx = [&](int row) { return heights.at(x + 1, row) - heights.at(x - 1, row); };
      const auto ddy = [&](int col) { return heights.at(col, y - 1) - heights.at(col, y + 1); };
      float dhdx = 0.0f;
      float dhdy = 0.0f;
      if (options.filter == BakeFilter::Central) {
        dhdx = 0.5f * ddx(y);
        dhdy = 0.5f * ddy(x);
      } else {
        // Sobel: weights 1 2 1 across, divided by 2 (the central step) times 4 (the weights).
        dhdx = (ddx(y - 1) + 2.0f * ddx(y) + ddx(y + 1)) / 8.0f;
        dhdy = (ddy(x - 1) + 2.0f * ddy(x) + ddy(x + 1)) / 8.0f;
      }
      // The height field z = s h(x, y) has tangents (1, 0, s h_x), (0, 1, s h_y) and normal
      // (-s h_x, -s h_y, 1): Blinn's (1978) D on a plane (scene/height.cpp, tangentSpaceNormal).
      out.normals[std::size_t(y) * std::size_t(heights.width) + std::size_t(x)] =
          glm::normalize(glm::vec3(-s * dhdx, -s * dhdy, 1.0f));
    }
  }
  return out;
}

NormalField downsampleNormals(const NormalField& level) {
  NormalField out{std::max(level.width / 2, 1), std::max(level.height / 2, 1), {}};
  out.normals.resize(std::size_t(out.width) * std::size_t(out.height));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      glm::vec3 sum(0.0f);
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          sum += level.at(wrap(2 * x + dx, level.width), wrap(2 * y + dy, level.height));
        }
      }
      // The mean of unit vectors is shorter than 1 where they disagree; the shader normalizes
      // after decoding anyway, but a stored unit vector keeps the quantisation error bounded.
      // Normals of a height field have z > 0, so the sum cannot vanish; guard it all the same.
      const float length = glm::length(sum);
      out.normals[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] =
          length > 0.0f ? sum / length : glm::vec3(0.0f, 0.0f, 1.0f);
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

ImageData encodeNormals(const NormalField& field, BakeFormat format, NormalConvention convention) {
  const bool wide = format == BakeFormat::Rgb16;
  const int channels = format == BakeFormat::Rg8 ? 2 : 3;
  ImageData image =
      ImageData::make(field.width, field.height, channels, wide ? PixelType::U16 : PixelType::U8);
  const float maxValue = wide ? 65535.0f : 255.0f;
  const auto maxCode = static_cast<std::uint16_t>(maxValue);
  for (int y = 0; y < field.height; ++y) {
    for (int x = 0; x < field.width; ++x) {
      const glm::vec3 n = field.at(x, y);
      std::array<std::uint16_t, 3> code = {encodeComponent(n.x, maxValue),
                                           encodeComponent(n.y, maxValue),
                                           encodeComponent(n.z, maxValue)};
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

namespace {

// A two-channel map is written as RGB with B = 0: a grey + alpha PNG (what two channels are to
// other tools) gets premultiplied by readers that honour alpha, and the zero third channel marks
// "z rebuilt" to wrinkle's reader (scene/normal_map_file.h).
ImageData withZeroThirdChannel(const ImageData& rg) {
  ImageData rgb = ImageData::make(rg.width, rg.height, 3, rg.type);
  const std::size_t texels = std::size_t(rg.width) * std::size_t(rg.height);
  const std::size_t size = pixelTypeSize(rg.type);
  for (std::size_t i = 0; i < texels; ++i)
    std::memcpy(rgb.pixels.data() + i * 3 * size, rg.pixels.data() + i * 2 * size, 2 * size);
  return rgb;
}

}  // namespace

fs::path mipPath(const fs::path& out, int level) {
  fs::path name = out.stem();
  name += "-mip" + std::to_string(level);
  name += out.extension();
  return out.parent_path() / name;
}

Result<std::vector<fs::path>> writeNormalMaps(const fs::path& out, const NormalField& base,
                                              int mipLevels, BakeFormat format,
                                              NormalConvention convention) {
  const int available = maxMipLevels(base.width, base.height);
  if (mipLevels < 0 || mipLevels > available) {
    return Error{out.string() + ": cannot write " + std::to_string(mipLevels) + " mip levels: a " +
                 sizeText(base.width, base.height) + " map has " + std::to_string(available) +
                 " below the base"};
  }
  std::vector<fs::path> written;
  const auto removeWritten = [&written] {
    for (const fs::path& p : written) {
      std::error_code ignored;
      fs::remove(p, ignored);
    }
  };
  NormalField level = base;
  for (int k = 0; k <= mipLevels; ++k) {
    if (k > 0) level = downsampleNormals(level);
    const fs::path path = k == 0 ? out : mipPath(out, k);
    ImageData encoded = encodeNormals(level, format, convention);
    if (format == BakeFormat::Rg8) encoded = withZeroThirdChannel(encoded);
    const Status s = writeImage(path, encoded);
    if (!s) {
      removeWritten();
      return s.error();
    }
    written.push_back(path);
  }
  return written;
}

}  // namespace wrinkle
