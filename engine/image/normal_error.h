// The angle between two normal images (RGBA32F unit normals, alpha = coverage): what `wrinkle
// bench` and the playground report for a bump method against the exact normal, and a heat map of
// it.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image_data.h"

namespace wrinkle {

/// Angle statistics in degrees over the pixels covered in both images (alpha >= 0.5).
struct AngleStats {
  long pixels = 0;
  double mean = 0, p95 = 0, max = 0;
};

/// Per pixel, the angle in degrees between the two normals; NaN where either is uncovered. A NaN
/// or zero normal where covered has no direction: 180, the worst error, so that it shows.
std::vector<double> normalAngles(const ImageData& normals, const ImageData& exact);
/// Mean, 95th percentile (the value at index n * 95 / 100 of the sorted angles) and maximum of the
/// angles that are not NaN; NaN statistics when there are none.
AngleStats angleStats(std::vector<double> angles);
/// angleStats(normalAngles(normals, exact)).
AngleStats normalAngleError(const ImageData& normals, const ImageData& exact);

/// The heat ramp at t in [0, 1] (clamped): black, purple, red, yellow, white.
glm::u8vec3 heatColor(double t);
/// An RGBA8 image of `angles` (width x height, row-major), heatColor(angle / fullScaleDegrees),
/// `background` where an angle is NaN.
ImageData angleHeatMap(const std::vector<double>& angles, int width, int height,
                       double fullScaleDegrees, glm::u8vec3 background);

}  // namespace wrinkle
