#include "image/normal_error.h"

#include "wrinkle_shared.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace wrinkle {

std::vector<double> normalAngles(const ImageData& normals, const ImageData& exact) {
  const std::size_t n = std::size_t(normals.width) * std::size_t(normals.height);
  std::vector<double> angles(n, NAN);
  const float* a = normals.data<float>();
  const float* b = exact.data<float>();
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = a + i * 4;
    const float* q = b + i * 4;
    if (p[3] < 0.5f || q[3] < 0.5f) continue;
    const double la = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
    const double lb = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2]);
    const double c = (double(p[0]) * q[0] + double(p[1]) * q[1] + double(p[2]) * q[2]) / (la * lb);
    // A NaN or zero normal has no direction: the worst error, so it shows instead of poisoning the
    // sort.
    angles[i] = std::isfinite(c) ? std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI : 180.0;
  }
  return angles;
}

AngleStats angleStats(std::vector<double> angles) {
  std::erase_if(angles, [](double v) { return std::isnan(v); });
  if (angles.empty()) return {0, NAN, NAN, NAN};
  AngleStats s;
  s.pixels = long(angles.size());
  std::sort(angles.begin(), angles.end());
  for (double v : angles) s.mean += v;
  s.mean /= double(angles.size());
  s.p95 = angles[angles.size() * 95 / 100];
  s.max = angles.back();
  return s;
}

AngleStats normalAngleError(const ImageData& normals, const ImageData& exact) {
  return angleStats(normalAngles(normals, exact));
}

glm::u8vec3 heatColor(double t) {
  // A small inferno-like ramp: black, purple, red, yellow, white.
  // The stops the angle-error debug view's shader reads too (wrinkle_shared.h).
  static const std::array<std::array<double, 3>, 5> ramp{{{WRINKLE_HEAT_STOP0},
                                                          {WRINKLE_HEAT_STOP1},
                                                          {WRINKLE_HEAT_STOP2},
                                                          {WRINKLE_HEAT_STOP3},
                                                          {WRINKLE_HEAT_STOP4}}};
  const double x = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * 4;
  const int i = std::min(int(x), 3);
  const double f = x - i;
  glm::u8vec3 out;
  for (std::size_t c = 0; c < 3; ++c)
    out[int(c)] = std::uint8_t(
        std::lround(ramp[std::size_t(i)][c] * (1 - f) + ramp[std::size_t(i) + 1][c] * f));
  return out;
}

ImageData angleHeatMap(const std::vector<double>& angles, int width, int height,
                       double fullScaleDegrees, glm::u8vec3 background) {
  ImageData out = ImageData::make(width, height, 4, PixelType::U8);
  std::uint8_t* o = out.data<std::uint8_t>();
  for (std::size_t i = 0; i < std::size_t(width) * std::size_t(height); ++i, o += 4) {
    const glm::u8vec3 c =
        std::isnan(angles[i]) ? background : heatColor(angles[i] / fullScaleDegrees);
    o[0] = c.r, o[1] = c.g, o[2] = c.b, o[3] = 255;
  }
  return out;
}

}  // namespace wrinkle
