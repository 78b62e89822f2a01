// Procedural heights with exact derivatives, and their normal maps.
#include "scene/height.h"

#include "core/enum_names.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace wrinkle {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Bump width in cells. At a cell border (0.5 cell from the centre) the Gaussian is
// exp(-0.125 / sigma^2) = 3.7e-6 of its peak and its slope 3.1e-5 of the peak slope, so the
// per-cell evaluation below is continuous to that accuracy. (sigma = 0.15 would leave 3.9e-3.)
constexpr double kBumpSigma = 0.1;

// Bricks, in units of one brick height (a row): the flat mortar bottom reaches kMortarHalf from the
// joint line, then the edge rounds up to the brick face over kBevel. Joints 0.1 row wide at the
// bottom, 0.3 row between brick faces.
constexpr double kMortarHalf = 0.05;
constexpr double kBevel = 0.1;

constexpr std::pair<HeightFunction, const char*> kHeightFunctionNames[] = {
    {HeightFunction::Sines, "sines"}, {HeightFunction::Bumps, "bumps"}, {HeightFunction::Bricks, "bricks"}};

double fract(double x) { return x - std::floor(x); }

// sin(2 pi x) with the argument reduced first: exact periodicity in x, and full precision for
// large u (which a float 2 pi f u would lose).
double sinTurns(double x) { return std::sin(kTwoPi * fract(x)); }
double cosTurns(double x) { return std::cos(kTwoPi * fract(x)); }

// h = a/3 (sin 2pi f u + sin 2pi f v + sin 2pi f (u + v)): three directions, |h| <= a, tiles over
// [0,1]^2 for whole f. The same function is in the analytic-bump shader; keep them in step. From
// the sines and cosines of the three turns (su = sinTurns(f u), ...), so that a grid (HeightGrid)
// can take those of a column or a row once and get the same numbers.
HeightSample sinesFromTurns(double a, double f, double su, double cu, double sv, double cv,
                            double suv, double cuv) {
  const double k = a / 3.0;
  const double w = kTwoPi * f;
  HeightSample s;
  s.h = static_cast<float>(k * (su + sv + suv));
  s.dhdu = static_cast<float>(k * w * (cu + cuv));
  s.dhdv = static_cast<float>(k * w * (cv + cuv));
  return s;
}

HeightSample evaluateSines(double a, double f, double u, double v) {
  return sinesFromTurns(a, f, sinTurns(f * u), cosTurns(f * u), sinTurns(f * v), cosTurns(f * v),
                        sinTurns(f * (u + v)), cosTurns(f * (u + v)));
}

// One Gaussian per cell of size 1/f, centred in the cell; x, y in cells from that centre
// (bumpOffset of f u and of f v).
double bumpOffset(double fu) { return fract(fu) - 0.5; }

HeightSample bumpsAt(double a, double f, double x, double y) {
  const double s2 = kBumpSigma * kBumpSigma;
  const double h = a * std::exp(-(x * x + y * y) / (2.0 * s2));
  HeightSample s;
  s.h = static_cast<float>(h);
  s.dhdu = static_cast<float>(-h * x / s2 * f);  // chain rule: dx/du = f
  s.dhdv = static_cast<float>(-h * y / s2 * f);
  return s;
}

HeightSample evaluateBumps(double a, double f, double u, double v) {
  return bumpsAt(a, f, bumpOffset(f * u), bumpOffset(f * v));
}

// Quintic smootherstep 6t^5 - 15t^4 + 10t^3 on [0, 1], clamped, and its derivative: S' and S''
// vanish at both ends, so a profile built from it is C2 where it meets the flat parts.
double smootherstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}
double smootherstepSlope(double t) {
  if (t <= 0.0 || t >= 1.0) return 0.0;
  return 30.0 * t * t * (t - 1.0) * (t - 1.0);
}

// The profile across one joint: 0 in the mortar, 1 on the brick, d = distance from the joint line
// in rows. Returns the value and d/dd.
std::pair<double, double> jointProfile(double d) {
  const double t = (d - kMortarHalf) / kBevel;
  return {smootherstep(t), smootherstepSlope(t) / kBevel};
}

HeightSample evaluateBricks(double a, double f, double u, double v) {
  // Running bond: 2f rows per unit v (so whole f tiles: an even number of rows keeps the offset
  // pattern), each brick 1/f wide in u and 1/(2f) high in v, i.e. 2:1 on a square texture; odd rows
  // shift by half a brick. In one brick, x in [0, 2) and y in [0, 1) are measured in rows.
  const double rowCoord = 2.0 * f * v;
  const double row = std::floor(rowCoord);
  const double odd = row - 2.0 * std::floor(0.5 * row);  // 0 or 1, also for negative rows
  const double x = 2.0 * fract(f * u + 0.5 * odd);
  const double y = rowCoord - row;
  // Distance to the nearer vertical and horizontal joint. min() has a kink mid-brick, but there the
  // profile is flat (1) to all orders, as long as kMortarHalf + kBevel <= 0.5.
  const double dx = std::min(x, 2.0 - x);
  const double dy = std::min(y, 1.0 - y);
  const double sx = x < 1.0 ? 1.0 : -1.0;  // d(dx)/dx
  const double sy = y < 0.5 ? 1.0 : -1.0;
  const auto [px, dpx] = jointProfile(dx);
  const auto [py, dpy] = jointProfile(dy);
  // h = a P(dx) P(dy). The vertical joints jump by half a brick from row to row, but at a row
  // border P(dy), P'(dy) and P''(dy) are all 0, so h is C2 across it whatever P(dx) does.
  // Chain rule: dx/du = 2f (x in rows, 2 rows per brick, f bricks per unit), dy/dv = 2f.
  HeightSample s;
  s.h = static_cast<float>(a * px * py);
  s.dhdu = static_cast<float>(a * dpx * sx * 2.0 * f * py);
  s.dhdv = static_cast<float>(a * px * dpy * sy * 2.0 * f);
  return s;
}

}  // namespace

Result<HeightFunction> parseHeightFunction(std::string_view name) {
  return parseEnum<HeightFunction>(kHeightFunctionNames, "height function", name);
}

const char* heightFunctionName(HeightFunction function) {
  if (function == HeightFunction::Shader) return "shader";  // not a --height choice: a file
  return enumName<HeightFunction>(kHeightFunctionNames, function);
}

HeightSample evaluateHeight(const HeightDesc& desc, glm::vec2 uv) {
  const double a = desc.amplitude;
  const double f = desc.frequency;
  switch (desc.function) {
    case HeightFunction::Sines:
      return evaluateSines(a, f, uv.x, uv.y);
    case HeightFunction::Bumps:
      return evaluateBumps(a, f, uv.x, uv.y);
    case HeightFunction::Bricks:
      return evaluateBricks(a, f, uv.x, uv.y);
    case HeightFunction::Shader:  // GLSL only
      return {};
  }
  return {};
}

HeightGrid::HeightGrid(const HeightDesc& desc, std::vector<float> us)
    : desc_(desc), us_(std::move(us)) {
  const double f = desc.frequency;
  if (desc.function == HeightFunction::Sines) {
    for (float u : us_) columns_.push_back({sinTurns(f * u), cosTurns(f * u)});
  } else if (desc.function == HeightFunction::Bumps) {
    for (float u : us_) columns_.push_back({bumpOffset(f * u), 0.0});
  }
}

void HeightGrid::row(float v, std::span<HeightSample> out) const {
  const double a = desc_.amplitude, f = desc_.frequency, dv = v;
  if (desc_.function == HeightFunction::Sines) {
    const double sv = sinTurns(f * dv), cv = cosTurns(f * dv);
    for (std::size_t i = 0; i < us_.size(); ++i) {
      const double uv = f * (double(us_[i]) + dv);
      out[i] =
          sinesFromTurns(a, f, columns_[i][0], columns_[i][1], sv, cv, sinTurns(uv), cosTurns(uv));
    }
  } else if (desc_.function == HeightFunction::Bumps) {
    const double y = bumpOffset(f * dv);
    for (std::size_t i = 0; i < us_.size(); ++i) out[i] = bumpsAt(a, f, columns_[i][0], y);
  } else {
    for (std::size_t i = 0; i < us_.size(); ++i) out[i] = evaluateHeight(desc_, {us_[i], v});
  }
}

std::vector<float> texelCentres(int n) {
  std::vector<float> c(std::size_t(std::max(n, 0)));
  for (int i = 0; i < n; ++i)
    c[std::size_t(i)] = (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
  return c;
}

VkFormat normalMapVkFormat(NormalMapFormat format) {
  switch (format) {
    case NormalMapFormat::Rgb8: return VK_FORMAT_R8G8B8A8_UNORM;
    case NormalMapFormat::Rg8: return VK_FORMAT_R8G8_UNORM;
    case NormalMapFormat::Rgb16: return VK_FORMAT_R16G16B16A16_UNORM;
  }
  return VK_FORMAT_UNDEFINED;
}

glm::vec3 tangentSpaceNormal(const HeightSample& s, float uSize, float vSize) {
  // The height field z = phi(x, y) over the tangent plane has tangents (1, 0, phi_x) and
  // (0, 1, phi_y), whose cross product is (-phi_x, -phi_y, 1); Blinn's (1978) D reduces to this on
  // a plane. x = u uSize gives phi_x = phi_u / uSize; y = -v vSize (image-up, glTF) gives
  // phi_y = -phi_v / vSize.
  return glm::normalize(glm::vec3(-s.dhdu / uSize, s.dhdv / vSize, 1.0f));
}

glm::vec3 displacedNormal(const SurfacePoint& s, const HeightSample& h) {
  // f~ = f + phi n  =>  f~_u = f_u + phi_u n + phi n_u,  f~_v = f_v + phi_v n + phi n_v.
  const glm::vec3 fu = s.dPdu + h.dhdu * s.normal + h.h * s.dNdu;
  const glm::vec3 fv = s.dPdv + h.dhdv * s.normal + h.h * s.dNdv;
  const glm::vec3 n = glm::cross(fv, fu);
  const float length = glm::length(n);
  return length > 0.0f ? n / length : s.normal;
}

glm::vec3 blinnNormal(const SurfacePoint& s, const HeightSample& h) {
  // Expanding (f_v + phi_v n) x (f_u + phi_u n), i.e. the exact product without phi n_u, phi n_v:
  // f_v x f_u + phi_u (f_v x n) + phi_v (n x f_u) + phi_u phi_v (n x n), and n x n = 0.
  // (The lecture writes N = f_u x f_v and D = phi_v (f_u x n) + phi_u (n x f_v): both negated.)
  const glm::vec3 n0 = glm::cross(s.dPdv, s.dPdu);
  const glm::vec3 d = h.dhdu * glm::cross(s.dPdv, s.normal) + h.dhdv * glm::cross(s.normal, s.dPdu);
  const glm::vec3 n = n0 + d;
  const float length = glm::length(n);
  return length > 0.0f ? n / length : s.normal;
}

namespace {

// Rows [y0, y1) of sampleNormals(desc, width, height, ...), as a field of y1 - y0 rows.
NormalField sampleNormalRows(const HeightGrid& grid, int width, int height, int y0, int y1,
                             float uSize, float vSize) {
  NormalField field{width, y1 - y0, {}};
  field.normals.reserve(std::size_t(width) * std::size_t(y1 - y0));
  std::vector<HeightSample> row(static_cast<std::size_t>(width));
  for (int y = y0; y < y1; ++y) {
    grid.row((static_cast<float>(y) + 0.5f) / static_cast<float>(height), row);
    for (const HeightSample& s : row) field.normals.push_back(tangentSpaceNormal(s, uSize, vSize));
  }
  return field;
}

}  // namespace

NormalField sampleNormals(const HeightDesc& desc, int width, int height, float uSize, float vSize) {
  return sampleNormalRows(HeightGrid(desc, texelCentres(width)), width, height, 0, height, uSize,
                          vSize);
}

ImageData bakeNormalMap(const HeightDesc& desc, int width, int height, float uSize, float vSize,
                        NormalMapFormat format) {
  // Encoded in bands of rows, so that the float field (12 bytes a texel, 3 MB at 512^2) is never
  // held whole: the band's memory is reused, where the whole field would be fresh pages, which
  // cost ~10 ms per MB here (core/huge_pages.h). The same normals and codes as
  // encodeNormals(sampleNormals(...)).
  constexpr int kBandRows = 16;
  const HeightGrid grid(desc, texelCentres(width));
  ImageData image = encodeNormals(NormalField{width, 0, {}}, format, NormalConvention::OpenGl,
                                  NormalMapAlpha::Opaque);  // the layout, no rows yet
  image = ImageData::make(width, height, image.channels, image.type);
  for (int y0 = 0; y0 < height; y0 += kBandRows) {
    const int y1 = std::min(height, y0 + kBandRows);
    ImageData band = encodeNormals(sampleNormalRows(grid, width, height, y0, y1, uSize, vSize),
                                   format, NormalConvention::OpenGl, NormalMapAlpha::Opaque);
    std::memcpy(image.pixels.data() + std::size_t(y0) * image.rowBytes(), band.pixels.data(), band.byteSize());
  }
  return image;
}

ImageData constantNormalMap(int width, int height, glm::u16vec3 rgb, NormalMapFormat format) {
  const bool eight = format != NormalMapFormat::Rgb16;
  const int channels = format == NormalMapFormat::Rg8 ? 2 : 4;
  ImageData image =
      ImageData::make(width, height, channels, eight ? PixelType::U8 : PixelType::U16);
  const std::uint16_t maxCode = eight ? 255 : 65535;
  const std::uint16_t texel[4] = {std::min(rgb.r, maxCode), std::min(rgb.g, maxCode),
                                  std::min(rgb.b, maxCode), maxCode};
  for (std::size_t i = 0; i < std::size_t(width) * std::size_t(height); ++i) {
    for (int c = 0; c < channels; ++c) {
      if (eight) {
        image.data<std::uint8_t>()[i * std::size_t(channels) + std::size_t(c)] =
            static_cast<std::uint8_t>(texel[c]);
      } else {
        image.data<std::uint16_t>()[i * std::size_t(channels) + std::size_t(c)] = texel[c];
      }
    }
  }
  return image;
}

ImageData heightGradientImage(const ImageData& heights, bool wrapU, bool wrapV) {
  const int w = heights.width, h = heights.height;
  ImageData out = ImageData::make(w, h, 4, PixelType::F32);
  // Channel 0 as at() gives it, read once; and each column's and row's neighbours (wrapped or
  // clamped), found once: a 512^2 map's 1.3M reads and divisions were most of this.
  std::vector<float> t(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      t[std::size_t(y) * std::size_t(w) + std::size_t(x)] = heights.at(x, y, 0);
  const auto neighbour = [](int i, int n, bool wrap) { return wrap ? (i + n) % n : std::clamp(i, 0, n - 1); };
  std::vector<std::size_t> left(static_cast<std::size_t>(w)), right(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x)
    left[std::size_t(x)] = std::size_t(neighbour(x - 1, w, wrapU)),
    right[std::size_t(x)] = std::size_t(neighbour(x + 1, w, wrapU));
  float* o = out.data<float>();
  for (int y = 0; y < h; ++y) {
    const float* row = t.data() + std::size_t(y) * std::size_t(w);
    const float* up = t.data() + std::size_t(neighbour(y - 1, h, wrapV)) * std::size_t(w);
    const float* down = t.data() + std::size_t(neighbour(y + 1, h, wrapV)) * std::size_t(w);
    for (std::size_t x = 0; x < std::size_t(w); ++x, o += 4) {
      o[0] = 0.5f * (row[right[x]] - row[left[x]]);
      o[1] = 0.5f * (down[x] - up[x]);
      o[2] = row[x];
      o[3] = 1.0f;
    }
  }
  return out;
}

}  // namespace wrinkle
