#include "render/angle_stats.h"

#include <algorithm>
#include <cmath>

#include "wrinkle_shared.h"

namespace wrinkle {

AngleStats summarizeAngles(std::vector<double> degrees) {
  AngleStats s;
  s.pixels = long(degrees.size());
  if (degrees.empty()) return {0, NAN, NAN, NAN};
  std::sort(degrees.begin(), degrees.end());
  for (double v : degrees) s.mean += v;
  s.mean /= double(degrees.size());
  s.p95 = degrees[degrees.size() * 95 / 100];
  s.max = degrees.back();
  return s;
}

AngleStats angleErrorStats(const ImageData& aov, int x0, int x1) {
  std::vector<double> degrees;
  const float* p = aov.data<float>();
  const int end = x1 < 0 ? aov.width : std::min(x1, aov.width);
  for (int y = 0; y < aov.height; ++y)
    for (int x = std::max(x0, 0); x < end; ++x) {
      const float* px = p + (std::size_t(y) * std::size_t(aov.width) + std::size_t(x)) * 4;
      // A NaN angle has no value: the worst, so it shows instead of poisoning the sort.
      if (px[3] >= 0.5f) degrees.push_back(std::isfinite(px[0]) ? double(px[0]) : 180.0);
    }
  return summarizeAngles(std::move(degrees));
}

glm::vec3 heatColor(double t) {
  const glm::vec3 stops[5] = {glm::vec3(WRINKLE_HEAT_STOP0), glm::vec3(WRINKLE_HEAT_STOP1),
                              glm::vec3(WRINKLE_HEAT_STOP2), glm::vec3(WRINKLE_HEAT_STOP3),
                              glm::vec3(WRINKLE_HEAT_STOP4)};
  const double x = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(int(x), 3);
  return glm::mix(stops[i], stops[i + 1], float(x - i));
}

}  // namespace wrinkle
