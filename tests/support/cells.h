// Finds the test cells of the Khronos NormalTangent models in a face-on render of the shading
// normal: each cell is a connected region of covered pixels (the cells are separated by gaps).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "image/image_data.h"
#include "oracle.h"

namespace wrinkle::test {

struct Cell {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // inclusive bounding box
  int pixels = 0;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
  glm::vec2 centre() const { return {0.5f * float(x0 + x1), 0.5f * float(y0 + y1)}; }
};

/// Connected regions (4-neighbours) of covered pixels that are square-ish and at least minSide
/// pixels wide: the cells, not the labels or the ground plate.
inline std::vector<Cell> findCells(const ImageData& normals, int minSide) {
  const int w = normals.width, h = normals.height;
  std::vector<int> label(std::size_t(w) * h, -1);
  std::vector<Cell> cells;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (label[start] >= 0 || pixelNormal(normals, start % w, start / w).w < 0.5f) continue;
    Cell c;
    const int id = int(cells.size());
    stack.assign(1, start);
    label[start] = id;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const int x = p % w, y = p / w;
      c.x0 = std::min(c.x0, x), c.x1 = std::max(c.x1, x), c.y0 = std::min(c.y0, y), c.y1 = std::max(c.y1, y);
      ++c.pixels;
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
        const int q = ny[k] * w + nx[k];
        if (label[q] >= 0 || pixelNormal(normals, nx[k], ny[k]).w < 0.5f) continue;
        label[q] = id;
        stack.push_back(q);
      }
    }
    cells.push_back(c);
  }
  std::vector<Cell> out;
  for (const Cell& c : cells) {
    const float aspect = float(c.width()) / float(c.height());
    if (c.width() >= minSide && c.height() >= minSide && aspect > 0.8f && aspect < 1.25f &&
        c.pixels > 0.8 * c.width() * c.height())
      out.push_back(c);
  }
  // Reading order: rows top to bottom (a row is cells whose centres are within half a cell), then x.
  std::sort(out.begin(), out.end(), [](const Cell& a, const Cell& b) {
    if (std::abs(a.centre().y - b.centre().y) > 0.5f * float(a.height())) return a.centre().y < b.centre().y;
    return a.centre().x < b.centre().x;
  });
  return out;
}

/// How far the geometric normals inside a cell spread: real geometry (a dome or bowl) spreads far,
/// a flat normal-mapped quad not at all.
inline double normalSpreadDegrees(const ImageData& normals, const Cell& c) {
  const glm::vec3 centre = glm::vec3(pixelNormal(normals, int(c.centre().x), int(c.centre().y)));
  double maxAngle = 0;
  for (int y = c.y0 + c.height() / 4; y <= c.y1 - c.height() / 4; ++y)
    for (int x = c.x0 + c.width() / 4; x <= c.x1 - c.width() / 4; ++x) {
      const glm::vec4 n = pixelNormal(normals, x, y);
      if (n.w > 0.5f) maxAngle = std::max(maxAngle, angleDegrees(glm::vec3(n), centre));
    }
  return maxAngle;
}

/// Mean angle between the normals of two cells, pixel by pixel at the same offset from their
/// top-left corners (the cells have the same size and layout), over pixels covered in both.
inline double meanAngleDegrees(const ImageData& normals, const Cell& a, const Cell& b) {
  double sum = 0;
  int n = 0;
  const int w = std::min(a.width(), b.width()), h = std::min(a.height(), b.height());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec4 na = pixelNormal(normals, a.x0 + x, a.y0 + y), nb = pixelNormal(normals, b.x0 + x, b.y0 + y);
      if (na.w < 0.5f || nb.w < 0.5f) continue;
      sum += angleDegrees(glm::vec3(na), glm::vec3(nb));
      ++n;
    }
  return n ? sum / n : 180.0;
}

}  // namespace wrinkle::test
