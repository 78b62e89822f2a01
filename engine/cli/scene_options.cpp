#include "cli/scene_options.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <tuple>

#include <CLI/CLI.hpp>

#include "cli/inputs.h"
#include "cli/text_values.h"
#include "gltf/import.h"

namespace fs = std::filesystem;

namespace wrinkle {
namespace {

void addMethodOptions(CLI::App& app, SceneOptionValues& v) {
  app.add_option("--method", v.method,
                 "Bump method: flat, blinn-analytic, blinn-height, normal-map, normal-map-cotangent, "
                 "surface-gradient, displaced, or exact (the ground truth). On a glTF scene it replaces "
                 "the materials' own: flat, normal-map and normal-map-cotangent only (materials without "
                 "a normal map are then drawn flat, with a warning); the others need a procedural shape")
      ->capture_default_str()
      ->each([&v](const std::string&) { v.methodGiven = true; });
  app.add_option("--normal-map", v.normalMapFile, "Read this tangent-space normal map instead of baking one");
  // The method's options, each shown with its default in --help.
  const auto withDefault = [&app](const char* name, auto& value, const char* help) {
    app.add_option(name, value, help)->capture_default_str();
  };
  withDefault("--normal-map-size", v.normalMapSize, "Texels per side of the baked normal map");
  withDefault("--normal-map-format", v.normalMapFormat, "Baked normal map format: rgb8, rg8 (z rebuilt) or rgb16");
  withDefault("--normal-scale", v.normalScale,
              "The normal map's x and y scaled by this (glTF normalTexture.scale; on a glTF scene it replaces "
              "the materials' own)");
  withDefault("--height-filter", v.heightFilter, "blinn-height's differences: forward, central, sobel or gather");
  withDefault("--sampling", v.sampling,
              "Bump texture sampling: trilinear, level0 (explicit LOD 0, bilinear) or nearest. A glTF material "
              "samples as its file's sampler says unless --sampling is given (which then replaces it, with a "
              "note); nearest stripes surface-gradient (a warning)");
  withDefault("--precision", v.precision, "Shading arithmetic: fp32 or fp16 (float16_t)");
  withDefault("--displaced-segments", v.displacedSegments, "Segments per side of the displaced method's geometry");
  withDefault("--displacement", v.displacement,
              "displaced: a dense mesh displaced on the CPU (mesh) or a coarse one tessellated on the GPU "
              "(tessellation: 16 segments x level up to 8, then a finer coarse mesh)");
}

void addCameraAndLightOptions(CLI::App& app, SceneOptionValues& v, unsigned groups) {
  if (groups & kCameraOptions) {
    app.add_option("--eye", v.eye,
                   "Camera position x,y,z (world); looking straight down the image's top is -Z, up +Z");
    app.add_option("--target", v.target, "Point the camera looks at, x,y,z (default 0,0,0)");
    app.add_option("--fov", v.fov, "Vertical field of view in degrees, above 0 and below 180 (perspective)")
        ->capture_default_str();
  }
  if (groups & kOrthoOption)
    app.add_option("--ortho", v.ortho,
                   "Orthographic camera showing this half-height (above 0) instead of perspective");
  if (groups & kLightOptions) {
    app.add_option("--light", v.light, "Point light position x,y,z (world)");
    app.add_option("--light-dir", v.lightDir,
                   "Directional light: direction towards the light x,y,z (world)");
    app.add_flag("--blinn-phong", v.blinnPhong, "Blinn-Phong highlight (N.H) instead of Phong (R.V)");
  }
}

// A number option's value as typed, for messages ("--fov 180: ...").
std::string typed(const char* option, double value) {
  std::ostringstream out;
  out << option << ' ' << value;
  return out.str();
}

Status checkRanges(const SceneOptionValues& v) {
  if (!v.scene.empty())
    if (Status s = checkInputFile("--scene", v.scene); !s) return s;
  if (v.normalMapSize < 1 || v.normalMapSize > 8192)
    return Error{"--normal-map-size " + std::to_string(v.normalMapSize) + ": must be 1 to 8192"};
  if (v.displacedSegments < 1 || v.displacedSegments > 4096)
    return Error{"--displaced-segments " + std::to_string(v.displacedSegments) + ": must be 1 to 4096"};
  if (!v.normalMapFile.empty())
    if (Status s = checkInputFile("--normal-map", v.normalMapFile); !s) return s;
  if (!std::isfinite(v.amplitude)) return Error{typed("--amplitude", v.amplitude) + ": must be a finite number"};
  if (!(std::isfinite(v.frequency) && v.frequency > 0))
    return Error{typed("--frequency", v.frequency) + ": must be a finite number above 0"};
  if (!std::isfinite(v.normalScale)) return Error{typed("--normal-scale", v.normalScale) + ": must be a finite number"};
  if (!(std::isfinite(v.debugScale) && v.debugScale > 0))
    return Error{typed("--debug-scale", v.debugScale) + ": must be a finite number of degrees above 0"};
  if (!(v.fov > 0.0f && v.fov < 180.0f))
    return Error{typed("--fov", v.fov) + ": must be above 0 and below 180 degrees"};
  if (v.given.count("--ortho") && !(std::isfinite(v.ortho) && v.ortho > 0.0f))
    return Error{typed("--ortho", v.ortho) + ": must be above 0 (the half-height of the view, in world units)"};
  return {};
}

// Eye and target as the camera will use them, when the options name a camera.
Status checkCamera(const SceneOptions& o) {
  if (!o.eye && !o.target) return {};
  const glm::vec3 eye = o.eye.value_or(glm::vec3(0, 0, 3.2f)), target = o.target.value_or(glm::vec3(0));
  if (eye == target) return Error{"--eye and --target are the same point: the camera has no direction to look in"};
  return {};
}

bool readsNormalMap(BumpMethod m) { return m == BumpMethod::NormalMap || m == BumpMethod::NormalMapCotangent; }
bool readsBumpTexture(BumpMethod m) {
  return readsNormalMap(m) || m == BumpMethod::BlinnHeight || m == BumpMethod::SurfaceGradient;
}

// The debug view against what the scene has: a normal map to show, the exact surface to compare with.
Status checkDebugView(const SceneOptions& o) {
  const DebugView view = o.procedural.debugView;
  const std::string name = std::string("--debug-view ") + debugViewName(view);
  const BumpMethod m = o.procedural.method;
  const bool file = !o.gltfPath.empty();
  if (view == DebugView::AngleError && file)
    return Error{name + ": needs the exact surface under the mesh, which only a procedural shape has"};
  if (view == DebugView::NormalTexture && !file && !readsNormalMap(m))
    return Error{name + ": --method " + bumpMethodName(m) + " reads no normal map (normal-map, normal-map-cotangent do)"};
  const bool tangentView = view == DebugView::Tangent || view == DebugView::Bitangent || view == DebugView::Handedness;
  if (tangentView && !file && m == BumpMethod::Displaced && o.procedural.displacement == Displacement::Tessellation)
    return Error{name + ": GPU displacement builds no tangent frame; use --displacement mesh"};
  return {};
}

// Options given that change nothing in this run, and the combination that works badly: a
// warning each, naming the option and what it needs.
std::vector<std::string> uselessOptionWarnings(const SceneOptionValues& v, const SceneOptions& o) {
  std::vector<std::string> w;
  const BumpMethod m = o.procedural.method;
  const bool file = !o.gltfPath.empty();
  auto given = [&](const char* option) { return v.given.count(option) > 0; };
  auto noEffect = [&](const char* option, const std::string& why) {
    if (given(option)) w.push_back(std::string(option) + " has no effect: " + why);
  };
  const std::string method = std::string("--method ") + bumpMethodName(m);
  if (m != BumpMethod::Displaced) {
    noEffect("--displacement", "only --method displaced uses it, not " + method);
    noEffect("--displaced-segments", "only --method displaced uses it, not " + method);
  }
  if (m != BumpMethod::BlinnHeight) noEffect("--height-filter", "only --method blinn-height uses it, not " + method);
  if (file) {
    for (const char* option : {"--shape", "--height", "--amplitude", "--frequency", "--normal-map",
                               "--normal-map-size", "--normal-map-format"})
      noEffect(option, "--scene draws the file's meshes and materials");
  } else {
    if (!readsNormalMap(m)) noEffect("--normal-map", "only normal-map and normal-map-cotangent read one, not " + method);
    if (!readsNormalMap(m) || !v.normalMapFile.empty())
      noEffect("--normal-map-format", v.normalMapFile.empty() ? "only normal-map and normal-map-cotangent bake one"
                                                              : "--normal-map reads the map instead of baking one");
    if (!readsBumpTexture(m) || !v.normalMapFile.empty())
      noEffect("--normal-map-size", v.normalMapFile.empty() ? method + " bakes no texture"
                                                            : "--normal-map reads the map instead of baking one");
  }
  if (!readsBumpTexture(m)) noEffect("--sampling", method + " samples no bump texture");
  if (!file && !readsNormalMap(m)) noEffect("--normal-scale", "only normal-map and normal-map-cotangent read a normal map, not " + method);
  if (o.procedural.debugView != DebugView::AngleError)
    noEffect("--debug-scale", "only --debug-view angle-error has a scale");
  if (o.ortho > 0) noEffect("--fov", "--ortho makes an orthographic camera");
  if (m == BumpMethod::SurfaceGradient && o.procedural.bumpSampling == TextureSampling::Nearest)
    w.push_back("--method surface-gradient with --sampling nearest: the screen derivatives of a height that is "
                "constant over each texel are zero inside it and spikes at its edges, so every bump is striped; "
                "use --sampling level0 or trilinear");
  return w;
}

// The enum-valued options, each through its engine parser, into the procedural description.
Status parseEnums(const SceneOptionValues& v, ProceduralSceneDesc& d) {
  auto named = [](const char* option, const auto& parsed) -> Status {
    if (parsed) return {};
    return Error{std::string(option) + ": " + parsed.error().message};
  };
  auto shape = parseShape(v.shape);
  auto method = parseBumpMethod(v.method);
  auto height = parseHeightFunction(v.height);
  auto filter = parseHeightFilter(v.heightFilter);
  auto format = parseNormalMapFormat(v.normalMapFormat);
  auto sampling = parseTextureSampling(v.sampling);
  auto displacement = parseDisplacement(v.displacement);
  auto precision = parseShadingPrecision(v.precision);
  auto debugView = parseDebugView(v.debugView);
  for (Status s : {named("--shape", shape), named("--method", method), named("--height", height),
                   named("--height-filter", filter), named("--normal-map-format", format),
                   named("--sampling", sampling), named("--displacement", displacement),
                   named("--precision", precision), named("--debug-view", debugView)})
    if (!s) return s;
  d.debugView = *debugView;
  d.debugScaleDeg = v.debugScale;
  d.shape = *shape;
  d.method = *method;
  d.height = {.function = *height, .amplitude = v.amplitude, .frequency = v.frequency};
  d.heightFilter = *filter;
  d.normalMapFormat = *format;
  d.bumpSampling = *sampling;
  d.displacement = *displacement;
  d.precision = *precision;
  d.normalMapSize = v.normalMapSize;
  d.normalMapFile = v.normalMapFile;
  d.displacedSegments = v.displacedSegments;
  return {};
}

}  // namespace

// Records every option of `app` that is on the command line in v.given, by its long name.
void recordGiven(CLI::App& app, SceneOptionValues& v) {
  for (CLI::Option* option : app.get_options()) {
    const std::string name = "--" + option->get_single_name();
    if (option->get_lnames().empty()) continue;
    option->each([&v, name](const std::string&) { v.given.insert(name); });
  }
}

void addSceneOptions(CLI::App& app, SceneOptionValues& v, unsigned groups, const std::string& sizeHelp) {
  if (groups & kShapeOptions)
    app.add_option("--shape", v.shape, "Procedural shape: plane, sphere, torus or cone")
        ->capture_default_str();
  if (groups & kSceneFile)
    app.add_option("--scene", v.scene, "glTF 2.0 scene (.gltf or .glb) instead of a procedural shape");
  if (groups & kMethodOptions) addMethodOptions(app, v);
  if (groups & kHeightOptions) {
    app.add_option("--height", v.height, "Height function: sines, bumps or bricks")->capture_default_str();
    app.add_option("--amplitude", v.amplitude, "Height amplitude, in surface units")->capture_default_str();
    app.add_option("--frequency", v.frequency, "Height features per unit of UV")->capture_default_str();
  }
  addCameraAndLightOptions(app, v, groups);
  if (groups & kSizeOption) app.add_option("--size", v.size, sizeHelp)->capture_default_str();
  if (groups & kDeviceOptions)
    app.add_option("--device", v.device, "Vulkan device by index or part of its name (default: lavapipe)");
  if (groups & kValidationOptions) {
    app.add_flag("--validation", v.validation,
                 "Enable the Vulkan validation layer (on by default in Debug builds); any message fails the run");
    app.add_flag("--no-validation", v.noValidation, "Disable the validation layer in Debug builds");
  }
  if (groups & kMemoryBudgetOption) addMemoryBudgetOption(app, v.memoryBudget);
  if (groups & kDebugViewOptions) {
    app.add_option("--debug-view", v.debugView,
                   "Show a value instead of the lit colour: none, shading-normal, geometric-normal, tangent, "
                   "bitangent, handedness (green +1, red -1), uv, normal-texture (the normal map's texel), or "
                   "angle-error (the angle to the exact normal, a heat map up to --debug-scale degrees: black, "
                   "purple, red, yellow, white; procedural shapes only). Vectors are eye space, shown as "
                   "v * 0.5 + 0.5, each value v as the sRGB code 255 v; --normals-out then holds the raw values")
        ->capture_default_str();
    app.add_option("--debug-scale", v.debugScale, "Degrees at the top of the angle-error heat map")
        ->capture_default_str();
  }
  recordGiven(app, v);
}

Result<SceneOptions> checkSceneOptions(const SceneOptionValues& v) {
  SceneOptions o;
  if (Status s = applyMemoryBudget(v.memoryBudget); !s) return s.error();
  if (Status s = checkRanges(v); !s) return s.error();
  if (Status s = parseEnums(v, o.procedural); !s) return s.error();
  auto size = parseImageSize("--size", v.size);
  if (!size) return size.error();
  std::tie(o.width, o.height) = *size;
  o.procedural.aspect = float(o.width) / float(o.height);
  for (auto [option, text, dst] : {std::tuple{"--eye", &v.eye, &o.eye}, std::tuple{"--target", &v.target, &o.target},
                                   std::tuple{"--light", &v.light, &o.light},
                                   std::tuple{"--light-dir", &v.lightDir, &o.lightDir}}) {
    if (text->empty()) continue;
    auto parsed = parseVec3(option, *text);
    if (!parsed) return parsed.error();
    *dst = *parsed;
  }
  if (o.light && o.lightDir) return Error{"--light and --light-dir exclude each other"};
  if (o.lightDir && *o.lightDir == glm::vec3(0))
    return Error{"--light-dir 0,0,0: a direction towards the light must not be zero"};
  if (Status s = checkCamera(o); !s) return s.error();
  o.gltfPath = v.scene;
  o.methodGiven = v.methodGiven;
  o.fov = v.fov;
  o.ortho = v.ortho;
  o.blinnPhong = v.blinnPhong;
#ifdef WRINKLE_VALIDATION_DEFAULT
  o.context.validation = !v.noValidation;
#else
  o.context.validation = v.validation;
#endif
  o.context.device = v.device;
  o.samplingGiven = v.given.count("--sampling") > 0;
  o.normalScale = v.normalScale;
  o.normalScaleGiven = v.given.count("--normal-scale") > 0;
  if (Status s = checkDebugView(o); !s) return s.error();
  o.warnings = uselessOptionWarnings(v, o);
  return o;
}

Result<Scene> buildScene(const SceneOptions& o, std::vector<std::string>* warnings,
                         GltfLoadReport* gltfReport, ProceduralBakeCache* bakes) {
  Result<Scene> scene = Error{};
  if (o.gltfPath.empty()) {
    scene = makeProceduralScene(o.procedural, bakes);
  } else {
    GltfLoadReport report;
    scene = loadGltf(
        o.gltfPath, {.aspect = o.procedural.aspect, .decodeImagesAtUpload = o.decodeImagesAtUpload},
        &report);
    if (warnings) warnings->insert(warnings->end(), report.warnings.begin(), report.warnings.end());
    if (gltfReport) *gltfReport = report;
  }
  if (!scene) return scene;
  std::vector<std::string> notes = o.warnings;
  notes.insert(notes.end(), scene->warnings.begin(), scene->warnings.end());
  if (!o.gltfPath.empty() && o.methodGiven) {
    if (Status s = overrideMethod(*scene, o.procedural.method, notes); !s)
      return Error{std::string("--method ") + bumpMethodName(o.procedural.method) + ": " + s.error().message};
  }
  if (!o.gltfPath.empty() && o.samplingGiven) overrideBumpSampling(*scene, o.procedural.bumpSampling, notes);
  if (warnings) warnings->insert(warnings->end(), notes.begin(), notes.end());
  for (auto& obj : scene->objects) {
    obj.material.blinnPhong = o.blinnPhong;
    // Material options apply to glTF materials too (the procedural scene already has them).
    obj.material.bumpSampling = o.procedural.bumpSampling;
    obj.material.precision = o.procedural.precision;
    if (o.gltfPath.empty() || o.normalScaleGiven) obj.material.normalScale = o.normalScale;
    obj.material.debugView = o.procedural.debugView;
    obj.material.debugScaleDeg = o.procedural.debugScaleDeg;
  }
  scene->camera = sceneCamera(o, o.procedural.aspect, scene->camera);
  scene->light = sceneLight(o, scene->light);
  return scene;
}

Camera sceneCamera(const SceneOptions& o, float aspect, const Camera& fallback) {
  if (!o.eye && !o.target && o.ortho <= 0) return fallback;
  const glm::vec3 eye = o.eye.value_or(glm::vec3(0, 0, 3.2f)), target = o.target.value_or(glm::vec3(0));
  return o.ortho > 0 ? orthographicCamera(eye, target, o.ortho, aspect)
                     : perspectiveCamera(eye, target, o.fov, aspect);
}

Light sceneLight(const SceneOptions& o, const Light& fallback) {
  Light light = fallback;
  if (o.light) light = {.position = *o.light, .directional = false};
  if (o.lightDir) light = {.position = *o.lightDir, .directional = true};
  return light;
}

}  // namespace wrinkle
