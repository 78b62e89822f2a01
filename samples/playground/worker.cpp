#include "worker.h"

#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "gpu/context.h"
#include "gpu/live_objects.h"
#include "image/normal_error.h"
#include "options.h"
#include "playground.h"
#include "render/height_bake.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"

namespace wrinkle::playground {

bool readAll(int fd, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

bool writeAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

std::uint32_t heapInUseKiB() {
  const struct mallinfo2 m = mallinfo2();
  return std::uint32_t((m.uordblks + m.hblkhd) / 1024);
}

std::uint32_t residentKiB() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return std::uint32_t(resident * std::uint64_t(::sysconf(_SC_PAGESIZE)) / 1024);
}

std::uint32_t openFds() {
  std::error_code ec;
  std::uint32_t n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  return n > 0 ? n - 1 : 0;  // the iterator's own
}

namespace {

bool sendError(int out, const std::string& message, std::uint32_t validation) {
  RenderReply reply{.ok = 0,
                    .messageBytes = std::uint32_t(message.size()),
                    .validationMessages = validation,
                    .liveObjects = std::uint32_t(liveVulkanObjects()),
                    .heapKiB = heapInUseKiB(),
                    .residentKiB = residentKiB(),
                    .openFds = openFds()};
  return writeAll(out, &reply, sizeof(reply)) && writeAll(out, message.data(), message.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// What one request measured: the method's render, its reference's normals, the GPU time.
struct Measured {
  RenderResult method;
  ImageData referenceNormals;
  double gpuMs = NAN;
};

// The worker's engine objects, kept between requests.
struct Engine {
  Context& ctx;
  ShaderCompiler compiler{ShaderCompilerOptions{.diskCacheDir = samples::defaultCacheDir(),
                                               .memoryCacheBytes = kSpirvMemoryCacheBytes}};
  // Pipelines and textures shared by the requests on one version of the file; a new version
  // starts a new cache, so that a long session does not keep every version's pipelines.
  std::unique_ptr<RenderCache> cache = std::make_unique<RenderCache>();
  std::size_t fileHash = 0;

  void forVersionOf(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const std::size_t hash = std::hash<std::string>{}(std::move(text).str());
    if (hash != fileHash) cache = std::make_unique<RenderCache>();
    fileHash = hash;
  }
};

// The scene of `desc` seen as the request says; a normal-map method's map baked on the GPU first.
Result<Scene> buildScene(Engine& e, ProceduralSceneDesc desc, const RenderRequest& req) {
  constexpr auto kNoTimeout = std::chrono::hours(1);  // the parent owns the deadline
  if (readsNormalMap(desc.method) && desc.normalMapFile.empty()) {
    auto map = bakeShaderHeightNormalMap(e.ctx, e.compiler, desc.height, desc.normalMapSize,
                                         textureUnitSize(desc), desc.normalMapFormat, kNoTimeout,
                                         e.cache.get());
    if (!map) return map.error();
    desc.bakedNormalMap = std::make_shared<ImageData>(std::move(*map));
  }
  auto scene = makeProceduralScene(desc);
  if (!scene) return scene.error();
  std::memcpy(&scene->camera.view, req.view, sizeof(req.view));
  std::memcpy(&scene->camera.projection, req.projection, sizeof(req.projection));
  scene->light.position = {req.light[0], req.light[1], req.light[2]};
  scene->light.directional = req.lightDirectional != 0;
  for (SceneObject& obj : scene->objects) obj.material.blinnPhong = req.blinnPhong != 0;
  return scene;
}

Result<Measured> measure(Engine& e, const RenderRequest& req, const std::string& file) {
  e.forVersionOf(file);
  const ProceduralSceneDesc desc = sceneDesc(req, file);
  auto scene = buildScene(e, desc, req);
  if (!scene) return scene.error();
  auto reference = buildScene(e, referenceDesc(desc), req);
  if (!reference) return reference.error();
  RenderOptions options{.width = req.width,
                        .height = req.height,
                        .normalAov = true,
                        .timeout = std::chrono::hours(1),
                        .cache = e.cache.get()};
  auto exact = renderOffscreen(e.ctx, e.compiler, *reference, options);
  if (!exact) return exact.error();
  options.warmupFrames = req.timedFrames > 0 ? 1 : 0;
  options.timedFrames = int(req.timedFrames);
  auto method = renderOffscreen(e.ctx, e.compiler, *scene, options);
  if (!method) return method.error();
  Measured m{.method = std::move(*method), .referenceNormals = std::move(exact->normals)};
  m.gpuMs = median(m.method.gpuMs);
  return m;
}

bool sendMeasured(int out, const Engine& e, const RenderRequest& req, Measured& m, double ms) {
  const std::vector<double> angles = normalAngles(m.method.normals, m.referenceNormals);
  const AngleStats stats = angleStats(angles);
  const ImageData heat =
      angleHeatMap(angles, int(req.width), int(req.height), req.errorScale, kHeatBackground);
  const RenderReply reply{.ok = 1,
                          .width = req.width,
                          .height = req.height,
                          .validationMessages = std::uint32_t(e.ctx.validationMessageCount()),
                          .renderMs = float(ms),
                          .gpuMs = float(m.gpuMs),
                          .errorPixels = std::uint32_t(stats.pixels),
                          .errorMean = float(stats.mean),
                          .errorP95 = float(stats.p95),
                          .errorMax = float(stats.max),
                          .hasNormals = req.wantNormals,
                          .liveObjects = std::uint32_t(liveVulkanObjects()),
                          .heapKiB = heapInUseKiB(),
                          .residentKiB = residentKiB(),
                          .openFds = openFds()};
  if (!writeAll(out, &reply, sizeof(reply)) ||
      !writeAll(out, m.method.color.pixels.data(), m.method.color.byteSize()) ||
      !writeAll(out, heat.pixels.data(), heat.byteSize()))
    return false;
  if (!req.wantNormals) return true;
  return writeAll(out, m.method.normals.pixels.data(), m.method.normals.byteSize()) &&
         writeAll(out, m.referenceNormals.pixels.data(), m.referenceNormals.byteSize());
}

}  // namespace

int runWorker(int in, int out, bool validation, const std::string& device) {
  auto ctxResult = Context::create(
      {.validation = validation, .device = device, .appName = "wrinkle-playground-worker"});
  if (!ctxResult) {
    (void)sendError(out, ctxResult.error().message, 0);
    return 1;
  }
  Engine engine{.ctx = **ctxResult};
  const std::uint32_t ready = kReadyMagic;
  if (!writeAll(out, &ready, sizeof(ready))) return 1;
  for (;;) {
    RenderRequest req;
    if (!readAll(in, &req, sizeof(req))) return 0;  // the parent closed the pipe: done
    if (req.magic != kRequestMagic || req.fileBytes > 65536) return 1;
    std::string file(req.fileBytes, '\0');
    if (!readAll(in, file.data(), file.size())) return 0;
    const auto start = std::chrono::steady_clock::now();
    // No timeout of its own worth having: the parent owns the deadline and kills this process.
    auto measured = measure(engine, req, file);
    const auto seen = std::uint32_t(engine.ctx.validationMessageCount());
    if (!measured) {
      if (!sendError(out, measured.error().message, seen)) return 1;
      if (engine.ctx.hung()) return 1;
      continue;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!sendMeasured(out, engine, req, *measured, ms)) return 1;
  }
}

}  // namespace wrinkle::playground
