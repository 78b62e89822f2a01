// The normal map of a height that only the GPU can evaluate (HeightFunction::Shader: a GLSL
// function in a file), baked by the engine's own renderer.
#pragma once

#include <chrono>

#include <glm/glm.hpp>

#include "core/error.h"
#include "image/image_data.h"
#include "image/normal_map.h"
#include "scene/height.h"

namespace wrinkle {

class Context;
class ShaderCompiler;
class RenderCache;

/// The tangent-space normals of `height` at the texel centres ((x + 0.5) / width, (y + 0.5) /
/// height) of a width x height map, row 0 at v = 0, for a shape where one unit of u (v) spans
/// unitSize.x (.y) surface units: what sampleNormals() takes on the CPU for the built-in heights.
/// Drawn as the exact method (the height's reference derivatives) on a unitSize.x x unitSize.y
/// plane seen straight on by an orthographic camera, one pixel per texel, and read from the
/// normal AOV. Fails as renderOffscreen() does (a shader error, a timeout).
Result<NormalField> bakeShaderHeightNormals(Context& ctx, ShaderCompiler& compiler,
                                            const HeightDesc& height, int width, int height_px,
                                            glm::vec2 unitSize, std::chrono::milliseconds timeout,
                                            RenderCache* cache = nullptr);

/// The same normals as a texture holds them, as bakeNormalMap() (scene/height.h) gives them:
/// encodeNormals(..., format, OpenGl, Opaque).
Result<ImageData> bakeShaderHeightNormalMap(Context& ctx, ShaderCompiler& compiler,
                                            const HeightDesc& height, int size, glm::vec2 unitSize,
                                            NormalMapFormat format,
                                            std::chrono::milliseconds timeout,
                                            RenderCache* cache = nullptr);

}  // namespace wrinkle
