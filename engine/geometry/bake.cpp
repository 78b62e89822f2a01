// The height-to-normal bake: finite differences on the texel grid, the lecture's encoding
// rgb = 0.5 n + 0.5, and a renormalized mip chain.
#include "geometry/bake.h"

#include "core/enum_names.h"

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

constexpr std::pair<BakeFilter, const char*> kFilters[] = {{BakeFilter::Central, "central"},
                                                           {BakeFilter::Sobel, "sobel"}};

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

}  // namespace

Result<BakeFilter> parseBakeFilter(std::string_view name) {
  return parseEnum<BakeFilter>(kFilters, "filter", name);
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
  const HeightGrid grid(desc, texelCentres(size));
  std::vector<HeightSample> row(static_cast<std::size_t>(size));
  for (int y = 0; y < size; ++y) {
    grid.row((static_cast<float>(y) + 0.5f) / static_cast<float>(size), row);
    for (int x = 0; x < size; ++x)
      field.values[std::size_t(y) * std::size_t(size) + std::size_t(x)] = row[std::size_t(x)].h;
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
                                              int mipLevels, NormalMapFormat format,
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
    if (format == NormalMapFormat::Rg8) encoded = withZeroThirdChannel(encoded);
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
