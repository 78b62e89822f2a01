// Summaries of per-pixel angles in degrees, as `wrinkle bench` reports a method's normal error and
// the angle-error debug view (DebugView::AngleError) reports its frame.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "image/image_data.h"

namespace wrinkle {

struct AngleStats {
  long pixels = 0;
  double mean = 0, p95 = 0, max = 0;  // degrees; NaN when no pixel counts
};

/// Mean, 95th percentile (the value at index n * 95 / 100 of the sorted angles) and maximum.
AngleStats summarizeAngles(std::vector<double> degrees);

/// The angle-error view's normal AOV (RGBA32F: degrees in x, alpha = coverage) summarized over the
/// covered pixels (alpha >= 0.5) whose column lies in [x0, x1) (all of them by default).
AngleStats angleErrorStats(const ImageData& debugAov, int x0 = 0, int x1 = -1);

/// The angle-error view's colour at `t` = angle / full scale (clamped to [0, 1]): the sRGB codes / 255
/// of the heat map the shader writes (WRINKLE_HEAT_STOP*), for legends and tests.
glm::vec3 heatColor(double t);

}  // namespace wrinkle
