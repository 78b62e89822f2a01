#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "core/clock.h"
#include "gpu/context.h"
#include "gpu/device_handle.h"
#include "gpu/offscreen.h"
#include "gpu/vk_check.h"
#include "scene/height.h"
#include "wrinkle_shared.h"

namespace wrinkle {
namespace {

// The shared header's structs must have the layout GLSL gives them (std140 / std430).
static_assert(sizeof(gpu::FrameUniforms) == 64 + 14 * 16);
static_assert(offsetof(gpu::FrameUniforms, normalFrame) == 64 + 13 * 16);
static_assert(offsetof(gpu::FrameUniforms, lightPositionView) == 64);
static_assert(offsetof(gpu::FrameUniforms, options) == 64 + 5 * 16);
static_assert(sizeof(gpu::DrawConstants) == 128, "lavapipe's maxPushConstantsSize is 128");
static_assert(offsetof(gpu::DrawConstants, normalFromModel0) == 64);
static_assert(offsetof(gpu::DrawConstants, params) == 112);


// CPU time of the whole process (every thread), in milliseconds.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

template <class T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span(v));
}

struct Variant {
  std::vector<ShaderDefine> vertexDefines;
  std::vector<ShaderDefine> fragmentDefines;
  std::vector<VertexStream> streams;
  std::string key;
  IncludeMap includes;  // a shader height's file behind "wrinkle_height_shader.glsl"
};

// The include name a HeightFunction::Shader file is read under (shaders/include/height_shader.glsl).
constexpr const char* kHeightShaderInclude = "wrinkle_height_shader.glsl";

// What a pipeline of a shader height depends on besides the defines: the file and its content
// now, so that a cache never serves the pipeline of an older version of the file.
std::string heightShaderKey(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return "+shader=" + file.generic_string() + "#" +
         std::to_string(std::hash<std::string>{}(std::move(text).str()));
}

// Only what the draw needs: a flat material gets no UV or tangent stream and no normal-map code.
// blinn-height's central differences taken once at upload and sampled in one tap (heightGradientImage),
// for 8- and 16-bit heights, whose differences half float holds to 2^-11 of themselves; a float height
// map (any range) and the test switch keep the four taps of the heights.
bool heightDifferencesAtUpload(const Material& m) {
  return m.method == BumpMethod::BlinnHeight && m.heightFilter == HeightFilter::Central && !m.debugHeightTaps &&
         m.heightMap && m.heightMap->type != PixelType::F32;
}

Variant variantFor(const DrawRequirements& req, bool normalAov, const Material& m) {
  const HeightFilter filter = m.heightFilter;
  Variant v;
  // Tessellated draws build position and normal on the GPU from (u, v): the only stream.
  if (!req.tessellated) {
    v.streams.push_back({WRINKLE_LOCATION_POSITION, VK_FORMAT_R32G32B32_SFLOAT, 12});
    v.streams.push_back({WRINKLE_LOCATION_NORMAL, VK_FORMAT_R32G32B32_SFLOAT, 12});
  }
  if (req.uvs) {
    v.vertexDefines.push_back({"WRINKLE_UVS", ""});
    v.streams.push_back({WRINKLE_LOCATION_UV, VK_FORMAT_R32G32_SFLOAT, 8});
  }
  if (req.tangents) {
    v.vertexDefines.push_back({"WRINKLE_TANGENTS", ""});
    v.streams.push_back({WRINKLE_LOCATION_TANGENT, VK_FORMAT_R32G32B32A32_SFLOAT, 16});
  }
  v.fragmentDefines = v.vertexDefines;
  if (req.normalMap && req.tangents) v.fragmentDefines.push_back({"WRINKLE_METHOD_NORMAL_MAP", ""});
  if (req.normalMap) v.fragmentDefines.push_back({"WRINKLE_NORMAL_MAP", ""});
  if (req.method == BumpMethod::BlinnAnalytic) v.fragmentDefines.push_back({"WRINKLE_METHOD_BLINN_ANALYTIC", ""});
  if (req.method == BumpMethod::Exact) v.fragmentDefines.push_back({"WRINKLE_METHOD_EXACT", ""});
  if (req.method == BumpMethod::BlinnHeight)
    v.fragmentDefines.push_back({"WRINKLE_METHOD_BLINN_HEIGHT", std::to_string(int(filter))});
  if (req.method == BumpMethod::NormalMapCotangent)
    v.fragmentDefines.push_back({"WRINKLE_METHOD_NORMAL_MAP_COTANGENT", ""});
  if (req.method == BumpMethod::SurfaceGradient)
    v.fragmentDefines.push_back({"WRINKLE_METHOD_SURFACE_GRADIENT", ""});
  if (req.heightMap) v.fragmentDefines.push_back({"WRINKLE_HEIGHT_MAP", ""});
  if (req.normalMapTwoChannel) v.fragmentDefines.push_back({"WRINKLE_NORMAL_MAP_RG", ""});
  if (req.bumpSampling != TextureSampling::Trilinear) v.fragmentDefines.push_back({"WRINKLE_SAMPLE_LEVEL0", ""});
  if (req.fp16) v.fragmentDefines.push_back({"WRINKLE_FP16", ""});
  if (req.heightShader) {
    v.fragmentDefines.push_back({"WRINKLE_USER_HEIGHT", ""});
    v.vertexDefines.push_back({"WRINKLE_USER_HEIGHT", ""});  // displace.tese evaluates it too
    v.includes = {{kHeightShaderInclude, m.height.shaderFile}};
  }
  if (m.debugFlipScreenY) v.fragmentDefines.push_back({"WRINKLE_DEBUG_FLIP_SCREEN_Y", ""});
  if (req.method == BumpMethod::BlinnHeight && m.heightFilter == HeightFilter::Central && !heightDifferencesAtUpload(m))
    v.fragmentDefines.push_back({"WRINKLE_HEIGHT_TAPS", ""});
  if (req.baseColorTexture) v.fragmentDefines.push_back({"WRINKLE_BASE_COLOR_TEXTURE", ""});
  if (req.uvTransform) v.fragmentDefines.push_back({"WRINKLE_UV_TRANSFORM", ""});
  if (req.doubleSided) v.fragmentDefines.push_back({"WRINKLE_DOUBLE_SIDED", ""});
  if (normalAov) v.fragmentDefines.push_back({"WRINKLE_NORMAL_AOV", ""});
  if (m.debugView != DebugView::None)
    v.fragmentDefines.push_back({"WRINKLE_DEBUG_VIEW", std::to_string(int(m.debugView))});
  // The key names every define and its value: variants differing only in a value (blinn-height's
  // filter) must not share a pipeline.
  for (const auto& d : v.fragmentDefines)
    v.key += (v.key.empty() ? "" : "+") + d.name + (d.value.empty() ? "" : "=" + d.value);
  if (v.key.empty()) v.key = "flat";
  if (req.tessellated) v.key += "+tessellated";  // the same fragment stage after other stages
  if (req.heightShader) v.key += heightShaderKey(m.height.shaderFile);
  return v;
}

}  // namespace

glm::mat3 normalMatrix(const glm::mat3& modelView) {
  // In double: entries grow with the square of the scale (1e8 at 1:1e4).
  const glm::dmat3 m(modelView);
  glm::dmat3 c(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  const double det = glm::dot(m[0], c[0]);
  double largest = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) largest = std::max(largest, std::abs(c[i][j]));
  if (!(largest > 0.0) || !std::isfinite(largest)) return glm::mat3(0.0f);
  return glm::mat3(c * ((det < 0.0 ? -1.0 : 1.0) / largest));
}

Status checkTargetSize(std::uint32_t width, std::uint32_t height) {
  if (width == 0 || height == 0) return Error{"the image size must be at least 1x1"};
  if (width > kMaxTargetSize || height > kMaxTargetSize)
    return Error{"image size " + std::to_string(width) + "x" + std::to_string(height) +
                 " exceeds the limit of " + std::to_string(kMaxTargetSize) + " pixels per side"};
  return {};
}

namespace {

// What the material's debug view needs that the mesh or the method may lack.
Status checkDebugView(const SceneObject& obj, const DrawRequirements& req) {
  const Material& m = obj.material;
  const std::string view = std::string("the ") + debugViewName(m.debugView) + " debug view";
  if (m.debugView == DebugView::NormalTexture && !req.normalMap)
    return Error{view + " needs a method that reads a normal map (normal-map, normal-map-cotangent), not " +
                 bumpMethodName(m.method)};
  if (m.debugView == DebugView::AngleError && m.surface.kind == AnalyticSurface::None)
    return Error{view + " needs the exact surface under the mesh: use a procedural shape"};
  if (req.tangents && !req.normalMap && obj.mesh.tangents.size() != obj.mesh.vertexCount())
    return Error{view + " needs tangents, which this mesh lacks (a glTF mesh gets them with a normal map)"};
  if (m.debugView == DebugView::AngleError && !(m.debugScaleDeg > 0.0f && std::isfinite(m.debugScaleDeg)))
    return Error{view + ": the full scale must be above 0 degrees"};
  return {};
}

// What a draw of `obj` needs that the device, the mesh or the material may lack.
Status checkDrawable(const Context& ctx, const SceneObject& obj, const DrawRequirements& req) {
  const Material& m = obj.material;
  const std::string where = "object '" + obj.name + "'";
  if (Status s = checkDebugView(obj, req); !s) return Error{where + ": " + s.error().message};
  if (req.normalMap && !m.normalMap) return Error{where + ": normal-map material has no normal map"};
  if (req.heightMap && !m.heightMap)
    return Error{where + ": " + std::string(bumpMethodName(m.method)) + " needs a height map"};
  if (req.fp16 && !ctx.capabilities().shaderFloat16)
    return Error{where + ": fp16 shading needs shaderFloat16, which device '" + ctx.deviceSummary().name +
                 "' lacks"};
  if (req.tessellated && req.tangents)
    return Error{where + ": GPU displacement builds no tangent frame; use --displacement mesh with " +
                 bumpMethodName(m.method)};
  if (req.tessellated && !ctx.capabilities().tessellationShader)
    return Error{where + ": GPU displacement needs tessellationShader, which device '" +
                 ctx.deviceSummary().name + "' lacks"};
  if (req.tangents && obj.mesh.tangents.size() != obj.mesh.vertexCount())
    return Error{where + ": the material needs tangents but the mesh has none"};
  if (req.analyticSurface && m.surface.kind == AnalyticSurface::None)
    return Error{where + ": " + bumpMethodName(m.method) +
                 " needs the exact surface under the mesh: use a procedural shape"};
  if (req.uvs && obj.mesh.uvs.size() != obj.mesh.vertexCount())
    return Error{where + ": the material needs UVs but the mesh has none"};
  if (obj.mesh.normals.size() != obj.mesh.vertexCount() || obj.mesh.indices.empty())
    return Error{where + ": the mesh needs positions, normals and indices"};
  return {};
}

// The descriptor bindings of a variant: the frame uniforms, then one sampler per texture it reads.
std::vector<DescriptorBinding> bindingsFor(const DrawRequirements& req) {
  std::vector<DescriptorBinding> bindings = {
      {WRINKLE_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
       VkShaderStageFlags(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT |
                          (req.tessellated ? VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT : 0))}};
  const auto sampler = [&](std::uint32_t binding) {
    bindings.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT});
  };
  if (req.normalMap) sampler(WRINKLE_BINDING_NORMAL_MAP);
  if (req.baseColorTexture) sampler(WRINKLE_BINDING_BASE_COLOR);
  if (req.heightMap) sampler(WRINKLE_BINDING_HEIGHT_MAP);
  return bindings;
}

// A height map's texture keeps its pixels' precision: 8- and 16-bit UNORM, or 32-bit float.
VkFormat heightMapFormat(PixelType type) {
  if (type == PixelType::U8) return VK_FORMAT_R8_UNORM;
  return type == PixelType::U16 ? VK_FORMAT_R16_UNORM : VK_FORMAT_R32_SFLOAT;
}

// The bump texture's sampler: Level0 and Nearest read the top level only (no mips); Nearest
// filters nothing.
SamplerDesc bumpSamplerFor(const Material& m, TextureSampling sampling) {
  SamplerDesc sampler = m.normalSampler;
  if (sampling == TextureSampling::Nearest) {
    sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  }
  return sampler;
}

// Everything of a texture's description but its name: what the cache keys textures by, with the
// pixels.
std::string recipeOf(const TextureDesc& d) {
  const SamplerDesc& s = d.sampler;
  return "format " + std::to_string(int(d.format)) + " mips " + std::to_string(int(d.mipmaps)) + " mipFilter " +
         std::to_string(int(d.mipFilter)) + " sampler " + std::to_string(int(s.magFilter)) + " " +
         std::to_string(int(s.minFilter)) + " " + std::to_string(int(s.mipmapMode)) + " " +
         std::to_string(int(s.addressU)) + " " + std::to_string(int(s.addressV)) + " " +
         std::to_string(s.maxAnisotropy);
}

// The stages of a variant, compiled (or from the compiler's cache); the tessellation stages only
// for a tessellated draw.
struct VariantShaders {
  Result<CompiledShader> vertex = Error{}, fragment = Error{}, tessControl = Error{}, tessEvaluation = Error{};
};

Result<VariantShaders> compileVariant(ShaderCompiler& compiler, const DrawRequirements& req, const Variant& variant) {
  const std::filesystem::path dir = defaultShaderDir();
  VariantShaders out;
  out.vertex = compiler.compileFile(dir / (req.tessellated ? "displace.vert" : "mesh.vert"), ShaderStage::Vertex,
                                    variant.vertexDefines, variant.includes);
  if (!out.vertex) return out.vertex.error();
  out.fragment = compiler.compileFile(dir / "forward.frag", ShaderStage::Fragment, variant.fragmentDefines,
                                      variant.includes);
  if (!out.fragment) return out.fragment.error();
  if (req.tessellated) {
    out.tessControl = compiler.compileFile(dir / "displace.tesc", ShaderStage::TessControl, {});
    if (!out.tessControl) return out.tessControl.error();
    out.tessEvaluation = compiler.compileFile(dir / "displace.tese", ShaderStage::TessEvaluation,
                                              variant.vertexDefines, variant.includes);
    if (!out.tessEvaluation) return out.tessEvaluation.error();
  }
  return out;
}

}  // namespace

Status compileSceneShaders(ShaderCompiler& compiler, const Scene& scene, bool normalAov) {
  for (const SceneObject& obj : scene.objects) {
    const DrawRequirements req = requirementsOf(obj.material);
    if (auto compiled = compileVariant(compiler, req, variantFor(req, normalAov, obj.material)); !compiled)
      return compiled.error();
  }
  return {};
}

// GpuScene::create's steps, with what they share in reach.
struct GpuScene::Builder {
  GpuScene& gs;
  Context& ctx;
  ShaderCompiler& compiler;
  const TargetFormats& formats;
  UploadBatch& upload;
  RenderCache& cache;

  // The variant's shaders and pipeline, from the cache where a scene before made them. The key
  // names what else the pipeline depends on: the attachment formats.
  Result<std::shared_ptr<const CachedPipeline>> pipelineFor(const DrawRequirements& req, const Variant& variant) {
    std::string key = variant.key + "|formats";
    for (VkFormat f : formats.color) key += " " + std::to_string(int(f));
    key += " depth " + std::to_string(int(formats.depth));
    return cache.pipeline(key, [&]() -> Result<CachedPipeline> { return makePipeline(req, variant); });
  }

  Result<CachedPipeline> makePipeline(const DrawRequirements& req, const Variant& variant) {
    auto t0 = Clock::now();
    auto shaders = compileVariant(compiler, req, variant);
    if (!shaders) return shaders.error();
    const Result<CompiledShader>&vs = shaders->vertex, &fs = shaders->fragment, &tcs = shaders->tessControl,
                                &tes = shaders->tessEvaluation;
    std::vector<const CompiledShader*> compiled = {&*vs, &*fs};
    if (req.tessellated) {
      compiled.push_back(&*tcs);
      compiled.push_back(&*tes);
    }
    gs.times_.shaderCompileMs += msSince(t0);
    for (const auto* s : compiled) (s->fromCache ? gs.times_.shadersCached : gs.times_.shadersCompiled)++;

    t0 = Clock::now();
    CachedPipeline made{.setLayout = DescriptorSetLayout(ctx, bindingsFor(req), "setLayout." + variant.key)};
    made.pipeline = Pipeline(ctx, {.vertexSpirv = &vs->spirv,
                                   .fragmentSpirv = &fs->spirv,
                                   .tessControlSpirv = req.tessellated ? &tcs->spirv : nullptr,
                                   .tessEvaluationSpirv = req.tessellated ? &tes->spirv : nullptr,
                                   .vertexStreams = variant.streams,
                                   .colorFormats = formats.color,
                                   .depthFormat = formats.depth,
                                   .topology = req.tessellated ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST
                                                               : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
                                   .cullMode = req.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT,
                                   .dynamicFrontFace = true,
                                   .setLayouts = {made.setLayout.handle()},
                                   .pushConstantSize = sizeof(gpu::DrawConstants),
                                   .name = "pipeline." + variant.key});
    gs.times_.pipelineMs += msSince(t0);
    return made;
  }

  // The vertex streams the variant reads, in DrawInfo::vertexStreams order, and the indices.
  void uploadMesh(const SceneObject& obj, const DrawRequirements& req, GpuDraw& d) {
    const MeshData& mesh = obj.mesh;
    const VkBufferUsageFlags vb = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
    if (!req.tessellated) {
      d.streams.push_back(upload.buffer(bytesOf(mesh.positions), vb, obj.name + ".positions"));
      d.streams.push_back(upload.buffer(bytesOf(mesh.normals), vb, obj.name + ".normals"));
    }
    if (req.uvs) d.streams.push_back(upload.buffer(bytesOf(mesh.uvs), vb, obj.name + ".uvs"));
    if (req.tangents) d.streams.push_back(upload.buffer(bytesOf(mesh.tangents), vb, obj.name + ".tangents"));
    d.indices = upload.buffer(bytesOf(mesh.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, obj.name + ".indices");
    d.indexCount = static_cast<std::uint32_t>(mesh.indices.size());
  }

  // Only the textures the variant samples, each from the cache where equal pixels were uploaded
  // with the same description before.
  Status uploadTextures(const SceneObject& obj, const DrawRequirements& req, GpuDraw& d) {
    const Material& m = obj.material;
    const SamplerDesc bumpSampler = bumpSamplerFor(m, req.bumpSampling);
    const bool bumpMips = req.bumpSampling == TextureSampling::Trilinear;
    const auto create = [&](std::shared_ptr<const Texture>& into, const std::shared_ptr<const ImageData>& img,
                            const TextureDesc& desc) -> Status {
      auto tex = cache.texture(img, recipeOf(desc), [&] { return Texture::create(upload, ctx, *img, desc); });
      if (!tex) return tex.error();
      into = std::move(*tex);
      return {};
    };
    if (req.normalMap)
      if (Status s = create(d.normalMap, m.normalMap,
                            {.format = m.normalMapFormat,
                             .mipmaps = m.normalMipmaps && bumpMips,
                             .mipFilter = MipFilter::NormalMap,
                             .sampler = bumpSampler,
                             .name = obj.name + ".normalMap"});
          !s)
        return s;
    if (req.heightMap && heightDifferencesAtUpload(m)) {
      // Central differences are sampled, taken once here (heightGradientImage): one tap a pixel.
      const TextureDesc desc{.format = VK_FORMAT_R16G16B16A16_SFLOAT,
                             .mipmaps = bumpMips,
                             .sampler = bumpSampler,
                             .name = obj.name + ".heightGradient"};
      auto tex = cache.texture(m.heightMap, recipeOf(desc) + " central differences", [&] {
        const ImageData gradient =
            heightGradientImage(*m.heightMap, bumpSampler.addressU == VK_SAMPLER_ADDRESS_MODE_REPEAT,
                                bumpSampler.addressV == VK_SAMPLER_ADDRESS_MODE_REPEAT);
        return Texture::create(upload, ctx, gradient, desc);
      });
      if (!tex) return tex.error();
      d.heightMap = std::move(*tex);
    } else if (req.heightMap) {
      if (Status s = create(d.heightMap, m.heightMap,
                            {.format = heightMapFormat(m.heightMap->type),
                             .mipmaps = bumpMips,
                             .sampler = bumpSampler,
                             .name = obj.name + ".heightMap"});
          !s)
        return s;
    }
    if (req.baseColorTexture)
      return create(d.baseColor, m.baseColorTexture,
                    {.format = VK_FORMAT_R8G8B8A8_SRGB,  // 8-bit RGB(A) colour only
                     .sampler = m.baseColorSampler,
                     .name = obj.name + ".baseColor"});
    return {};
  }

  // The draw's uniform buffer and descriptor set, written with its textures.
  void bindResources(const SceneObject& obj, const DrawRequirements& req, GpuDraw& d) {
    d.uniforms = Buffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUsage::Upload,
                        obj.name + ".uniforms");
    d.set = gs.pool_.allocate(d.pipeline->setLayout);
    writeUniformBuffer(ctx.device(), d.set, WRINKLE_BINDING_FRAME, d.uniforms.handle(), sizeof(gpu::FrameUniforms));
    const auto sampler = [&](std::uint32_t binding, const Texture& tex) {
      writeCombinedImageSampler(ctx.device(), d.set, binding, tex.image().view(), tex.sampler());
    };
    if (req.normalMap) sampler(WRINKLE_BINDING_NORMAL_MAP, *d.normalMap);
    if (req.heightMap) sampler(WRINKLE_BINDING_HEIGHT_MAP, *d.heightMap);
    if (req.baseColorTexture) sampler(WRINKLE_BINDING_BASE_COLOR, *d.baseColor);
  }

  Status addObject(const SceneObject& obj) {
    const Material& m = obj.material;
    const DrawRequirements req = requirementsOf(m);
    const Variant variant = variantFor(req, formats.color.size() > 1, m);
    if (Status s = checkDrawable(ctx, obj, req); !s) return s;
    GpuDraw d;
    auto pipeline = pipelineFor(req, variant);
    if (!pipeline) return pipeline.error();
    d.pipeline = std::move(*pipeline);

    const auto t0 = Clock::now();
    uploadMesh(obj, req, d);
    if (Status s = uploadTextures(obj, req, d); !s) return s;
    bindResources(obj, req, d);
    d.model = obj.model;
    d.material = m;
    gs.times_.uploadMs += msSince(t0);
    gs.draws_.push_back(std::move(d));
    gs.info_.push_back({obj.name, req, variant.fragmentDefines, variant.streams, variant.key});
    return {};
  }
};

Result<std::unique_ptr<GpuScene>> GpuScene::create(Context& ctx, ShaderCompiler& compiler,
                                                   const Scene& scene, const TargetFormats& formats,
                                                   RenderCache* cache) {
  std::unique_ptr<GpuScene> gs(new GpuScene());
  const auto pool = static_cast<std::uint32_t>(std::max<std::size_t>(scene.objects.size(), 1));
  gs->pool_ = DescriptorPool(ctx, pool, 3, "scene.descriptorPool");
  RenderCache own;  // this scene's alone: equal textures of its objects uploaded once
  RenderCache& shared = cache ? *cache : own;
  // Textures recorded below stay in the cache only once their upload has run.
  RenderCache::PendingScope pending(shared);
  UploadBatch upload(ctx);  // every buffer and texture of the scene in one submit
  Builder builder{*gs, ctx, compiler, formats, upload, shared};
  for (const SceneObject& obj : scene.objects)
    if (Status s = builder.addObject(obj); !s) return s.error();
  const auto t0 = Clock::now();
  if (Status s = upload.submit(); !s) {
    if (s.error().badInput) return s.error();  // an image that does not decode: it names itself
    return Error{"scene upload: " + s.error().message};
  }
  pending.commit();
  gs->times_.uploadMs += msSince(t0);
  const UploadBatch::FillReport& fills = upload.fillReport();
  gs->times_.imagesDecoded += fills.decodes;
  gs->times_.imageDecodeSumMs += fills.decodeSumMs;
  gs->times_.imageDecodeCpuMs += fills.decodeCpuMs;
  gs->times_.textureFillMs += fills.wallMs;
  gs->updateUniforms(scene.camera, scene.light);
  return gs;
}

void GpuScene::updateUniforms(const Camera& camera, const Light& light) {
  view_ = camera.view;
  for (GpuDraw& d : draws_) {
    const Material& m = d.material;
    gpu::FrameUniforms u{};
    u.clipFromView = camera.projection;
    // Positions move with the view matrix; a direction (w = 0) only rotates.
    const float w = light.directional ? 0.0f : 1.0f;
    glm::vec4 l = camera.view * glm::vec4(light.position, w);
    u.lightPositionView = glm::vec4(glm::vec3(l), w);
    u.lightColor = glm::vec4(light.color, 0.0f);
    u.ambientColor = glm::vec4(light.ambient, 0.0f);
    u.baseColor = glm::vec4(m.baseColor, 1.0f);
    u.phong = {m.ka, m.kd, m.ks, m.shininess};
    u.options = {m.blinnPhong ? 1.0f : 0.0f, m.normalScale, m.debugScaleDeg, 0.0f};
    u.height = {float(int(m.height.function)), m.height.amplitude, m.height.frequency, 0.0f};
    u.surface = {float(int(m.surface.kind)), m.surface.params.x, m.surface.params.y, 0.0f};
    if (m.heightMap)
      u.heightMap = {m.heightScale, m.heightOffset, 1.0f / float(m.heightMap->width),
                     1.0f / float(m.heightMap->height)};
    if (m.height.function == HeightFunction::Shader) {  // the steps of its finite differences
      u.height.z = m.height.referenceStep;
      u.heightMap = {1.0f, 0.0f, m.height.step, m.height.step};
    }
    glm::vec3 r0, r1;
    m.baseColorUv.rows(r0, r1);
    u.baseColorUv0 = glm::vec4(r0, 0.0f);
    u.baseColorUv1 = glm::vec4(r1, 0.0f);
    m.normalUv.rows(r0, r1);
    u.normalUv0 = glm::vec4(r0, 0.0f);
    u.normalUv1 = glm::vec4(r1, 0.0f);
    const glm::mat2 frame = m.normalUv.normalFrame();
    u.normalFrame = {frame[0], frame[1]};
    std::memcpy(d.uniforms.mapped(), &u, sizeof(u));
  }
}

int GpuScene::record(VkCommandBuffer cmd, std::uint32_t maxTrianglesPerPass,
                     const std::function<void()>& nextPass) const {
  // In indices: three a triangle (a tessellated draw's patches have three control points too).
  const std::uint32_t limit = 3 * maxTrianglesPerPass;
  std::uint32_t inPass = 0;
  int passes = 1;
  for (const GpuDraw& d : draws_) {
    // Composed in double: far from the origin (1e6) view and model translations cancel, and a float
    // product would add its own rounding of 1e6-sized terms (docs/extremes.md).
    const glm::mat4 viewFromModel = glm::mat4(glm::dmat4(view_) * glm::dmat4(d.model));
    const glm::mat3 normalFromModel = normalMatrix(glm::mat3(viewFromModel));
    const bool mirrored = glm::determinant(glm::mat3(viewFromModel)) < 0.0f;
    gpu::DrawConstants pc{.viewFromModel = viewFromModel,
                          .normalFromModel0 = glm::vec4(normalFromModel[0], 0.0f),
                          .normalFromModel1 = glm::vec4(normalFromModel[1], 0.0f),
                          .normalFromModel2 = glm::vec4(normalFromModel[2], 0.0f),
                          .params = {mirrored ? -1.0f : 1.0f, float(d.material.tessellationLevel), 0.0f, 0.0f}};
    const Pipeline& pipeline = d.pipeline->pipeline;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.handle());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout(), 0, 1, &d.set, 0, nullptr);
    vkCmdPushConstants(cmd, pipeline.layout(), pipeline.pushStages(), 0, sizeof(pc), &pc);
    // A mirroring transform turns counter-clockwise triangles clockwise on screen.
    vkCmdSetFrontFace(cmd, mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    std::vector<VkBuffer> buffers;
    std::vector<VkDeviceSize> offsets(d.streams.size(), 0);
    for (const Buffer& b : d.streams) buffers.push_back(b.handle());
    vkCmdBindVertexBuffers(cmd, 0, static_cast<std::uint32_t>(buffers.size()), buffers.data(), offsets.data());
    vkCmdBindIndexBuffer(cmd, d.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
    // Bindings, push constants and dynamic state are the command buffer's: they hold in the next
    // pass.
    for (std::uint32_t first = 0; first < d.indexCount;) {
      if (limit > 0 && inPass == limit) {
        nextPass();
        ++passes;
        inPass = 0;
      }
      const std::uint32_t count =
          limit > 0 ? std::min(limit - inPass, d.indexCount - first) : d.indexCount;
      vkCmdDrawIndexed(cmd, count, 1, first, 0, 0);
      first += count;
      inPass += count;
    }
  }
  return passes;
}

Result<RenderResult> renderOffscreen(Context& ctx, ShaderCompiler& compiler, const Scene& scene,
                                     const RenderOptions& options) {
  if (Status s = checkTargetSize(options.width, options.height); !s) return s.error();
  if (Status s = checkOffscreenTarget(ctx, {options.width, options.height, options.normalAov}); !s)
    return s.error();
  // Shared, so that a frame that times out can hand them to the context (see below).
  const OffscreenDesc desc{options.width, options.height, options.normalAov};
  const std::uint32_t trianglesPerPass =
      ctx.deviceSummary().type == VK_PHYSICAL_DEVICE_TYPE_CPU ? options.maxTrianglesPerPass : 0;
  std::shared_ptr<OffscreenTarget> target =
      options.cache ? options.cache->target(ctx, desc) : std::make_shared<OffscreenTarget>(ctx, desc);
  auto created = GpuScene::create(ctx, compiler, scene, {target->colorFormats(), kDepthFormat}, options.cache);
  if (!created) return created.error();
  std::shared_ptr<GpuScene> gpuScene = std::move(*created);
  GpuScene& gs = *gpuScene;

  RenderResult result;
  result.times = gs.buildTimes();
  result.draws = gs.draws();
  // Timestamps around the pass; a query pool only when frames are timed.
  UniqueQueryPool queries;
  const bool timestamps = options.timedFrames > 0 && ctx.capabilities().timestamps;
  if (timestamps) {
    VkQueryPoolCreateInfo qi{.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                             .queryType = VK_QUERY_TYPE_TIMESTAMP,
                             .queryCount = 2};
    VK_CHECK(vkCreateQueryPool(ctx.device(), &qi, nullptr, queries.receive(ctx.device())));
  }
  const int frames = 1 + std::max(0, options.warmupFrames) + std::max(0, options.timedFrames);
  for (int frame = 0; frame < frames; ++frame) {
    const bool timed = frame > options.warmupFrames && options.timedFrames > 0;
    auto t0 = Clock::now();
    const double cpu0 = processCpuMs();
    Status s = ctx.submitAndWait(
        [&](VkCommandBuffer cmd) {
          if (timed && timestamps) {
            vkCmdResetQueryPool(cmd, queries.get(), 0, 2);
            vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries.get(), 0);
          }
          target->beginRendering(cmd, scene.background, /*keepDepth=*/trianglesPerPass > 0);
          result.passes = gs.record(cmd, trianglesPerPass, [&] { target->nextPass(cmd); });
          target->endRenderingAndCopy(cmd);
          if (timed && timestamps)
            vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, queries.get(), 1);
        },
        options.timeout);
    if (!s) {
      // Timed out: the device still reads the target, the scene's buffers and the query pool.
      // They stay alive (and the pool undestroyed) for the rest of the process.
      if (ctx.hung()) {
        ctx.keepWhileHung(target);
        ctx.keepWhileHung(gpuScene);
        (void)queries.release();
      }
      return s.error();
    }
    const double wall = msSince(t0);
    if (frame == 0) result.times.drawMs = wall;  // the first draw: includes the driver's shader compile
    if (!timed) continue;
    result.wallMs.push_back(wall);
    result.cpuMs.push_back(processCpuMs() - cpu0);
    if (timestamps) {
      std::uint64_t ticks[2] = {};
      VK_CHECK(vkGetQueryPoolResults(ctx.device(), queries.get(), 0, 2, sizeof(ticks), ticks,
                                     sizeof(std::uint64_t),
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      result.gpuMs.push_back(double(ticks[1] - ticks[0]) * ctx.capabilities().timestampPeriodNs * 1e-6);
    }
  }
  queries.reset();

  const auto t0 = Clock::now();
  result.color = target->readColor();
  result.normals = target->readNormals();
  result.times.readbackMs = msSince(t0);
  return result;
}

}  // namespace wrinkle
