// wrinkle render: a scene to an image offscreen. All rendering lives in the engine; this file
// parses options, checks them before anything is allocated, and reports where the time went.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <sstream>
#include <memory>
#include <string>
#include <utility>

#include <time.h>
#include <unistd.h>

#include "commands.h"

#include "cli/outputs.h"
#include "cli/scene_options.h"
#include "cli/text_values.h"
#include "core/heap.h"
#include "core/workers.h"
#include "gpu/context.h"
#include "gpu/offscreen.h"
#include "gpu/shader_compiler.h"
#include "image/image_data.h"
#include "render/angle_stats.h"
#include "render/renderer.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

struct RenderArgs {
  SceneOptionValues scene;
  std::string out = "wrinkle.png";
  std::string normalsOut;
  int timeoutMs = 60000;
  std::string cacheDir;
  bool noCache = false;
  bool force = false;
  bool quiet = false;
};

// What the stage table prints besides the renderer's own StageTimes.
struct CommandTimes {
  Clock::time_point start;
  double startupMs = 0;  // exec to runRender, 10 ms steps (msSinceProcessStart)
  double parseMs = 0, sceneMs = 0, contextMs = 0, parallelMs = 0, writeMs = 0, teardownMs = 0, finishMs = 0;
  std::string device;  // the device's name, for the table's header
  GltfLoadReport gltf;  // its image decode times are part of sceneMs
};

// Time from the process's start (exec) to now, from the kernel's start time in /proc/self/stat
// (clock ticks since boot, 10 ms steps): the dynamic linking and static initialization before
// main, and option parsing, that no clock of ours sees. 0 where it cannot be read.
double msSinceProcessStart() {
  std::ifstream stat("/proc/self/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 22 && fields >> field; ++i) {  // field 22: starttime
    if (i < 22) continue;
    timespec now{};
    if (clock_gettime(CLOCK_BOOTTIME, &now) != 0) return 0;
    const double ticks = std::stod(field), hz = double(sysconf(_SC_CLK_TCK));
    return std::max(0.0, (double(now.tv_sec) + now.tv_nsec * 1e-9 - ticks / hz) * 1e3);
  }
  return 0;
}

// Everything the user typed is checked before Vulkan starts.
Result<SceneOptions> checkArgs(const RenderArgs& a) {
  auto options = checkSceneOptions(a.scene);
  if (!options) return options;
  // Outputs up front: a folder that takes no files costs nothing and leaves nothing behind.
  if (Status s = checkOutputPath("--out", a.out, {".png"}); !s) return s.error();
  if (!a.normalsOut.empty())
    if (Status s = checkOutputPath("--normals-out", a.normalsOut, {".exr"}); !s) return s.error();
  for (auto [option, path] : {std::pair{"--out", &a.out}, std::pair{"--normals-out", &a.normalsOut}})
    for (auto [input, file] : {std::pair{"--normal-map", &a.scene.normalMapFile}, std::pair{"--scene", &a.scene.scene}})
      if (Status s = checkNotInput(option, *path, input, *file, a.force); !s) return s.error();
  if (a.timeoutMs <= 0) return Error{"--timeout-ms " + std::to_string(a.timeoutMs) + ": must be above 0"};
  return options;
}

// All outputs or none: a run that fails writes none of them.
Status writeOutputs(const RenderArgs& a, const RenderResult& result) {
  OutputBatch outputs;
  if (Status s = outputs.writeImage(a.out, result.color); !s) return s;
  if (!a.normalsOut.empty())
    if (Status s = outputs.writeImage(a.normalsOut, result.normals); !s) return s;
  return outputs.commit();
}

// How the scene's bump textures are sampled, as drawn (a file's own samplers; see --sampling).
std::string samplingUsed(const Scene& scene) {
  std::string out;
  for (const SceneObject& obj : scene.objects) {
    if (!obj.material.normalMap && !obj.material.heightMap) continue;
    const std::string d = "'" + obj.name + "' " + describeBumpSampling(obj.material);
    out += (out.empty() ? "" : "; ") + d;
  }
  return out.empty() ? "no bump textures" : out;
}

// The methods the scene's materials use, as drawn (a file's materials may differ from --method).
std::string methodsUsed(const Scene& scene) {
  std::string out;
  for (const SceneObject& obj : scene.objects) {
    const std::string name = bumpMethodName(obj.material.method);
    if (("/" + out + "/").find("/" + name + "/") == std::string::npos) out += (out.empty() ? "" : "/") + name;
  }
  return out;
}

void printStageTable(const RenderArgs& a, const SceneOptions& o, const Scene& scene, const StageTimes& st,
                     const CommandTimes& t) {
  std::printf("wrinkle render: %s, %s, %ux%u on %s\n",
              o.gltfPath.empty() ? shapeName(o.procedural.shape) : o.gltfPath.c_str(), methodsUsed(scene).c_str(),
              o.width, o.height, t.device.c_str());
  if (!o.gltfPath.empty()) std::printf("  sampling: %s\n", samplingUsed(scene).c_str());
  std::printf("  %-22s %8.0f ms  (exec to the command, in 10 ms steps)\n", "process start-up", t.startupMs);
  std::printf("  %-22s %8.2f ms\n", "options", t.parseMs);
  // Top-level rows follow one another and add up to the total; indented rows are parts of the one
  // above them (the scene and the device are made at the same time).
  std::printf("  %-22s %8.2f ms\n", "scene | instance+device", t.parallelMs);
  std::printf("  %-22s %8.2f ms  (on its own thread)\n", "  scene (mesh, bake)", t.sceneMs);
  if (t.gltf.imagesDecoded > 0) {
    char oiio[64] = "";  // only when an image needed it (image_data.h)
    if (t.gltf.imageIoLoadMs > 0)
      std::snprintf(oiio, sizeof oiio, "; OpenImageIO load before it %.2f ms", t.gltf.imageIoLoadMs);
    // The CPU time is each decode's work alone: the decodes overlap the device's creation on the
    // same cores, which stretches their wall time.
    std::printf("  %-22s %8.2f ms  (%d images in parallel; %.2f ms one after another, %.2f ms of CPU%s)\n",
                "    image decode", t.gltf.imageDecodeWallMs, t.gltf.imagesDecoded, t.gltf.imageDecodeSumMs,
                t.gltf.imageDecodeCpuMs, oiio);
  }
  std::printf("  %-22s %8.2f ms\n", "  instance + device", t.contextMs);
  std::printf("  %-22s %8.2f ms  (%d compiled, %d cached)\n", "shader compile", st.shaderCompileMs,
              st.shadersCompiled, st.shadersCached);
  std::printf("  %-22s %8.2f ms\n", "pipeline creation", st.pipelineMs);
  std::printf("  %-22s %8.2f ms\n", "upload", st.uploadMs);
  if (st.imagesDecoded > 0)
    std::printf(
        "  %-22s %8.2f ms  (%d images into their textures, with their mips, in parallel; decode "
        "%.2f ms one after another, %.2f ms of CPU)\n",
        "  texture fill", st.textureFillMs, st.imagesDecoded, st.imageDecodeSumMs,
        st.imageDecodeCpuMs);
  // Issue 10's load figure: the textures' decode, wherever it ran, is its floor.
  const double decodeMs = t.gltf.imageDecodeSumMs + st.imageDecodeSumMs;
  if (t.gltf.imagesDecoded + st.imagesDecoded > 0)
    std::printf("  (scene + upload %.2f ms: %.2fx the images' decode one after another)\n",
                t.sceneMs + st.uploadMs, (t.sceneMs + st.uploadMs) / std::max(decodeMs, 1e-3));
  std::printf("  %-22s %8.2f ms\n", "draw (submit + wait)", st.drawMs);
  std::printf("  %-22s %8.2f ms\n", "readback", st.readbackMs);
  std::printf("  %-22s %8.2f ms\n", "file write | teardown", t.finishMs);
  std::printf("  %-22s %8.2f ms\n", "  file write", t.writeMs);
  std::printf("  %-22s %8.2f ms  (on its own thread)\n", "  Vulkan teardown", t.teardownMs);
  std::printf("  %-22s %8.2f ms  (the process, but its exit)\n", "total", t.startupMs + msSince(t.start));
  std::printf("wrote %s\n", fs::absolute(a.out).c_str());
  if (!a.normalsOut.empty()) std::printf("wrote %s\n", fs::absolute(a.normalsOut).c_str());
}

int runRender(const RenderArgs& a) {
  CommandTimes times{.start = Clock::now(), .startupMs = msSinceProcessStart()};
  preferHugePageHeap();  // before any thread: see core/heap.h
  auto options = checkArgs(a);
  if (!options) return fail(options.error().message);
  // A render reads the scene's images only through its textures: JPEGs are decoded straight into
  // them (GltfLoadOptions::decodeImagesAtUpload).
  options->decodeImagesAtUpload = true;
  const SceneOptions& o = *options;
  times.parseMs = msSince(times.start);

  // The scene (meshes, bakes, texture decoding) is built on a second thread while this one starts
  // Vulkan (loader, driver, LLVM: mostly dynamic linking, one core): neither needs the other.
  limitLoaderToDefaultDriver(o.context);  // sets an environment variable: before the thread
  // The scene's parallel loops run on workers started now: a thread started while this one is in
  // the driver's dlopen would wait for its end (core/workers.h), ~30-60 ms here.
  startWorkers();
  auto t0 = Clock::now();
  std::vector<std::string> warnings;
  auto sceneJob = std::async(std::launch::async, [&] {
    auto built = buildScene(o, &warnings, &times.gltf);
    times.sceneMs = msSince(t0);
    return built;
  });
  auto ctx = Context::create(o.context);
  times.contextMs = msSince(t0);
  auto scene = sceneJob.get();
  times.parallelMs = msSince(t0);
  for (const std::string& w : warnings) warn(w);
  if (!scene) return fail(scene.error().message);  // bad input first, as without the thread
  if (!ctx) return fail(ctx.error().message, o.context.device.empty() ? kExitFailure : kExitBadInput);
  // PNG needs no OpenImageIO (image_data.h); the EXR of --normals-out does: its dlopen (~0.4 s)
  // then overlaps the render, started after the driver's dlopen.
  if (!a.normalsOut.empty()) preloadImageIo();
  // Every attachment the render allocates, against this device's limits: a size it cannot hold
  // is bad input, refused before anything is allocated.
  // The angle-error view's numbers come from its AOV (degrees per pixel).
  const bool angleError = o.procedural.debugView == DebugView::AngleError;
  if (Status s = checkOffscreenTarget(**ctx, {o.width, o.height, !a.normalsOut.empty() || angleError}); !s)
    return fail(std::string(a.normalsOut.empty() ? "--size: " : "--size with --normals-out: ") + s.error().message);

  ShaderCompilerOptions compilerOptions;
  if (!a.noCache) compilerOptions.diskCacheDir = a.cacheDir.empty() ? defaultSpirvCacheDir() : fs::path(a.cacheDir);
  ShaderCompiler compiler(compilerOptions);
  auto result = renderOffscreen(**ctx, compiler, *scene,
                                {.width = o.width,
                                 .height = o.height,
                                 .normalAov = !a.normalsOut.empty() || angleError,
                                 .timeout = std::chrono::milliseconds(a.timeoutMs)});
  if (!result)
    return fail(result.error().message, result.error().badInput ? kExitBadInput : kExitFailure);

  // The images are in host memory now: Vulkan's teardown (device, instance, the driver's threads)
  // runs on a thread of its own while they are encoded and written (a PNG's deflate and the
  // teardown are each ~15-25 ms at 1024^2). Timed too, so that the table accounts for the process
  // but its start-up.
  const std::size_t messages = (*ctx)->validationMessageCount();
  times.device = (*ctx)->deviceSummary().name + ((*ctx)->validationEnabled() ? " (validation on)" : "");
  t0 = Clock::now();
  auto teardown = std::async(std::launch::async, [&] {
    ctx->reset();
    times.teardownMs = msSince(t0);
  });
  const Status written = writeOutputs(a, *result);
  times.writeMs = msSince(t0);
  teardown.get();
  times.finishMs = msSince(t0);
  if (!written) return fail(written.error().message, kExitFailure);
  if (!a.quiet) printStageTable(a, o, *scene, result->times, times);
  if (!a.quiet && angleError) {
    const AngleStats e = angleErrorStats(result->normals);
    std::printf("angle to the exact normal: mean %.4f, p95 %.4f, max %.4f degrees over %ld pixels "
                "(heat map 0 to %g degrees)\n",
                e.mean, e.p95, e.max, e.pixels, double(o.procedural.debugScaleDeg));
  }
  if (messages > 0) return fail(std::to_string(messages) + " validation messages (see above)", kExitFailure);
  return kExitOk;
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
  addSceneOptions(*render, a->scene, kAllSceneOptions);
  render->add_option("--out", a->out, "Output PNG (8-bit sRGB)")->capture_default_str();
  render->add_option("--normals-out", a->normalsOut, "Also write the eye-space shading normals (RGBA32F EXR; alpha = coverage); with --debug-view, the view's raw values");
  render->add_option("--timeout-ms", a->timeoutMs,
                     "Give up on the GPU after this long: one error line, exit 1, no output")
      ->capture_default_str();
  render->add_option("--cache-dir", a->cacheDir, "SPIR-V cache folder (default ~/.cache/wrinkle)");
  render->add_flag("--no-cache", a->noCache, "Do not read or write the on-disk SPIR-V cache");
  render->add_flag("--force", a->force, "Allow an output to replace an input (--normal-map)");
  render->add_flag("--quiet", a->quiet, "Print nothing on success");

  return {render, [a] { return runRender(*a); }};
}

}  // namespace wrinkle::cli
