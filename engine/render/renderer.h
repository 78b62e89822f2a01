// From a Scene to pixels: GpuScene uploads what the scene needs (vertex streams, textures,
// shader variants, pipelines) once; renderOffscreen() draws it into an OffscreenTarget and reads
// the result back. The window sample records GpuScene into its own swapchain passes instead.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/descriptors.h"
#include "core/error.h"
#include "image/image_data.h"
#include "gpu/pipeline.h"
#include "render/render_cache.h"
#include "scene/scene.h"
#include "gpu/shader_compiler.h"
#include "gpu/texture.h"

namespace wrinkle {

class Context;

/// Wall time of each stage, in milliseconds.
struct StageTimes {
  double shaderCompileMs = 0;
  double pipelineMs = 0;
  double uploadMs = 0;
  // Of the upload: the images decoded straight into their textures (ImageData::encoded), their
  // decode times summed (one core's worth, wall and CPU), and the fill of those textures (decode
  // and mip chain, all at once on the workers), start to end.
  int imagesDecoded = 0;
  double imageDecodeSumMs = 0, imageDecodeCpuMs = 0, textureFillMs = 0;
  double drawMs = 0;
  double readbackMs = 0;
  int shadersCompiled = 0;  // glslang runs
  int shadersCached = 0;    // served from the SPIR-V cache
};

/// One draw as built: what it needs and the variant made for it (tests read this).
struct DrawInfo {
  std::string objectName;
  DrawRequirements requirements;
  std::vector<ShaderDefine> defines;
  std::vector<VertexStream> vertexStreams;
  std::string variantKey;
};

struct TargetFormats {
  std::vector<VkFormat> color;  // [0] lit colour; [1] normal AOV when enabled
  VkFormat depth = VK_FORMAT_UNDEFINED;
};

class GpuScene {
 public:
  /// Expected failures: a shader that does not compile, a texture the device cannot hold, a
  /// normal-map material without a normal map. Pipelines and textures come from `cache` where an
  /// earlier scene made them (render_cache.h); without one, from a cache of this scene's own.
  static Result<std::unique_ptr<GpuScene>> create(Context& ctx, ShaderCompiler& compiler,
                                                  const Scene& scene, const TargetFormats& formats,
                                                  RenderCache* cache = nullptr);

  /// Writes camera, light and material uniforms for the next recorded frame.
  void updateUniforms(const Camera& camera, const Light& light);
  /// Binds and draws every object; call inside dynamic rendering with viewport and scissor set.
  void record(VkCommandBuffer cmd) const { record(cmd, 0, {}); }
  /// The same, in render passes of at most `maxTrianglesPerPass` triangles each (0: no limit): the
  /// draws in order, a draw split where a pass is full, and `nextPass` called between two passes:
  /// it ends the render pass and begins one that loads what the last stored
  /// (OffscreenTarget::nextPass). Returns how many passes there were. The pixels are the same:
  /// every fragment passes or fails the same depth test, in the same order, as in one pass.
  int record(VkCommandBuffer cmd, std::uint32_t maxTrianglesPerPass,
             const std::function<void()>& nextPass) const;

  const std::vector<DrawInfo>& draws() const { return info_; }
  const StageTimes& buildTimes() const { return times_; }

 private:
  struct GpuDraw {
    std::vector<Buffer> streams;  // one per vertex stream, in DrawInfo::vertexStreams order
    Buffer indices;
    std::uint32_t indexCount = 0;
    // Shared with the cache (and other draws of equal pixels).
    std::shared_ptr<const Texture> normalMap, baseColor, heightMap;
    Buffer uniforms;  // FrameUniforms, host-visible
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::shared_ptr<const CachedPipeline> pipeline;
    glm::mat4 model{1.0f};
    Material material;
  };

  struct Builder;  // create()'s steps (renderer.cpp)

  GpuScene() = default;
  DescriptorPool pool_;
  std::vector<GpuDraw> draws_;
  std::vector<DrawInfo> info_;
  StageTimes times_;
  glm::mat4 view_{1.0f};
};

struct RenderOptions {
  std::uint32_t width = 512;
  std::uint32_t height = 512;
  bool normalAov = false;
  std::chrono::milliseconds timeout = std::chrono::seconds(60);
  // Timing: the scene is drawn warmupFrames + timedFrames times (one submit each, waited on); each
  // timed frame records GPU timestamps around the pass (top of pipe before, bottom after) and its
  // wall time. The image read back is the last frame's.
  int warmupFrames = 0;
  int timedFrames = 0;
  // Shared with the other renders of a batch: pipelines, textures and the target (render_cache.h).
  // The image is the same with or without it.
  RenderCache* cache = nullptr;
  // On a CPU device, the most triangles one render pass draws (GpuScene::record; 0: no limit).
  // lavapipe bins every triangle of a pass in memory before it rasterizes any (up to 36 MB, then
  // in parts): a dense mesh's pass (the displaced method's 131k triangles at 256 segments) took
  // ~40 MB of fresh memory, ~20 ms to fault in on this project's VM. Passes of at most this many
  // reuse one part's memory for the next. On a GPU a draw is never split.
  std::uint32_t maxTrianglesPerPass = 16384;
};

struct RenderResult {
  ImageData color;    // RGBA8, sRGB-encoded
  ImageData normals;  // RGBA32F eye-space unit normal, alpha = coverage; empty without the AOV
  StageTimes times;
  std::vector<DrawInfo> draws;
  std::vector<double> gpuMs;   // per timed frame, from timestamps (empty without timestamp support)
  std::vector<double> wallMs;  // per timed frame: record, submit, wait
  // Per timed frame: CPU time of the whole process over the same span. On a CPU driver (lavapipe's
  // raster threads run in this process) it is the work itself, and does not grow when other
  // processes take the cores away; on a GPU it is only the driver's overhead.
  std::vector<double> cpuMs;
  int passes =
      1;  // render passes the (last) frame's objects took (RenderOptions::maxTrianglesPerPass)
};

/// The matrix that carries a normal of an object through `modelView`: the cofactor matrix
/// (columns m1 x m2, m2 x m0, m0 x m1), which is det(modelView) times the inverse transpose where
/// the inverse exists and is defined for every matrix. cof(M) (a x b) = (M a) x (M b): it gives
/// the transformed surface's normal exactly, also for a singular M that flattens the object
/// without turning a surface edge-on (glm::scale(0.5, 2, 0) on a square in z = 0); where M
/// flattens a surface edge-on the normal comes out zero and the shaders' fallback applies.
/// Signed by det: a mirroring M (det < 0) keeps outward normals outward, as the inverse transpose
/// does; det = 0 counts as unmirrored, as the front face does. Scaled so that its largest entry is
/// 1 (the shaders normalize: only the direction matters), so a scale of 1:1e4 stays in fp16's
/// range. The zero matrix when M has rank 1 or 0.
glm::mat3 normalMatrix(const glm::mat3& modelView);

/// Compiles (or finds in the compiler's cache) every shader `scene` will draw with, without a
/// device: a front end reports a shader's errors before it renders (the playground, whose render
/// runs in another process). The first error comes back as it is.
Status compileSceneShaders(ShaderCompiler& compiler, const Scene& scene, bool normalAov);

/// The size limits of a target, checked before anything is allocated.
Status checkTargetSize(std::uint32_t width, std::uint32_t height);

/// Renders `scene` once (plus any warm-up and timed frames) into a new offscreen target of
/// options.width x options.height and reads it back: RenderResult::color is the lit image (RGBA8,
/// sRGB, row 0 at the top), ::normals the eye-space shading normals when options.normalAov. Each
/// material's bump method picks its shader variant, compiled through `compiler` (and cached there).
/// Expected failures come back as an Error: a target size outside checkTargetSize(), a shader that
/// does not compile, a texture the device cannot hold, a material without the texture its method
/// needs, a frame that takes longer than options.timeout (the context then takes no more work).
/// A Vulkan call that should never fail throws VulkanError (gpu/vk_check.h); every object the
/// call created is destroyed either way.
Result<RenderResult> renderOffscreen(Context& ctx, ShaderCompiler& compiler, const Scene& scene,
                                     const RenderOptions& options);

}  // namespace wrinkle
