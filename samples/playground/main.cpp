// wrinkle-playground: write `float height(vec2 uv)` in a GLSL file and see it bump a plane, a
// sphere, a torus or a cone by any method of the engine's ladder (the same shaders and renderer
// as `wrinkle render`), with each method's angle to the exact normal and its GPU time. The window
// redraws on every save; a compile error keeps the last good image and names FILE:LINE; a shader
// that never finishes is killed at a deadline (it renders in a worker process). `--once --out
// FILE` renders without a window.
//
// Exit codes: 0 success; 1 a render failed or timed out (or validation messages); 2 a compile
// error, bad options or no display.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/inputs.h"
#include "core/temporaries.h"
#include "cli/outputs.h"
#include "image/image_data.h"
#include "options.h"
#include "playground.h"
#include "window.h"

using namespace wrinkle;
using namespace wrinkle::playground;
namespace fs = std::filesystem;

namespace {

// The methods --once measures: --method's first, then --compare's (each once).
Result<std::vector<BumpMethod>> onceMethods(const Args& a, const RenderRequest& request) {
  std::vector<BumpMethod> methods = {BumpMethod(request.method)};
  if (a.compare.empty()) return methods;
  auto more = parseMethodList(a.compare);
  if (!more) return more.error();
  for (BumpMethod m : *more)
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  return methods;
}

int runOnce(const Args& a, RenderRequest request) {
  auto methods = onceMethods(a, request);
  if (!methods) return fail(methods.error().message);
  ShaderBuilder builder(a.file);
  if (Status s = builder.build(request, *methods); !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitCompileError;
  }
  WorkerClient worker({.deadline = std::chrono::milliseconds(a.deadlineMs),
                       .validation = a.scene.validation,
                       .device = a.scene.device});
  std::error_code ec;
  if (!a.normalsOut.empty()) fs::create_directories(a.normalsOut, ec);
  OutputBatch outputs;  // all or none: nothing is written unless every method rendered
  request.wantNormals = a.normalsOut.empty() ? 0 : 1;
  for (std::size_t i = 0; i < methods->size(); ++i) {
    request.method = std::uint32_t((*methods)[i]);
    RenderOutcome outcome = worker.render(request, builder.absoluteFile());
    if (outcome.kind == RenderOutcome::Kind::TimedOut) {
      report("timeout: " + outcome.message + "; killed worker pid " +
             std::to_string(outcome.killedPid));
      return kExitRenderFailed;
    }
    if (outcome.kind == RenderOutcome::Kind::Failed) {
      std::fprintf(stderr, "wrinkle-playground: render failed: %s\n", outcome.message.c_str());
      return kExitRenderFailed;
    }
    const std::string name = bumpMethodName((*methods)[i]);
    Status s;
    if (i == 0 && s) s = outputs.writeImage(a.out, outcome.pixels);
    if (i == 0 && s && !a.errorOut.empty()) s = outputs.writeImage(a.errorOut, outcome.heat);
    if (s && !a.normalsOut.empty())
      s = outputs.writeImage(fs::path(a.normalsOut) / (name + ".exr"), outcome.normals);
    if (s && !a.normalsOut.empty())
      s = outputs.writeImage(fs::path(a.normalsOut) / (name + "-reference.exr"), outcome.referenceNormals);
    if (!s) {
      std::fprintf(stderr, "wrinkle-playground: %s\n", s.error().message.c_str());
      return kExitRenderFailed;
    }
    if (i == 0) {
      char line[160];
      std::snprintf(line, sizeof(line), "rendered 1 (%ux%u, %.1f ms in the worker)", request.width,
                    request.height, outcome.renderMs);
      report(line);
    }
    report(errorLine((*methods)[i], outcome));
  }
  if (worker.validationMessages() > 0) {
    std::fprintf(stderr, "wrinkle-playground: %u validation messages\n",
                 worker.validationMessages());
    return kExitRenderFailed;
  }
  if (Status s = outputs.commit(); !s) {
    std::fprintf(stderr, "wrinkle-playground: %s\n", s.error().message.c_str());
    return kExitRenderFailed;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wrinkle-playground: a height function in GLSL, bump-mapped live by the ladder of methods,\n"
      "each measured against the exact normal of the displaced surface f + phi n.\n"
      "FILE defines `float height(vec2 uv)` (surface units); it may #define\n"
      "PLAYGROUND_BASE_COLOR and define `vec3 baseColor(vec2 uv)` (linear rgb).\n"
      "Derivatives of height() are finite differences in uv with power-of-two steps (uv +- k h\n"
      "exact in fp32): blinn-height takes central differences with --step h ~ cbrt(eps) L\n"
      "(eps = 2^-24, tuned for features of L = 1/16 uv: slope error ~2e-5); the reference\n"
      "(exact), blinn-analytic, the normal-map bake and the displaced vertices take the\n"
      "6th-order stencil with --reference-step ~ 0.16 L (L = 1/80 uv: slope error under\n"
      "4e-6 for L from 1/16 to 1/64; a slope error e tilts the normal by at most e/2 rad).\n"
      "Against a sine's closed form the reference is off by at most 1.7e-4 deg (measured by\n"
      "tests/window/playground_error.sh, which holds it under 5e-4 deg)."};
  Args a;
  app.add_option("file", a.file, "The GLSL file to watch");
  addSceneOptions(app, a.scene, kPlaygroundSceneOptions, "Render and window size WIDTHxHEIGHT");
  app.add_option("--deadline-ms", a.deadlineMs, "Kill a render that takes longer")
      ->capture_default_str();
  app.add_flag("--once", a.once, "Render once without a window (needs --out)");
  app.add_option("--out", a.out, "With --once: the PNG to write (--method's image)");
  app.add_option("--error-out", a.errorOut,
                 "With --once: the PNG of --method's angle to the reference, heat-mapped");
  app.add_option("--normals-out", a.normalsOut,
                 "With --once: a folder for METHOD.exr and METHOD-reference.exr (eye-space normals)");
  app.add_option("--compare", a.compare,
                 "With --once: also measure these methods (comma-separated, or all); one 'error' line each");
  app.add_option("--view", a.view, "Window: shaded, or error (the heat map)")->capture_default_str();
  app.add_option("--error-scale", a.errorScale, "Degrees at the heat map's white")->capture_default_str();
  app.add_option("--step", a.step, "blinn-height's central-difference step in uv")->capture_default_str();
  app.add_option("--reference-step", a.referenceStep, "The 6th-order reference's step in uv")
      ->capture_default_str();
  app.add_option("--timed-frames", a.timedFrames, "GPU-timed frames per measurement (after one warm-up)")
      ->capture_default_str();
  app.add_option("--watch-out", a.watchOut, "Window: write each new image to this PNG");
  app.add_option("--frames", a.frames, "Window: exit after this many frames (0: until closed)");
  app.add_flag("--no-vsync", a.noVsync,
               "Present without vsync: MAILBOX or IMMEDIATE, or for a CPU device X11 shared "
               "memory (MIT-SHM) where the X server has it");
  app.add_flag("--stats", a.stats,
               "Window: after each render, print the live Vulkan objects and the heap in use of the "
               "worker and the window");
  app.add_option("--worker-heap-budget-mib", a.workerHeapBudgetMiB,
                 "Window: restart the render worker, while it is idle, once its heap in use passes "
                 "this (lavapipe's grows with every edit); 0: for each worker, an eighth above its "
                 "heap once it has measured one version of the file with every method")
      ->capture_default_str();
  app.add_flag("--worker", a.worker, "(internal) run as the render worker on fds 3 and 4")
      ->group("");
  if (std::optional<int> code = parseCommandLine(app, argc, argv)) return *code;
  try {
    if (a.worker) return runWorker(3, 4, a.scene.validation, a.scene.device);
    installInterruptHandler();  // SIGINT, SIGTERM: an image being written goes, the old file stays
    if (a.file.empty()) return fail("give the GLSL file to watch");
    if (a.workerHeapBudgetMiB < 0)
      return fail("--worker-heap-budget-mib " + std::to_string(a.workerHeapBudgetMiB) +
                  ": expected a budget in MiB, or 0 for one set by the warm-up");
    if (Status s = checkInputFile("FILE", a.file, /*allowEmpty=*/true); !s) return fail(s.error().message);
    auto request = makeRequest(a);
    if (!request) return fail(request.error().message);
    // The images it writes follow `wrinkle render --out`'s rule: PNG only, checked up front.
    for (auto [option, file] : {std::pair{"--out", &a.out}, std::pair{"--watch-out", &a.watchOut},
                                std::pair{"--error-out", &a.errorOut}}) {
      if (file->empty()) continue;
      if (Status s = samples::checkPngOutput(option, *file); !s) return fail(s.error().message);
    }
    if (!a.normalsOut.empty())
      if (Status s = checkOutputFolder("--normals-out", a.normalsOut); !s) return fail(s.error().message);
    if (a.once) {
      if (a.out.empty()) return fail("--once needs --out FILE.png");
      return runOnce(a, *request);
    }
    if (!samples::initGlfwOrExplain("wrinkle-playground",
                                    "wrinkle-playground FILE --once --out FILE.png"))
      return samples::kExitNoDisplay;
    const int code = runWindow(a, *request);
    glfwTerminate();
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wrinkle-playground: internal error: %s\n", e.what());
    return kExitRenderFailed;
  }
}
