#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "options.h"
#include "render/renderer.h"
#include "scene/height.h"
#include "playground.h"

namespace wrinkle::playground {
namespace fs = std::filesystem;

namespace {

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// height_shader.glsl declares what the user's file must define; a definition missing from it is
// a link error on the engine's shader ("No function definition (body) found: height(vf2;"). Said as what it
// is: the user's file lacks the function.
std::string explainMissing(const std::string& line, const std::string& userFile) {
  static constexpr std::string_view kNoBody = "No function definition (body) found: ";
  const std::size_t at = line.find(kNoBody);
  if (at == std::string::npos) return line;
  const std::string function = line.substr(at + kNoBody.size());
  if (function.rfind("height(", 0) == 0)
    return userFile +
           ": defines no `float height(vec2 uv)`: the playground needs it (the height in "
           "surface units at uv)";
  if (function.rfind("baseColor(", 0) == 0)
    return userFile +
           ": #defines PLAYGROUND_BASE_COLOR but defines no `vec3 baseColor(vec2 uv)` (linear "
           "rgb at uv)";
  return line;
}

}  // namespace

ShaderBuilder::ShaderBuilder(fs::path userFile)
    : userFile_(std::move(userFile)),
      compiler_(ShaderCompilerOptions{.diskCacheDir = samples::defaultCacheDir(),
                                      .memoryCacheBytes = kSpirvMemoryCacheBytes}) {}

std::string ShaderBuilder::absoluteFile() const {
  return fs::absolute(userFile_).lexically_normal().generic_string();
}

Status ShaderBuilder::build(const RenderRequest& request, const std::vector<BumpMethod>& methods) {
  std::error_code ec;
  if (!fs::is_regular_file(userFile_, ec)) return Error{userFile_.string() + ": no such file"};
  const std::string absolute = absoluteFile();
  for (BumpMethod method : methods) {
    RenderRequest r = request;
    r.method = std::uint32_t(method);
    ProceduralSceneDesc desc = sceneDesc(r, absolute);
    // Only the variant matters here: the worker bakes the real map on the GPU.
    if (readsNormalMap(method))
      desc.bakedNormalMap = std::make_shared<ImageData>(
          constantNormalMap(1, 1, {128, 128, 255}, desc.normalMapFormat));
    for (const ProceduralSceneDesc& d : {desc, referenceDesc(desc)}) {
      auto scene = makeProceduralScene(d);
      if (!scene) return Error{"error: " + scene.error().message};
      Status s = compileSceneShaders(compiler_, *scene, /*normalAov=*/true);
      if (s) continue;
      // Name the file as the user typed it, and mark every line as an error for the terminal.
      std::string message = replaceAll(s.error().message, absolute, userFile_.string());
      std::istringstream lines(message);
      std::string out;
      for (std::string line; std::getline(lines, line);) {
        if (!out.empty()) out += '\n';
        out.append("error: ").append(explainMissing(line, userFile_.string()));
      }
      return Error{out};
    }
  }
  return {};
}

std::string errorLine(BumpMethod method, const RenderOutcome& o) {
  char line[240];
  std::snprintf(line, sizeof(line), "error %s: mean %.6f p95 %.6f max %.6f deg over %ld px; gpu %.3f ms",
                bumpMethodName(method), o.error.mean, o.error.p95, o.error.max, o.error.pixels, o.gpuMs);
  return line;
}

void report(const std::string& line) {
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

Result<RenderRequest> makeRequest(const Args& a) {
  auto o = checkSceneOptions(a.scene);
  if (!o) return o.error();
  if (o->procedural.displacement != Displacement::Tessellation)
    return Error{"--displacement mesh: the CPU cannot evaluate a shader's height; the playground "
                 "displaces by tessellation"};
  if (!o->procedural.normalMapFile.empty())
    return Error{"--normal-map: the playground bakes the user's height into the normal map"};
  const ProceduralSceneDesc& p = o->procedural;
  if (p.heightFilter == HeightFilter::Gather)
    return Error{"--height-filter gather: it gathers texels of a height map; the playground's "
                 "height is a function (forward, central or sobel)"};
  RenderRequest r{.width = o->width,
                  .height = o->height,
                  .shape = std::uint32_t(p.shape),
                  .method = std::uint32_t(p.method),
                  .normalMapSize = std::uint32_t(p.normalMapSize),
                  .normalMapFormat = std::uint32_t(p.normalMapFormat),
                  .displacedSegments = std::uint32_t(p.displacedSegments),
                  .heightFilter = std::uint32_t(p.heightFilter),
                  .bumpSampling = std::uint32_t(p.bumpSampling),
                  .precision = std::uint32_t(p.precision),
                  .step = a.step,
                  .referenceStep = a.referenceStep,
                  .errorScale = a.errorScale,
                  .timedFrames = std::uint32_t(a.timedFrames)};
  const float aspect = float(r.width) / float(r.height);
  const Camera camera = sceneCamera(*o, aspect, defaultCamera(p.shape, aspect));
  std::memcpy(r.view, &camera.view, sizeof(r.view));
  std::memcpy(r.projection, &camera.projection, sizeof(r.projection));
  const Light light = sceneLight(*o, Light{.position = {r.light[0], r.light[1], r.light[2]}});
  r.light[0] = light.position.x, r.light[1] = light.position.y, r.light[2] = light.position.z;
  r.lightDirectional = light.directional ? 1 : 0;
  r.blinnPhong = o->blinnPhong ? 1 : 0;
  if (a.deadlineMs < 10 || a.deadlineMs > 600000)
    return Error{"--deadline-ms must be 10 to 600000"};
  for (auto [name, v] :
       {std::pair{"--step", a.step}, std::pair{"--reference-step", a.referenceStep}})
    if (!(v > 0.0f && v <= 0.125f))
      return Error{std::string(name) + " must be above 0 and at most 0.125 (uv)"};
  if (!(a.errorScale > 0.0f && a.errorScale <= 180.0f))
    return Error{"--error-scale must be above 0 and at most 180 (degrees)"};
  if (a.timedFrames < 0 || a.timedFrames > 100) return Error{"--timed-frames must be 0 to 100"};
  if (a.view != "shaded" && a.view != "error") return Error{"--view must be shaded or error"};
  return r;
}

}  // namespace wrinkle::playground
