// Procedural height functions phi(u, v) with exact first derivatives, and the CPU bake of a
// tangent-space normal map from a height (the lecture's rgb = 0.5 n + 0.5).
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "core/error.h"
#include "image/image_data.h"
#include "image/normal_map.h"
#include "scene/shapes.h"
#include "wrinkle_shared.h"

namespace wrinkle {

struct HeightSample {
  float h = 0.0f;
  float dhdu = 0.0f;
  float dhdv = 0.0f;
};

/// The values are the numbers the shaders read (shaders/include/wrinkle_shared.h).
enum class HeightFunction {
  Sines = WRINKLE_HEIGHT_SINES,    // sum of three sines, smooth everywhere
  Bumps = WRINKLE_HEIGHT_BUMPS,    // grid of Gaussian bumps
  Bricks = WRINKLE_HEIGHT_BRICKS,  // running-bond bricks with rounded mortar joints, C2 everywhere
  // `float height(vec2 uv)` in a GLSL file of the user's (HeightDesc::shaderFile; the playground),
  // evaluated on the GPU only: the CPU cannot run it (evaluateHeight gives 0), so the normal map
  // is baked on the GPU (render/height_bake.h), displacement is by tessellation, and blinn-height
  // and surface-gradient read the function instead of a height texture.
  Shader = WRINKLE_HEIGHT_SHADER,
};

struct HeightDesc {
  HeightFunction function = HeightFunction::Sines;
  float amplitude = 0.02f;  // in surface units (metres of the shape), before normal-map strength
  float frequency = 4.0f;   // features per unit of uv (bricks: bricks per unit u, 2x rows per v)
  // HeightFunction::Shader: the file, and the steps in uv of its derivatives' finite differences
  // (shaders/include/height_shader.glsl says why these): blinn-height's central differences
  // (4 taps) take `step`; every other use (blinn-analytic, exact, the normal-map bake, the
  // displaced vertices) takes the 6th-order central stencil (12 taps) with `referenceStep`.
  // Powers of two, so that uv +- k step is exact in fp32.
  std::filesystem::path shaderFile;
  float step = 1.0f / 4096.0f;
  float referenceStep = 1.0f / 512.0f;
};

Result<HeightFunction> parseHeightFunction(std::string_view name);
const char* heightFunctionName(HeightFunction function);

/// phi and its exact derivatives at uv (uv in texture units; the functions tile over [0,1]^2
/// when frequency is a whole number).
HeightSample evaluateHeight(const HeightDesc& desc, glm::vec2 uv);

/// evaluateHeight on a grid, a row at a time: the same samples, bit for bit, with what depends on
/// u alone evaluated once per column and what depends on v alone once per row (sines: one sine
/// and cosine a point instead of three). For the bakes and the grid meshes.
class HeightGrid {
 public:
  HeightGrid(const HeightDesc& desc, std::vector<float> us);
  /// out[i] = evaluateHeight(desc, {us[i], v}) for every column i; out holds us.size() samples.
  void row(float v, std::span<HeightSample> out) const;
  const std::vector<float>& us() const { return us_; }

 private:
  HeightDesc desc_;
  std::vector<float> us_;
  std::vector<std::array<double, 2>> columns_;  // sines: sin, cos of f u turns; bumps: the offset
};

/// The texel centres (i + 0.5) / n of n texels, as the bakes sample them.
std::vector<float> texelCentres(int n);

/// The tangent-space normal of a flat patch displaced by phi, when one unit of u spans `uSize`
/// surface units and one unit of v spans `vSize`:
/// n = normalize(-dphi/dx, -dphi/dy, 1) with x = u * uSize and y = -v * vSize (image-up, glTF).
glm::vec3 tangentSpaceNormal(const HeightSample& s, float uSize, float vSize);

/// The exact unit normal of the displaced surface f~ = f + phi n at s: with
/// f~_u = f_u + phi_u n + phi n_u and f~_v likewise, normalize(f~_v x f~_u) (wrinkle's
/// orientation, shapes.cpp). Falls back to s.normal where f~_v x f~_u vanishes.
glm::vec3 displacedNormal(const SurfacePoint& s, const HeightSample& h);

/// Blinn's (1978) approximation of the same normal: N~ = N + D with N = f_v x f_u and
/// D = phi_u (f_v x n) + phi_v (n x f_u), i.e. the exact cross product without the phi n_u and
/// phi n_v terms; normalized. Equal to displacedNormal on a plane; off by about
/// tilt * phi * curvature on a curved surface.
glm::vec3 blinnNormal(const SurfacePoint& s, const HeightSample& h);

/// The Vulkan format a normal map of this kind is uploaded as.
VkFormat normalMapVkFormat(NormalMapFormat format);

/// The exact tangent-space normals (tangentSpaceNormal of evaluateHeight) at the texel centres
/// ((x + 0.5) / width, (y + 0.5) / height) of a width x height map, row 0 at v = 0.
NormalField sampleNormals(const HeightDesc& desc, int width, int height, float uSize, float vSize);

/// A width x height tangent-space normal map of those normals, as a texture holds it:
/// encodeNormals(sampleNormals(...), format, OpenGl, Opaque), four channels with alpha at the
/// maximum code (two for Rg8).
ImageData bakeNormalMap(const HeightDesc& desc, int width, int height, float uSize, float vSize,
                        NormalMapFormat format);

/// blinn-height's central differences on the texel grid, done once: an RGBA32F image of
/// ((t[x+1] - t[x-1]) / 2, (t[y+1] - t[y-1]) / 2, t, 1) per texel of a one-channel height map t
/// (row y, column x; neighbours wrap where `wrapU` / `wrapV`, else clamp to the edge). Sampled
/// bilinearly it gives exactly the 4-tap central difference of the bilinear height with a step
/// of one texel (the difference of two lerps one texel apart is the lerp of the differences), in
/// one tap: the shader's default blinn-height path (shaders/include/bump_height.glsl).
ImageData heightGradientImage(const ImageData& heights, bool wrapU, bool wrapV);

/// A normal map where every texel holds the same encoded rgb (for tests and the flat control).
ImageData constantNormalMap(int width, int height, glm::u16vec3 rgb, NormalMapFormat format);

}  // namespace wrinkle
