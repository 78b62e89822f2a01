// Height map -> tangent-space normal map (what `wrinkle bake` does), on the CPU.
//
// A height field h (one value per texel, row 0 at the top, v = 0) becomes the normal of the surface
// z = s h(x, y) over the texel grid, x = column (towards +u), y = image-up (towards -v, glTF):
//   n = normalize(-s dh/dx, -s dh/dy, 1)
// the same sign conventions as tangentSpaceNormal() (scene/height.h), so a procedural height sampled on
// an N x N grid and baked with s = N equals tangentSpaceNormal(phi, 1, 1) up to the
// finite-difference error. Stored as the lecture's rgb = 0.5 n + 0.5 (glTF normal textures).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/error.h"
#include "image/image_data.h"
#include "image/normal_map.h"
#include "scene/height.h"

namespace wrinkle {

/// Larger inputs or outputs are refused (16384^2 texels already take 4 GiB of float normals).
constexpr int kMaxBakeSize = 16384;

enum class BakeFilter {
  Central,  // (h[x+1] - h[x-1]) / 2: 4 taps, error h''' / 6 per texel^2
  Sobel,    // 3x3 Sobel / 8: central differences smoothed across; exact on linear ramps
};

Result<BakeFilter> parseBakeFilter(std::string_view name);

/// Heights, one float per texel, row-major, row 0 at the top.
struct HeightField {
  int width = 0;
  int height = 0;
  std::vector<float> values;

  /// Wraps around in both directions (normal maps tile).
  float at(int x, int y) const;
};

/// The first channel of a 1- or 2-channel (grey, grey + alpha) image, or the Rec. 709 luminance of
/// RGB(A), as stored (no colour-space conversion: heights are data). 8/16-bit map to [0, 1].
/// Errors (starting with `nameForErrors`) for sizes over kMaxBakeSize and non-finite floats.
Result<HeightField> heightFieldFromImage(const ImageData& image, const std::string& nameForErrors);

/// readImage() + heightFieldFromImage(); every error names the path.
Result<HeightField> readHeightField(const std::filesystem::path& path);

/// The procedural height at texel centres ((x + 0.5) / size, (y + 0.5) / size), in surface units
/// of a unit patch. Fails for size outside [1, kMaxBakeSize].
Result<HeightField> sampleHeightField(const HeightDesc& desc, int size);

struct BakeOptions {
  float strength = 1.0f;  // s: slope = s * (height difference per texel)
  BakeFilter filter = BakeFilter::Central;
};

/// Unit normals of the height field by finite differences (the filter), slope = strength x the
/// height difference per texel; the height field wraps at its borders.
NormalField bakeNormals(const HeightField& heights, const BakeOptions& options);

/// "dir/name-mipK.ext" for level k >= 1 of "dir/name.ext".
std::filesystem::path mipPath(const std::filesystem::path& out, int level);

/// Writes the base level to `out` and levels 1..mipLevels to mipPath(out, k), each atomically
/// (writeImage). RG8 is written as an 8-bit RGB PNG holding (x, y, 0): other tools read it as
/// what it is, and wrinkle's normal-map reader takes the zero third channel as "z rebuilt".
/// If any write fails, the files written before it are removed again.
/// Returns the paths written.
Result<std::vector<std::filesystem::path>> writeNormalMaps(const std::filesystem::path& out,
                                                           const NormalField& base, int mipLevels,
                                                           NormalMapFormat format,
                                                           NormalConvention convention);

}  // namespace wrinkle
