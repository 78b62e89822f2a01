// wrinkle render: a scene to an image offscreen. All rendering lives in the engine; this file
// parses options, checks them before anything is allocated, and reports where the time went.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <memory>
#include <string>

#include "commands.h"

#include "gpu/context.h"
#include "gltf/import.h"
#include "image/image_data.h"
#include "gpu/offscreen.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"
#include "gpu/shader_compiler.h"
#include "cli/text_values.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// An output path must have the right extension and an existing folder: checked up front, so a
// bad path costs nothing and leaves nothing behind.
Status checkOutput(const std::string& option, const fs::path& path, const char* ext) {
  if (path.extension() != ext)
    return Error{option + " '" + path.string() + "': the file name must end in " + ext};
  fs::path dir = path.parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    return Error{option + " '" + path.string() + "': folder '" + dir.string() + "' does not exist"};
  return {};
}

struct RenderArgs {
  std::string shape = "sphere";
  std::string scene;
  std::string method = "normal-map";
  std::string height = "bumps";
  float amplitude = ProceduralSceneDesc{}.height.amplitude;
  float frequency = ProceduralSceneDesc{}.height.frequency;
  std::string normalMapFile;
  int normalMapSize = ProceduralSceneDesc{}.normalMapSize;
  std::string normalMapFormat = "rgb8";
  std::string heightFilter = "central";
  std::string sampling = "trilinear";
  std::string displacement = "mesh";
  std::string precision = "fp32";
  int displacedSegments = ProceduralSceneDesc{}.displacedSegments;
  std::string size = "1024x1024";
  std::string out = "wrinkle.png";
  std::string normalsOut;
  std::string eye, target, light, lightDir;
  float fov = 40.0f;
  float ortho = 0.0f;
  bool blinnPhong = false;
  std::string device;
  bool validation = false;
  bool noValidation = false;
  int timeoutMs = 60000;
  std::string cacheDir;
  bool noCache = false;
  bool quiet = false;
  bool methodGiven = false;
};

int runRender(const RenderArgs& a) {
  const auto start = Clock::now();
  auto t0 = start;
  // Everything the user typed is checked before Vulkan starts.
  if (!a.scene.empty() && !fs::is_regular_file(a.scene))
    return fail("--scene '" + a.scene + "': no such file");
  auto shape = parseShape(a.shape);
  if (!shape) return fail("--shape: " + shape.error().message);
  auto method = parseBumpMethod(a.method);
  if (!method) return fail("--method: " + method.error().message);
  auto heightFn = parseHeightFunction(a.height);
  if (!heightFn) return fail("--height: " + heightFn.error().message);
  auto size = parseImageSize("--size", a.size);
  if (!size) return fail(size.error().message);
  if (Status s = checkOutput("--out", a.out, ".png"); !s) return fail(s.error().message);
  if (!a.normalsOut.empty())
    if (Status s = checkOutput("--normals-out", a.normalsOut, ".exr"); !s) return fail(s.error().message);
  if (a.normalMapSize < 1 || a.normalMapSize > 8192)
    return fail("--normal-map-size " + std::to_string(a.normalMapSize) + ": must be 1 to 8192");
  auto heightFilter = parseHeightFilter(a.heightFilter);
  if (!heightFilter) return fail("--height-filter: " + heightFilter.error().message);
  if (a.displacedSegments < 1 || a.displacedSegments > 4096)
    return fail("--displaced-segments " + std::to_string(a.displacedSegments) + ": must be 1 to 4096");
  auto normalMapFormat = parseNormalMapFormat(a.normalMapFormat);
  if (!normalMapFormat) return fail("--normal-map-format: " + normalMapFormat.error().message);
  auto sampling = parseTextureSampling(a.sampling);
  if (!sampling) return fail("--sampling: " + sampling.error().message);
  auto displacement = parseDisplacement(a.displacement);
  if (!displacement) return fail("--displacement: " + displacement.error().message);
  auto precision = parseShadingPrecision(a.precision);
  if (!precision) return fail("--precision: " + precision.error().message);
  if (!a.normalMapFile.empty() && !fs::is_regular_file(a.normalMapFile))
    return fail("--normal-map '" + a.normalMapFile + "': no such file");
  if (!std::isfinite(a.amplitude) || !std::isfinite(a.frequency) || a.frequency <= 0)
    return fail("--amplitude and --frequency must be finite, --frequency above 0");
  if (!(a.fov > 1.0f && a.fov < 179.0f)) return fail("--fov must be between 1 and 179 degrees");
  if (a.timeoutMs <= 0) return fail("--timeout-ms must be positive");

  auto [width, height] = *size;
  ProceduralSceneDesc desc;
  desc.shape = *shape;
  desc.method = *method;
  desc.height = {.function = *heightFn, .amplitude = a.amplitude, .frequency = a.frequency};
  desc.normalMapSize = a.normalMapSize;
  desc.normalMapFormat = *normalMapFormat;
  desc.bumpSampling = *sampling;
  desc.precision = *precision;
  desc.displacement = *displacement;
  desc.normalMapFile = a.normalMapFile;
  desc.heightFilter = *heightFilter;
  desc.displacedSegments = a.displacedSegments;
  desc.aspect = float(width) / float(height);

  std::optional<glm::vec3> eye, target, light, lightDir;
  for (auto [opt, text, dst] : {std::tuple{"--eye", &a.eye, &eye}, std::tuple{"--target", &a.target, &target},
                                std::tuple{"--light", &a.light, &light},
                                std::tuple{"--light-dir", &a.lightDir, &lightDir}}) {
    if (text->empty()) continue;
    auto v = parseVec3(opt, *text);
    if (!v) return fail(v.error().message);
    *dst = *v;
  }
  if (light && lightDir) return fail("--light and --light-dir exclude each other");
  const double parseMs = msSince(t0);

  t0 = Clock::now();
  Result<Scene> scene = Error{};
  if (a.scene.empty()) {
    scene = makeProceduralScene(desc);
  } else {
    GltfLoadReport report;
    scene = loadGltf(a.scene, {.aspect = desc.aspect}, &report);
    for (const std::string& w : report.warnings) std::fprintf(stderr, "wrinkle: warning: %s\n", w.c_str());
  }
  if (!scene) return fail(scene.error().message);
  Scene& sc = *scene;
  // An explicit --method on a glTF scene overrides its materials: flat everywhere, or the normal
  // map wherever a material has one.
  if (!a.scene.empty() && a.methodGiven)
    for (auto& obj : sc.objects)
      if (*method == BumpMethod::Flat || obj.material.normalMap) obj.material.method = *method;
  const double sceneMs = msSince(t0);
  for (auto& obj : sc.objects) {
    obj.material.blinnPhong = a.blinnPhong;
    // Material options apply to glTF materials too (the procedural scene already has them).
    obj.material.bumpSampling = *sampling;
    obj.material.precision = *precision;
  }
  if (eye || target || a.ortho > 0) {
    glm::vec3 e = eye.value_or(glm::vec3(0, 0, 3.2f)), t = target.value_or(glm::vec3(0));
    sc.camera = a.ortho > 0 ? orthographicCamera(e, t, a.ortho, desc.aspect)
                            : perspectiveCamera(e, t, a.fov, desc.aspect);
  }
  if (light) sc.light = {.position = *light, .directional = false};
  if (lightDir) sc.light = {.position = *lightDir, .directional = true};

  t0 = Clock::now();
  ContextOptions ctxOptions;
#ifdef WRINKLE_VALIDATION_DEFAULT
  ctxOptions.validation = !a.noValidation;
#else
  ctxOptions.validation = a.validation;
#endif
  ctxOptions.device = a.device;
  auto ctx = Context::create(ctxOptions);
  if (!ctx) return fail(ctx.error().message, a.device.empty() ? kExitFailure : kExitBadInput);
  preloadImageIo();  // OIIO's dlopen (~0.4 s) overlaps the render; after the driver's dlopen
  const double contextMs = msSince(t0);

  ShaderCompilerOptions compilerOptions;
  if (!a.noCache) compilerOptions.diskCacheDir = a.cacheDir.empty() ? defaultSpirvCacheDir() : fs::path(a.cacheDir);
  ShaderCompiler compiler(compilerOptions);

  auto result = renderOffscreen(**ctx, compiler, sc,
                                {.width = width,
                                 .height = height,
                                 .normalAov = !a.normalsOut.empty(),
                                 .timeout = std::chrono::milliseconds(a.timeoutMs)});
  if (!result) return fail(result.error().message, kExitFailure);

  t0 = Clock::now();
  if (Status s = writeImage(a.out, result->color); !s) return fail(s.error().message, kExitFailure);
  if (!a.normalsOut.empty())
    if (Status s = writeImage(a.normalsOut, result->normals); !s) return fail(s.error().message, kExitFailure);
  const double writeMs = msSince(t0);

  const std::size_t messages = (*ctx)->validationMessageCount();
  if (!a.quiet) {
    const StageTimes& st = result->times;
    std::printf("wrinkle render: %s, %s, %ux%u on %s%s\n",
                a.scene.empty() ? shapeName(desc.shape) : a.scene.c_str(), bumpMethodName(desc.method),
                width, height, (*ctx)->deviceSummary().name.c_str(),
                (*ctx)->validationEnabled() ? " (validation on)" : "");
    std::printf("  %-22s %8.2f ms\n", "options", parseMs);
    std::printf("  %-22s %8.2f ms\n", "scene (mesh, bake)", sceneMs);
    std::printf("  %-22s %8.2f ms\n", "instance + device", contextMs);
    std::printf("  %-22s %8.2f ms  (%d compiled, %d cached)\n", "shader compile", st.shaderCompileMs,
                st.shadersCompiled, st.shadersCached);
    std::printf("  %-22s %8.2f ms\n", "pipeline creation", st.pipelineMs);
    std::printf("  %-22s %8.2f ms\n", "upload", st.uploadMs);
    std::printf("  %-22s %8.2f ms\n", "draw (submit + wait)", st.drawMs);
    std::printf("  %-22s %8.2f ms\n", "readback", st.readbackMs);
    std::printf("  %-22s %8.2f ms\n", "file write", writeMs);
    std::printf("  %-22s %8.2f ms  (process start-up and exit not included)\n", "total", msSince(start));
    std::printf("wrote %s\n", fs::absolute(a.out).c_str());
    if (!a.normalsOut.empty()) std::printf("wrote %s\n", fs::absolute(a.normalsOut).c_str());
  }
  if (messages > 0) return fail(std::to_string(messages) + " validation messages (see above)", kExitFailure);
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* render = app.add_subcommand("render", "Render a scene offscreen to a PNG (and optionally the normals to EXR)");
  render->footer(
      "\nExamples:\n"
      "  wrinkle render --out sphere.png\n"
      "  wrinkle render --shape plane --method flat --size 512x512 --out plane.png\n"
      "  wrinkle render --normals-out normals.exr --light-dir 0,1,1 --out lit.png\n"
      "Conventions: eye space looks down -Z with +Y up; normals are eye-space unit vectors;\n"
      "UV origin top-left (glTF); normal maps are OpenGL-style (+Y up in the image).");
  render->add_option("--shape", a->shape, "Procedural shape: plane, sphere or torus")->capture_default_str();
  render->add_option("--scene", a->scene, "glTF 2.0 scene (.gltf or .glb) instead of a procedural shape");
  CLI::Option* methodOption =
      render->add_option("--method", a->method, "Bump method: flat, blinn-analytic, blinn-height, normal-map, normal-map-cotangent, "
                         "surface-gradient, displaced, or exact (the ground truth)")->capture_default_str();
  render->add_option("--height", a->height, "Height function: sines, bumps or bricks")
      ->capture_default_str();
  render->add_option("--amplitude", a->amplitude, "Height amplitude, in surface units")->capture_default_str();
  render->add_option("--frequency", a->frequency, "Height features per unit of UV")->capture_default_str();
  render->add_option("--normal-map", a->normalMapFile, "Read this tangent-space normal map instead of baking one");
  render->add_option("--normal-map-size", a->normalMapSize, "Texels per side of the baked normal map")
      ->capture_default_str();
  render->add_option("--normal-map-format", a->normalMapFormat, "Baked normal map format: rgb8, rg8 (z rebuilt) or rgb16")
      ->capture_default_str();
  render->add_option("--height-filter", a->heightFilter, "blinn-height's differences: forward, central, sobel or gather")
      ->capture_default_str();
  render->add_option("--sampling", a->sampling,
                     "Bump texture sampling: trilinear, level0 (explicit LOD 0, bilinear) or nearest")
      ->capture_default_str();
  render->add_option("--precision", a->precision, "Shading arithmetic: fp32 or fp16 (float16_t)")
      ->capture_default_str();
  render->add_option("--displaced-segments", a->displacedSegments,
                     "Segments per side of the displaced method's geometry")
      ->capture_default_str();
  render->add_option("--displacement", a->displacement,
                     "displaced: a dense mesh displaced on the CPU (mesh) or a coarse one tessellated on the GPU "
                     "(tessellation: 16 segments x level up to 8, then a finer coarse mesh)")
      ->capture_default_str();
  render->add_option("--size", a->size, "Image size WIDTHxHEIGHT (at most 16384 per side)")->capture_default_str();
  render->add_option("--out", a->out, "Output PNG (8-bit sRGB)")->capture_default_str();
  render->add_option("--normals-out", a->normalsOut, "Also write the eye-space shading normals (RGBA32F EXR; alpha = coverage)");
  render->add_option("--eye", a->eye, "Camera position x,y,z (world)");
  render->add_option("--target", a->target, "Point the camera looks at, x,y,z (default 0,0,0)");
  render->add_option("--fov", a->fov, "Vertical field of view in degrees (perspective)")->capture_default_str();
  render->add_option("--ortho", a->ortho, "Orthographic camera showing this half-height instead of perspective");
  render->add_option("--light", a->light, "Point light position x,y,z (world)");
  render->add_option("--light-dir", a->lightDir, "Directional light: direction towards the light x,y,z (world)");
  render->add_flag("--blinn-phong", a->blinnPhong, "Blinn-Phong highlight (N.H) instead of Phong (R.V)");
  render->add_option("--device", a->device, "Vulkan device by index or part of its name (default: lavapipe)");
  render->add_flag("--validation", a->validation, "Enable the Vulkan validation layer (on by default in Debug builds)");
  render->add_flag("--no-validation", a->noValidation, "Disable the validation layer in Debug builds");
  render->add_option("--timeout-ms", a->timeoutMs, "Give up on the GPU after this long")->capture_default_str();
  render->add_option("--cache-dir", a->cacheDir, "SPIR-V cache folder (default ~/.cache/wrinkle)");
  render->add_flag("--no-cache", a->noCache, "Do not read or write the on-disk SPIR-V cache");
  render->add_flag("--quiet", a->quiet, "Print nothing on success");

  return {render, [a, methodOption] {
            a->methodGiven = methodOption->count() > 0;
            return runRender(*a);
          }};
}

}  // namespace wrinkle::cli
