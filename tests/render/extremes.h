// What the extremes suite (tests/render/test_extremes_*.cpp, docs/extremes.md) checks on every
// render: the float normal AOV finite everywhere, unit where covered, empty where not; and the
// angles between two renders' normals over the pixels both cover.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "oracle.h"
#include "render/renderer.h"

namespace wrinkle::test {

struct AovCheck {
  int covered = 0;
  int nonFinite = 0;  // any channel NaN or Inf, covered or not
  int notUnit = 0;    // covered with | |N| - 1 | > 1e-3
};

inline AovCheck checkAov(const ImageData& normals) {
  AovCheck c;
  for (int y = 0; y < normals.height; ++y)
    for (int x = 0; x < normals.width; ++x) {
      const glm::vec4 n = pixelNormal(normals, x, y);
      if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) ||
          !std::isfinite(n.w)) {
        ++c.nonFinite;
        continue;
      }
      if (n.w < 0.5f) continue;
      ++c.covered;
      if (std::abs(glm::length(glm::vec3(n)) - 1.0f) > 1e-3f) ++c.notUnit;
    }
  return c;
}

/// With WRINKLE_TEST_DUMP_DIR set, the suite writes each render it checks there as a PNG named
/// after the case, to be looked at.
inline void dumpRender(const RenderResult& r, const std::string& what) {
  const char* dir = std::getenv("WRINKLE_TEST_DUMP_DIR");
  if (!dir || r.color.pixels.empty()) return;
  std::string name;
  for (char ch : what)
    name += std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' ? ch : '_';
  if (Status s = writeImage(std::filesystem::path(dir) / (name + ".png"), r.color); !s)
    ADD_FAILURE() << s.error().message;
}

/// Every render of the suite: no NaN or Inf in the AOV, unit normals where covered.
inline void expectSound(const RenderResult& r, const std::string& what) {
  dumpRender(r, what);
  const AovCheck c = checkAov(r.normals);
  EXPECT_EQ(c.nonFinite, 0) << what << ": NaN or Inf in the normal AOV";
  EXPECT_EQ(c.notUnit, 0) << what << ": covered pixels whose normal is not unit";
}

struct AngleStats {
  int pixels = 0;
  double mean = 0, max = 0, p99 = 0;
};

/// Degrees between the AOVs of two renders of the same view, over the pixels both cover.
inline AngleStats aovAngles(const RenderResult& a, const RenderResult& b) {
  std::vector<double> angles;
  for (int y = 0; y < a.normals.height; ++y)
    for (int x = 0; x < a.normals.width; ++x) {
      const glm::vec4 na = pixelNormal(a.normals, x, y), nb = pixelNormal(b.normals, x, y);
      if (na.w < 0.5f || nb.w < 0.5f) continue;
      angles.push_back(angleDegrees(glm::vec3(na), glm::vec3(nb)));
    }
  AngleStats s;
  s.pixels = int(angles.size());
  if (angles.empty()) return s;
  std::sort(angles.begin(), angles.end());
  for (double v : angles) s.mean += v / double(angles.size());
  s.max = angles.back();
  s.p99 = angles[angles.size() * 99 / 100];
  return s;
}

/// The largest angle, in degrees, between the AOV's normal and `expected` over the covered pixels.
inline double worstAngleTo(const RenderResult& r, const glm::vec3& expected) {
  double worst = 0;
  for (int y = 0; y < r.normals.height; ++y)
    for (int x = 0; x < r.normals.width; ++x)
      if (const glm::vec4 n = pixelNormal(r.normals, x, y); n.w > 0.5f)
        worst = std::max(worst, angleDegrees(glm::vec3(n), expected));
  return worst;
}

inline RenderResult renderAov(const Scene& scene, int size) {
  auto r = renderOffscreen(
      gpu(), compiler(), scene,
      {.width = std::uint32_t(size), .height = std::uint32_t(size), .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  if (r) return std::move(*r);
  // A failed render (already a failure) reads as an empty view, so the callers' pixel loops stay
  // in bounds.
  RenderResult empty;
  empty.color = ImageData::make(size, size, 4, PixelType::U8);
  empty.normals = ImageData::make(size, size, 4, PixelType::F32);
  return empty;
}

}  // namespace wrinkle::test
