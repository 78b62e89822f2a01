#include "render/angle_stats.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wrinkle {

AngleStats angleErrorStats(const ImageData& aov, int x0, int x1) {
  std::vector<double> degrees;
  const float* p = aov.data<float>();
  const int end = x1 < 0 ? aov.width : std::min(x1, aov.width);
  for (int y = 0; y < aov.height; ++y)
    for (int x = std::max(x0, 0); x < end; ++x) {
      const float* px = p + (std::size_t(y) * std::size_t(aov.width) + std::size_t(x)) * 4;
      if (px[3] >= 0.5f) degrees.push_back(std::isfinite(px[0]) ? double(px[0]) : 180.0);
    }
  return angleStats(std::move(degrees));
}

}  // namespace wrinkle
